"""The object decisions of planner.obstacles.object_constraint in Python: the reference that
the compiled planner._kernels.object_decisions is compared with, bit for bit
(tests/planner/test_obstacles.py). It is the code the kernel replaced, step for step."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from planner.config import ObstacleConfig
from planner.frenet import ReferencePath
from planner.lanemap import LaneMap
from planner.obstacles import (
    Decision,
    EgoTiming,
    ObjectConstraint,
    ObjectDecision,
    Occupancy,
    _ignored,
    _ignored_part,
    _passage,
    _passage_span,
    _unbounded,
    _valid_occupancy,
    plan_index,
)


def conflict_margins(
    lane_map: LaneMap, path: ReferencePath, s_in: float, config: ObstacleConfig
) -> tuple[float, float, float | None]:
    """Time margins (before, after) [s] of a conflict at s_in, and the stop line [m] if the ego's
    link there is minor.

    In a junction (the path's lane at s_in is internal): Autoware's intersection module margins,
    prioritised when the ego's link state is major ('M'), else not prioritised. Outside
    junctions: the crossing-obstacle margin of obstacle_cruise_planner, both ways.
    """
    idx = path.lane_at(s_in)
    passage = _passage(lane_map, path, idx)
    if passage is None:
        return config.crossing_time_margin, config.crossing_time_margin, None
    if lane_map.lanes[path.lane_ids[idx]].link_state == "M":
        return config.priority_margin_before, config.priority_margin_after, None
    # The stop line: where the first internal lane of this junction passage starts.
    return (
        config.no_priority_margin_before,
        config.no_priority_margin_after,
        float(path.lane_start_s[passage[0]]),
    )


def junction_span(lane_map: LaneMap, path: ReferencePath, s: float) -> tuple[float, float] | None:
    """(start, end) [m] along the path of the junction passage (consecutive internal lanes)
    containing s, or None when s is not in a junction."""
    passage = _passage(lane_map, path, path.lane_at(s))
    return None if passage is None else _passage_span(path, passage)


@dataclass(frozen=True)
class _Conflict:
    """A conflict zone [s_in, s_out] [m] occupied by an object during [t_in, t_out] [s]."""

    s_in: float
    s_out: float
    t_in: float
    t_out: float


def _yield_or_pass(
    lane_map: LaneMap,
    path: ReferencePath,
    conflict: _Conflict,
    ego: EgoTiming,
    config: ObstacleConfig,
    force: bool,
) -> tuple[float, float] | None:
    """None when the ego passes (clears the zone `before` s ahead of the object, or enters
    `after` s behind it); else (hold, release): the ego centre stays at or before `hold` [m]
    until `release` [s]. A minor link holds at the stop line."""
    half_len = 0.5 * ego.length
    before, after, stop_line = conflict_margins(lane_map, path, conflict.s_in, config)
    ego_in = ego.time_at(conflict.s_in - half_len)
    ego_out = ego.time_at(conflict.s_out + half_len)
    passes = ego_out + before <= conflict.t_in or ego_in >= conflict.t_out + after
    if passes and not force:
        return None
    hold = conflict.s_in - config.yield_distance - half_len
    if stop_line is not None:
        hold = min(hold, stop_line - half_len)
    return float(hold), conflict.t_out + after


def _past_judge_line(
    ego: EgoTiming, held: tuple[float, float], occ: Occupancy, i: int, valid: np.ndarray
) -> bool:
    """Whether the ego goes on instead of holding at held = (hold [m], release [s]) for object
    i of the occupancy (`valid` (T,) its occupancy that can matter): past the pass judge line
    (Autoware's behaviour velocity modules, e.g. blind spot and no stopping area, judge no stop
    past it, to avoid a rapid brake; here it is where the ego can no longer stop before the
    stop position), unless its timing meets the object in the corridor at an analysis step."""
    return not ego.can_hold(*held) and not _meets(ego, occ, i, valid)


def _meets(
    ego: EgoTiming, occ: Occupancy, i: int, valid: np.ndarray, until: float = math.inf
) -> bool:
    """Whether the ego, moving as `ego` times it, overlaps object i's occupancy of the corridor
    at an analysis step where it can matter (`valid` (T,)), up to time `until` [s]."""
    half_len = 0.5 * ego.length
    s_e = ego.positions_at(occ.t)
    meets = valid & (occ.s_lo[i] <= s_e + half_len) & (occ.s_hi[i] >= s_e - half_len)
    return bool((meets & (occ.t <= until)).any())


def reference_object_constraint(
    lane_map: LaneMap,
    path: ReferencePath,
    occ: Occupancy,
    i: int,
    oid: str,
    ego: EgoTiming,
    s0: float,
    t_plan: np.ndarray,
    config: ObstacleConfig,
    force_yield: bool = False,
    nudged: bool = False,
    s_end: float = math.inf,
    valid: np.ndarray | None = None,
) -> ObjectConstraint:
    """The decision and constraint for object i of the occupancy (see the module docstring).
    `valid` (T,) is its occupancy that can matter (_valid_occupancy) when the caller has
    computed it and found the object not ignored (as analyse does); else None."""
    n1 = t_plan.size
    t_an = occ.t
    dt_an = config.analysis_dt
    half_len = 0.5 * ego.length
    front0, rear0 = s0 + half_len, s0 - half_len
    none = _unbounded(n1)

    def part(
        decision: ObjectDecision,
        s_max: np.ndarray = none,
        follow_base: np.ndarray = none,
        stops: tuple[float, ...] = (),
        contact: np.ndarray = none,
    ) -> ObjectConstraint:
        return ObjectConstraint(decision, s_max, follow_base, contact, stops)

    def held_bound(hold: float, release: float) -> tuple[np.ndarray, tuple[float, ...]]:
        bound = np.where(t_plan <= release, hold, np.inf)
        return bound, ((hold,) if release > t_plan[-1] else ())

    if nudged:
        return part(ObjectDecision(oid, Decision.NUDGE))
    if valid is None:
        valid = _valid_occupancy(occ.inside[i], occ.s_lo[i], occ.s_hi[i], rear0, s_end)
        if _ignored(valid, occ.inside[i], occ.s_hi[i], front0, config.behind_tolerance):
            return _ignored_part(oid, n1)
    k_in = int(valid.argmax())
    ks = np.flatnonzero(valid)
    lead = bool(valid[0] and occ.aligned[i, 0])
    merging = not lead and bool(occ.aligned[i, ks].all()) and bool(valid[k_in:].all())
    if not (lead or merging):
        # Crossing: a conflict zone and an occupancy window.
        k_out = int(ks[-1])
        conflict = _Conflict(
            s_in=float(occ.s_lo[i, ks].min()),
            s_out=float(occ.s_hi[i, ks].max()),
            t_in=float(t_an[k_in]),
            t_out=math.inf if k_out == t_an.size - 1 else float(t_an[k_out]),
        )
        zone, window = (conflict.s_in, conflict.s_out), (conflict.t_in, conflict.t_out)
        held = _yield_or_pass(lane_map, path, conflict, ego, config, force_yield)
        if held is not None and not force_yield and _past_judge_line(ego, held, occ, i, valid):
            held = None
        if held is None:
            return part(ObjectDecision(oid, Decision.PASS, zone, window))
        bound, held_stops = held_bound(*held)
        decided = ObjectDecision(oid, Decision.YIELD, zone, window, held[0])
        return part(decided, bound, stops=held_stops)
    rear = np.where(valid, occ.s_lo[i], np.nan)
    v_obj = occ.speed_along[i]
    decision = Decision.FOLLOW
    hold: float | None = None
    s_max = none
    stops: tuple[float, ...] = ()
    if merging:
        entry = (float(occ.s_lo[i, k_in]), float(occ.s_hi[i, k_in]))
        ahead = ego.time_at(entry[1] + half_len) <= t_an[k_in]
        let_in = (
            ahead
            and _meets(ego, occ, i, valid, float(t_plan[-1]))
            and ego.stays_behind(occ.t[valid], occ.s_lo[i, valid] - config.contact_margin)
        )
        if not force_yield and ahead and not let_in:
            # The ego is past the merge point before the object enters: it merges behind.
            # Unless, faster, it would run into the ego within the plan, and the ego can still
            # let it in ahead (its hardest stop stays behind the object's box): then it does.
            # (Beyond the plan the next plans will see; where even the hardest stop meets it,
            # braking would not avoid it.)
            window = (float(t_an[k_in]), math.inf)
            return part(ObjectDecision(oid, Decision.PASS, entry, window, merging=True))
        span = junction_span(lane_map, path, float(occ.s_lo[i, k_in]))
        if span is not None and conflict_margins(lane_map, path, span[0], config)[2] is not None:
            # Merging into the ego's exit from a foe lane while the ego's link is minor:
            # a conflict like a crossing, held at the stop line, then followed.
            gone = np.flatnonzero(valid & (occ.s_lo[i] >= span[1]))
            conflict = _Conflict(
                s_in=float(occ.s_lo[i, k_in]),
                s_out=span[1],
                t_in=float(t_an[k_in]),
                t_out=float(t_an[gone[0]]) if gone.size else math.inf,
            )
            held = _yield_or_pass(lane_map, path, conflict, ego, config, force_yield)
            if held is not None and (force_yield or not _past_judge_line(ego, held, occ, i, valid)):
                # (Past the pass judge line, and not met there, it is followed, not waited for.)
                s_max, stops = held_bound(*held)
                decision, hold = Decision.YIELD, held[0]
    if float(v_obj[ks].max()) < config.stop_speed_threshold:
        # Slow or stopped on the path: stop stop_margin behind it, wherever it is
        # predicted, and be able to stop behind its final position beyond the horizon.
        block = rear - config.stop_margin - half_len
        final_block = float(block[ks[-1]])
        plan_idx = plan_index(t_plan, dt_an, t_an.size)
        bound = np.where(valid[plan_idx], block[plan_idx], np.inf)
        if lead:
            bound = np.minimum(bound, final_block)
        bound = np.minimum(s_max, np.where(np.isnan(bound), np.inf, bound))
        first = float(bound.min()) if np.isfinite(bound).any() else final_block
        return part(
            ObjectDecision(oid, Decision.STOP, block_s=first), bound, stops=(*stops, final_block)
        )
    base = (
        rear
        - half_len
        - config.safe_distance_margin
        + v_obj**2 / (2.0 * abs(config.object_min_accel))
    )
    plan_idx = plan_index(t_plan, dt_an, t_an.size)
    at = valid[plan_idx]
    base_plan = np.where(at, base[plan_idx], np.inf)
    base_plan = np.where(np.isnan(base_plan), np.inf, base_plan)
    # The ego's front kept contact_margin behind the box (the rear is finite where valid).
    contact = np.where(at, rear[plan_idx] - half_len - config.contact_margin, np.inf)
    # Beyond the prediction it holds its last position: be able to stop behind it.
    if v_obj[ks[-1]] < config.stop_speed_threshold:
        stops = (*stops, float(rear[ks[-1]]) - config.stop_margin - half_len)
    return part(ObjectDecision(oid, decision, block_s=hold), s_max, base_plan, stops, contact)
