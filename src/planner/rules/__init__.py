"""The planner's decision rules: what it does about each object, one module per Autoware
planning module the rule follows.

- `rules.corridor`: which of an object's corridor occupancy can matter, and following traffic
  to ignore (obstacle_stop_planner's and obstacle_cruise_planner's obstacle filtering);
- `rules.obstacle_stop`: stop behind an object on the path slower than
  `stop_speed_threshold`, `stop_margin` behind it (obstacle_stop_planner);
- `rules.cruise`: follow a lead at the RSS distance, never into its box
  (obstacle_cruise_planner: `safe_distance_margin`, `min_object_accel_for_rss`);
- `rules.intersection`: right of way, conflict margins, yield or pass, merges (behavior_velocity
  intersection module: its collision-detection margins, its predicted paths cut at the ego's
  passing time, no pass judge before its default stop line);
- `rules.timing`: the ego's free-plan timing the rules ask about;
- `rules.decide`: which rule applies to an object (lead, merging or crossing).

Every rule is plain Python (numpy on scalars and small arrays) compiled with numba
(`@njit(cache=True)`, no fastmath, so the arithmetic is IEEE's, operation for operation). The
same source runs interpreted with `NUMBA_DISABLE_JIT=1`, and a test compares the two. The
inputs are the small typed records of `rules.types`.
"""
