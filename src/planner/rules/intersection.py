"""Intersection: right of way, conflict margins, yield or pass, and merges.

Follows Autoware's behavior_velocity intersection module. An object that crosses the ego's path
(or enters it) occupies a conflict zone [s_in, s_out] during a window [t_in, t_out]; the ego
passes when its free plan clears the zone `before` seconds ahead of the object, or enters it
`after` seconds behind it (the module's `collision_detection` time margins); else it yields,
holding `yield_distance` before the zone (at the stop line on a minor link) until the object
has left it plus `after`. The margins:
- in a junction, the ego's link with the right of way (SUMO link state 'M'):
  `priority_margin_before` / `_after` (3.0 s / 2.0 s: the module's `not_prioritized` margins,
  as "prioritized" comes from traffic lights only);
- in a junction without it: `no_priority_margin_before` / `_after` (3.0 s / 2.0 s), held at
  the stop line;
- outside junctions: obstacle_cruise_planner's crossing-obstacle margin both ways
  (`crossing_time_margin`, 4.0 s).
In a junction the module cuts each predicted path at the ego's passing time, when the ego
reaches the end of its intersection lanelet (`cutPredictPathWithinDuration`): an object that
reaches the conflict only after the ego's free plan has left the junction passage is passed,
whatever the margins (after_passing). Nor does the module judge a pass before its default stop
line (`enable_pass_judge_before_default_stopline` false): a conflict ahead of an ego that can
no longer stop at the hold is still held, and the ego brakes as hard as it can (the tier
ladder's fallback), as Autoware's velocity smoother does for a stop point nearer than its
braking distance. Only an ego already past the hold goes on, unless its plan would meet the
object (past_pass_judge_line).
"""

from __future__ import annotations

import numpy as np

from planner.rules.compile import rule
from planner.rules.timing import bisect_right, meets, stays_behind, time_at
from planner.rules.types import (
    CorridorOccupancy,
    DecisionScene,
    EgoTimes,
    RouteLanes,
    RuleParameters,
)


@rule
def lane_at(lanes: RouteLanes, s: float) -> int:
    """The route lane containing s [m] (clamped to the route)."""
    index = bisect_right(lanes.start, s) - 1
    return min(max(index, 0), lanes.start.size - 1)


@rule
def conflict_margins(
    lanes: RouteLanes, params: RuleParameters, s_in: float
) -> tuple[float, float, float]:
    """The time margins (before, after) [s] of a conflict at s_in [m] and the stop line [m]
    (NaN: none): with the right of way, without it (then the stop line where the junction
    passage starts), or outside junctions (see the module docstring)."""
    idx = lane_at(lanes, s_in)
    if not lanes.internal[idx]:
        return params.crossing_margin, params.crossing_margin, np.nan
    if lanes.major[idx]:
        return params.priority_before, params.priority_after, np.nan
    return params.no_priority_before, params.no_priority_after, lanes.passage_start[idx]


@rule
def after_passing(scene: DecisionScene, s_in: float, t_in: float) -> bool:
    """Whether an object reaching a conflict at s_in [m] at t_in [s] comes only after the ego's
    free plan has left the junction passage holding it (its centre at the passage's end): the
    intersection module cuts each predicted path at that passing time (False outside
    junctions)."""
    lanes = scene.lanes
    idx = lane_at(lanes, s_in)
    if not lanes.internal[idx]:
        return False
    return t_in >= time_at(scene.ego, lanes.passage_end[idx])


@rule
def yield_hold(
    scene: DecisionScene, zone: tuple[float, float], window: tuple[float, float], force: bool
) -> tuple[bool, float, float]:
    """Yield or pass a conflict zone (s_in, s_out) [m] the object occupies during the window
    (t_in, t_out) [s]: (False, NaN, NaN) when the ego passes (clears it `before` s ahead of the
    object or enters it `after` s behind it) and is not forced to yield; else (True, hold,
    release): the ego centre stays at or before hold = s_in - yield_distance - L / 2 (the stop
    line less L / 2 where that is nearer) [m] until release = t_out + after [s]."""
    ego, params = scene.ego, scene.params
    half_len = 0.5 * ego.length
    before, after, stop_line = conflict_margins(scene.lanes, params, zone[0])
    ego_in = time_at(ego, zone[0] - half_len)
    ego_out = time_at(ego, zone[1] + half_len)
    passes = (
        ego_out + before <= window[0]
        or ego_in >= window[1] + after
        or after_passing(scene, zone[0], window[0])
    )
    if passes and not force:
        return False, np.nan, np.nan
    hold = zone[0] - params.yield_distance - half_len
    if not np.isnan(stop_line):
        at_line = stop_line - half_len
        if at_line < hold:
            hold = at_line
    return True, hold, window[1] + after


@rule
def past_pass_judge_line(
    occ: CorridorOccupancy, row: int, valid: np.ndarray, ego: EgoTimes, hold: float
) -> bool:
    """Whether the ego goes on instead of holding at `hold` [m]: its centre is past it already
    and its free plan does not meet object `row` in the corridor at an analysis step."""
    return ego.s[0] > hold and not meets(occ, row, valid, ego, np.inf)


@rule
def held_bound(t_plan: np.ndarray, held: tuple[float, float], s_max: np.ndarray) -> bool:
    """Writes a hold at held[0] [m] until held[1] [s] as bounds s_max (N1,) on the planner grid
    t_plan (N1,) [s] (inf after the release); returns whether the hold lasts beyond the grid's
    end (then it is also a stop for the envelope)."""
    hold, release = held
    for k in range(t_plan.size):
        s_max[k] = hold if t_plan[k] <= release else np.inf
    return release > t_plan[t_plan.size - 1]


@rule
def merge_ahead(scene: DecisionScene, row: int, valid: np.ndarray, k_in: int) -> tuple[bool, bool]:
    """For an object merging into the ego's path at analysis step k_in: (ahead, let_in).
    `ahead`: the ego's free plan is past the merge point (its rear beyond the object's front
    there) when the object enters. `let_in`: but, faster, the object would run into the ego
    within the plan, and the ego's hardest stop can still stay behind it (then the ego lets it
    in ahead and follows it; beyond the plan the next plans will see, and where even the
    hardest stop meets it, braking would not avoid it)."""
    occ, ego = scene.occ, scene.ego
    entry_hi = occ.s_hi[row, k_in]
    ahead = time_at(ego, entry_hi + 0.5 * ego.length) <= occ.t[k_in]
    t_plan = scene.grid.t_plan
    let_in = (
        ahead
        and meets(occ, row, valid, ego, t_plan[t_plan.size - 1])
        and stays_behind_object(scene, row, valid)
    )
    return ahead, let_in


@rule
def stays_behind_object(scene: DecisionScene, row: int, valid: np.ndarray) -> bool:
    """Whether the ego's hardest stop keeps its front contact_margin behind object `row`."""
    return stays_behind(scene.occ, row, valid, scene.ego, scene.params.contact_margin)


@rule
def merge_hold(
    scene: DecisionScene,
    row: int,
    valid: np.ndarray,
    k_in: int,
    flags: tuple[bool, bool],
) -> tuple[bool, float, float]:
    """A car entering the ego's path inside a junction passage: a conflict like a crossing
    whose zone runs from its entry (its rear at step k_in) to the end of the passage, during
    the window until its rear has left the passage. Autoware's intersection module checks an
    object only while its footprint is on the ego's intersection lanelet (`ego_or_entry2exit`
    polygon, the lanelet's end); beyond it the object is on the ego's lane and
    obstacle_cruise_planner follows it. flags = (force, on_major): a car that was aligned with
    the path all along (a merge) is checked only where the ego's link is minor (on_major
    False), a car turning in across it on any link. Returns (held, hold [m], release [s]); not
    held outside junctions, where the ego passes, or past the pass judge line without meeting
    the object (then it is only followed)."""
    force, on_major = flags
    occ, lanes = scene.occ, scene.lanes
    entry_lo = occ.s_lo[row, k_in]
    idx = lane_at(lanes, entry_lo)
    if not lanes.internal[idx]:
        return False, np.nan, np.nan
    span_end = lanes.passage_end[idx]
    if lanes.major[idx] and not on_major:
        return False, np.nan, np.nan
    gone = np.inf
    for k in range(occ.t.size):
        if valid[k] and occ.s_lo[row, k] >= span_end:
            gone = occ.t[k]
            break
    held, hold, release = yield_hold(scene, (entry_lo, span_end), (occ.t[k_in], gone), force)
    if held and (force or not past_pass_judge_line(occ, row, valid, scene.ego, hold)):
        return True, hold, release
    return False, np.nan, np.nan
