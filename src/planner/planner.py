"""The planner entry point: `plan(scenario, config) -> PlanResult`, the orchestrator.

Steps, each a pure function of the input, each in its module:
1. Route the ego to its goal over the lane graph and build the Frenet reference path, with the
   road's speed limits (lanes, curves, the goal) and their backward envelopes
   (planner.road: the largest speed from which every limit ahead is met comfortably).
2. An initial guess (planner.guess): a Ruckig jerk-limited speed change from the initial
   state, capped by the envelope and parameterised in time. It warm-starts the QP and places
   the speed bounds in time.
3. The objects (planner.obstacles, their decisions in planner.rules): each one's predicted
   boxes against the ego's corridor, with the empty-scene plan's timing (planner.timing) and
   the junction's right of way, give its decision (ignore, follow, stop, yield, pass) and its
   constraint: position holds, RSS rows, stops. A static object that leaves room in the lane
   is passed by a lateral nudge (planner.nudge) instead.
4. The speed QP (planner.speed_qp) up the tier ladder (planner.speed_solve): the comfortable
   limits, then the hard ones, then a Ruckig jerk-limited emergency stop (status `fallback`).
   Objects whose constraints the empty-scene plan already keeps leave it exactly as it is.
5. Every pass is decided again against the constrained plan; the objects it no longer passes
   first are yielded to (or followed) and the QP solved again, until every pass holds.
6. The trajectory: s(t) and the lateral offset mapped back to x, y, heading; the objects whose
   boxes it still overlaps are reported (unavoidable collisions).
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence

import numpy as np

from planner.config import PlannerConfig
from planner.lanemap import LaneMap
from planner.nudge import LateralPlan, NudgeObstacle, ego_offset_range, plan_lateral
from planner.obstacles import (
    Decision,
    ObjectDecision,
    ObstacleConstraints,
    SceneAnalysis,
    SpeedCap,
    combine,
    cruise_caps,
)
from planner.pass_check import (
    _decide_again,
    _failed_passes,
)
from planner.prepared import (
    PreparedScene,
    prepare,
)
from planner.qp import (
    clear_qp_cache,
)
from planner.result import (
    PlanResult,
    _box_collisions,
    _lateral_offsets,
    _trajectory,
)
from planner.road import (
    RoadContext,
    road_context,
    road_from_state,
)
from planner.scenario import EgoState, ObjectTracks, Scenario, box_corners
from planner.speed_solve import (
    PlanStatus,
    SpeedSolution,
    _bounds_at,
    capped_envelope,
    free_plan,
    hardest_stop,
    solve_speed,
    stop_envelope,
    stopping_start,
    tier_start,
)
from planner.timing import (
    ego_timing,
)


def _satisfies(
    free: SpeedSolution,
    constraints: ObstacleConstraints,
    caps: tuple[SpeedCap, ...],
    road: RoadContext,
    cfg: PlannerConfig,
) -> bool:
    """Whether the free plan already keeps every object constraint and speed cap. Then adding
    them leaves the (convex) problem's optimum where it was, and the plan is exactly the free
    plan."""
    if free.status is not PlanStatus.OK:
        return False
    if (free.s > constraints.s_max).any() or (free.s > constraints.contact).any():
        return False
    rss = (
        free.s + cfg.obstacles.idle_time * free.v + free.v**2 / (2.0 * -cfg.obstacles.ego_min_accel)
    )
    if (rss > constraints.follow_base).any():
        return False
    if constraints.stop_s:
        decel, jerk = -cfg.limits.min_accel, -cfg.limits.min_jerk
        envelope = stop_envelope(road, min(constraints.stop_s), decel, jerk)
        tolerance = cfg.numerics.bound_tolerance
        if (free.v > _bounds_at(envelope, road.path, free.s) + tolerance).any():
            return False
    if caps:
        decel, jerk = -cfg.limits.min_accel, -cfg.limits.min_jerk
        envelope = capped_envelope(road, math.inf, caps, decel, jerk)
        tolerance = cfg.numerics.bound_tolerance
        if (free.v > _bounds_at(envelope, road.path, free.s) + tolerance).any():
            return False
    return True


def _same_speed_problem(a: ObstacleConstraints, b: ObstacleConstraints) -> bool:
    """Whether solve_speed gives the same plan under a and b: the same holds, RSS bases and
    boxes, and the same nearest stop (the only one it uses)."""
    return (
        np.array_equal(a.s_max, b.s_max)
        and np.array_equal(a.follow_base, b.follow_base)
        and np.array_equal(a.contact, b.contact)
        and min(a.stop_s, default=math.inf) == min(b.stop_s, default=math.inf)
    )


def plan_prepared(
    prepared: PreparedScene, objects: Sequence[int] | np.ndarray | None = None
) -> PlanResult:
    """Plans a prepared scene with all its objects, or only those at the indices `objects`
    (a counterfactual: the scene itself is not changed)."""
    return _plan_prepared(prepared, objects, time.perf_counter())


def _plan_prepared(
    prepared: PreparedScene, objects: Sequence[int] | np.ndarray | None, start: float
) -> PlanResult:
    """plan_prepared, its plan_time_s counted from `start` (time.perf_counter) [s]."""
    road, t = prepared.road, prepared.t
    ego = prepared.scenario.ego
    solution = prepared.free
    decisions: tuple[ObjectDecision, ...] = ()
    collisions: tuple[str, ...] = ()
    lateral: LateralPlan | None = None
    # All the objects: the scene's own tracks and analysis (no copies).
    index = None if objects is None else np.asarray(objects, dtype=int)
    present = (
        prepared.scenario.objects if index is None else prepared.scenario.objects.subset(index)
    )
    if prepared.analysis is not None and len(present):
        solution, decisions, lateral = _plan_with_objects(prepared, index, present)
    if lateral is None:
        numerics = prepared.config.numerics
        d = _lateral_offsets(solution.s, road.s0, road.d0, ego.speed, numerics)
    else:
        d = lateral.at(solution.s)
    trajectory = _trajectory(road.path, t, solution.s, solution.v, solution.a, d)
    if prepared.analysis is not None and len(present):
        collisions = _box_collisions(trajectory, ego, present)
    return PlanResult(
        status=solution.status,
        trajectory=trajectory,
        solve_time_s=solution.solve_time_s,
        iterations=solution.iterations,
        relaxed=solution.relaxed,
        plan_time_s=time.perf_counter() - start,
        path=road.path,
        decisions=decisions,
        collisions=collisions,
        speed_reused=solution is prepared.free,
    )


def plan(scenario: Scenario, config: PlannerConfig | None = None) -> PlanResult:
    """Plans the ego's trajectory for `scenario`.

    Args:
        scenario: A validated scenario (Scenario.from_dict / Scenario.load).
        config: Planner configuration; defaults to PlannerConfig().

    Returns:
        The plan. Invalid input was rejected when the scenario was built; an infeasible QP gives
        a jerk-limited emergency stop with status `fallback`, never an exception.
    """
    start = time.perf_counter()
    return _plan_prepared(prepare(scenario, config), None, start)


def _plan_with_objects(
    prepared: PreparedScene, index: np.ndarray | None, objects: ObjectTracks
) -> tuple[SpeedSolution, tuple[ObjectDecision, ...], LateralPlan | None]:
    """Decisions, the constrained speed plan and a lateral nudge if any, for the objects at
    `index` (None: all; `objects`, the scene's objects at `index`)."""
    assert prepared.analysis is not None and prepared.timing is not None
    cfg, road, free = prepared.config, prepared.road, prepared.free
    timing = prepared.timing
    ego = prepared.scenario.ego
    analysis = prepared.analysis if index is None else prepared.analysis.subset(index)

    def redo(rows: Sequence[int], change: str) -> SceneAnalysis:
        """The analysis with the objects at `rows` decided again: forced to yield
        ('force_yield') or nudged ('nudged')."""
        parts = list(analysis.parts)
        for j, part in zip(
            rows, _decide_again(prepared, analysis, objects, rows, timing, change), strict=True
        ):
            parts[j] = part
        return SceneAnalysis(analysis.occupancy, tuple(parts), analysis.t_analysis, analysis.t_plan)

    constraints = combine(analysis)
    lateral, nudged = _nudge(objects, ego, road, constraints, prepared.lane_map, cfg)
    if nudged:
        analysis = redo(nudged, "nudged")
        constraints = combine(analysis)
    solution = free
    caps = cruise_caps(
        constraints, road.s0, 0.5 * ego.length, prepared.initial, cfg.limits, cfg.obstacles
    )
    if constraints.active and not _satisfies(free, constraints, caps, road, cfg):
        solution = solve_speed(road, *prepared.initial, cfg, constraints, caps)
    # The QP time and iterations of every solve made for this plan (not only the last).
    spent, iterations, solved_again = solution.solve_time_s, solution.iterations, False
    # The pass decisions were taken against the free plan. Where other objects slow the ego
    # down, each is decided again against the constrained plan by its own criterion (a
    # crossing cleared with the time margins, a merge point passed before the object enters);
    # those the ego no longer passes first are yielded to (or followed), and the plan made
    # again, until every pass still holds. An emergency stop (fallback) is not made again:
    # more constraints cannot give a QP solution where fewer gave none, and the stop is the
    # same whatever the constraints. Nor is a plan whose speed problem the new decisions leave
    # as it was (often: the leads that slowed the ego down hold it behind the crossing for
    # longer than the yield would): every other pass was decided against it.
    for _ in range(len(objects)):
        if solution is free or solution.status is PlanStatus.FALLBACK:
            break
        failed = _failed_passes(prepared, analysis, objects, solution)
        if not failed:
            break
        analysis = redo(failed, "force_yield")
        before, constraints = constraints, combine(analysis)
        if _same_speed_problem(before, constraints):
            break
        caps = cruise_caps(
            constraints, road.s0, 0.5 * ego.length, prepared.initial, cfg.limits, cfg.obstacles
        )
        solution = solve_speed(road, *prepared.initial, cfg, constraints, caps)
        spent, iterations = spent + solution.solve_time_s, iterations + solution.iterations
        solved_again = True
    if solved_again:
        solution = SpeedSolution(
            solution.s, solution.v, solution.a, solution.status, solution.relaxed, spent, iterations
        )
    return solution, constraints.decisions, lateral


def _nudge(
    objects: ObjectTracks,
    ego: EgoState,
    road: RoadContext,
    constraints: ObstacleConstraints,
    lane_map: LaneMap,
    cfg: PlannerConfig,
) -> tuple[LateralPlan | None, tuple[int, ...]]:
    """A lateral plan around the static objects the ego would stop for, when each leaves
    room in the lane (with the indices of those 'nudged' objects); else (None, ())."""
    if not cfg.nudge.enabled:
        return None, ()
    stopping = [i for i, d in enumerate(constraints.decisions) if d.decision is Decision.STOP]
    if not stopping:
        return None, ()
    obstacles: list[NudgeObstacle] = []
    ranges: list[tuple[float, float]] = []
    path = road.path
    half_lane = np.inf
    for i in stopping:
        pts = objects.traj[i][objects.valid[i]]
        motion = np.max(np.hypot(*(pts - [objects.x[i], objects.y[i]]).T), initial=0.0)
        if objects.speed[i] >= cfg.nudge.static_speed or motion >= cfg.nudge.static_motion:
            return None, ()
        corners = box_corners(
            objects.x[i], objects.y[i], objects.heading[i], objects.length[i], objects.width[i]
        )
        cs, cd = path.to_frenet(corners)
        ob = NudgeObstacle(float(cs.min()), float(cs.max()), float(cd.min()), float(cd.max()))
        at = int(np.clip(np.searchsorted(path.s, ob.s_lo), 0, path.s.size - 1))
        half_lane = min(
            half_lane, 0.5 * lane_map.lanes[path.lane_ids[int(path.lane_index[at])]].width
        )
        room = ego_offset_range(ob, half_lane, ego.width, cfg.nudge)
        if room is None:
            return None, ()
        obstacles.append(ob)
        ranges.append(room)
    lateral = plan_lateral(
        road.s0,
        road.d0,
        obstacles,
        ranges,
        half_lane,
        (ego.length, ego.width),
        cfg.nudge,
        cfg.solver,
    )
    if lateral is None:
        return None, ()
    return lateral, tuple(stopping)


def clear_ego_caches() -> None:
    """Empties what the planner keeps per ego state (free plans, tier starts, timings), not the
    routes or the OSQP objects: the next plan of any ego solves its empty scene again."""
    road_from_state.cache_clear()
    free_plan.cache_clear()
    tier_start.cache_clear()
    stopping_start.cache_clear()
    stop_envelope.cache_clear()
    capped_envelope.cache_clear()
    hardest_stop.cache_clear()
    ego_timing.cache_clear()


def clear_caches() -> None:
    """Empties the planner's caches (road contexts, per-ego plans, and this thread's OSQP
    objects). Plans do not depend on them: the same input gives the same output with or
    without."""
    road_context.cache_clear()
    clear_ego_caches()
    clear_qp_cache()
