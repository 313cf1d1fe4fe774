"""Which rule applies to an object, from its corridor occupancy and the ego's free plan.

- ignore: none of its occupancy can matter, or it is following traffic (rules.corridor);
- a lead (in the corridor and moving along the path at t = 0), a car merging into the path
  (aligned with it wherever it matters, from when it enters on until it leaves) or turning into
  it in a junction (across the corridor first, then along it: turning_in): stopped for when
  slow (rules.obstacle_stop), else followed (rules.cruise) from when it moves along the path; a
  merging or turning car is first checked against the ego's free plan: the ego passes it when
  it is past the merge point first (unless it must let it in: rules.intersection.merge_ahead),
  else yields to it while it is in the junction passage (rules.intersection.merge_hold); it is
  followed or stopped for only as obstacle_cruise_planner's outside obstacles are
  (rules.cruise.outside_cruise_target), where the ego's plan would run into it, or where it
  is forced (a pass that the plan with the other objects no longer keeps);
- anything else crosses the path: yield or pass (rules.intersection.yield_hold), unless past the
  pass judge line.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from planner.rules.compile import np_maximum, np_minimum, rule
from planner.rules.corridor import following_traffic, last_step, occupancy_matters
from planner.rules.cruise import follow_bounds, outside_cruise_target
from planner.rules.intersection import (
    held_bound,
    lane_at,
    merge_ahead,
    merge_hold,
    past_pass_judge_line,
    yield_hold,
)
from planner.rules.obstacle_stop import is_slow, stop_bounds
from planner.rules.timing import meets
from planner.rules.types import (
    CorridorOccupancy,
    Decided,
    DecisionScene,
    EgoTimes,
    PlanGrid,
    RouteLanes,
    RuleParameters,
)

# Decision codes, in planner.obstacles.Decision's order.
IGNORE, STOP, FOLLOW, YIELD, PASS = 0, 1, 2, 3, 4
# Bits of Decided.bounds_set.
S_MAX, FOLLOW_BASE, CONTACT = 1, 2, 4


@rule
def crossing_zone(
    scene: DecisionScene, row: int, valid: np.ndarray, k_in: int
) -> tuple[tuple[float, float], tuple[float, float]]:
    """A crossing object's conflict zone (s_in, s_out) [m], the extent of its occupancy that
    matters, and its window (t_in, t_out) [s] there (t_out = inf if it is still there at the
    analysis horizon)."""
    occ = scene.occ
    lo, hi = np.nan, np.nan
    k_last = k_in
    for k in range(occ.t.size):
        if not valid[k]:
            continue
        lo = occ.s_lo[row, k] if np.isnan(lo) else np_minimum(lo, occ.s_lo[row, k])
        hi = occ.s_hi[row, k] if np.isnan(hi) else np_maximum(hi, occ.s_hi[row, k])
        k_last = k
    t_out = np.inf if k_last == occ.t.size - 1 else occ.t[k_last]
    return (lo, hi), (occ.t[k_in], t_out)


@rule
def turning_in(scene: DecisionScene, row: int, valid: np.ndarray, k_in: int) -> int:
    """For an object that crosses the corridor first and then moves along the path (a car
    turning into the ego's path ahead of it inside a junction): the first step from which it is
    aligned with the path and in the corridor up to the last step where its occupancy matters;
    -1 when it is not such a car (it leaves the corridor, is never aligned, or enters it
    outside a junction passage)."""
    occ = scene.occ
    k_last = last_step(valid)
    if not occ.aligned[row, k_last]:
        return -1
    k_from = k_last
    while k_from > k_in and valid[k_from - 1] and occ.aligned[row, k_from - 1]:
        k_from -= 1
    if k_from == k_in:
        return -1
    if not scene.lanes.internal[lane_at(scene.lanes, occ.s_lo[row, k_in])]:
        return -1
    return k_from


@rule
def decide_object(
    scene: DecisionScene, row: int, force: bool, out: Decided, r: int, valid: np.ndarray
) -> None:
    """Decides object `row` of the scene's occupancy (forced to yield where `force` says so)
    and writes row r of `out`; valid (T,) is scratch."""
    occ, grid, params = scene.occ, scene.grid, scene.params
    s_max, follow_base, contact = out.bounds[r, 0], out.bounds[r, 1], out.bounds[r, 2]
    s_max[:] = np.inf
    out.n_stops[r] = 0
    out.code[r] = IGNORE
    out.merging[r] = False
    out.bounds_set[r] = 0
    out.zone[r, :] = np.nan
    out.window[r, :] = np.nan
    out.block_s[r] = np.nan
    half_len = grid.half_len
    k_in = occupancy_matters(occ, row, grid.s0 - half_len, grid.s_end, valid)
    if k_in < 0 or following_traffic(occ, row, grid.s0 + half_len, params.behind_tolerance):
        return
    lead = bool(valid[0] and occ.aligned[row, 0])
    k_last = last_step(valid)
    all_aligned, valid_from_in = True, True
    for k in range(occ.t.size):
        if valid[k] and not occ.aligned[row, k]:
            all_aligned = False
        if k_in <= k <= k_last and not valid[k]:
            valid_from_in = False
    merging = not lead and all_aligned and valid_from_in
    k_from = k_in
    if not (lead or merging):
        k_from = turning_in(scene, row, valid, k_in)
    if not (lead or merging) and k_from < 0:
        zone, window = crossing_zone(scene, row, valid, k_in)
        out.zone[r, 0], out.zone[r, 1] = zone
        out.window[r, 0], out.window[r, 1] = window
        held, hold, release = yield_hold(scene, zone, window, force)
        if held and not force and past_pass_judge_line(occ, row, valid, scene.ego, hold):
            held = False
        if not held:
            out.code[r] = PASS
            return
        out.code[r] = YIELD
        out.block_s[r] = hold
        _add_hold(out, r, grid.t_plan, (hold, release))
        return
    out.code[r] = FOLLOW
    if not lead:
        # Merging (aligned from k_in on) or turning in (aligned from k_from on, across the path
        # in the junction before): passed when the ego is past the merge point first, else
        # checked as a conflict in the junction passage, then followed from k_from on.
        ahead, let_in = merge_ahead(scene, row, valid, k_from)
        if not force and ahead and not let_in:
            out.code[r] = PASS
            out.merging[r] = True
            out.zone[r, 0], out.zone[r, 1] = occ.s_lo[row, k_from], occ.s_hi[row, k_from]
            out.window[r, 0], out.window[r, 1] = occ.t[k_from], np.inf
            return
        held, hold, release = merge_hold(scene, row, valid, k_in, (force, not merging))
        if held:
            out.code[r] = YIELD
            out.block_s[r] = hold
            _add_hold(out, r, grid.t_plan, (hold, release))
        # Followed: a cruise target now, a pass the plan with the other objects no longer
        # keeps, or in the ego's way (its free plan would run into it).
        followed = (
            force
            or outside_cruise_target(occ, row, valid, k_in, params)
            or meets(occ, row, valid, scene.ego, np.inf)
        )
        for k in range(k_from):
            valid[k] = False
        if not followed:
            # Neither followed nor stopped for (only yielded to, if held).
            if not held:
                out.code[r] = IGNORE
            return
    if is_slow(occ, row, valid, params):
        first, final_block = stop_bounds(occ, row, valid, lead, (grid, params), s_max)
        out.code[r] = STOP
        out.bounds_set[r] |= S_MAX
        out.block_s[r] = first
        _add_stop(out, r, final_block)
        return
    final_stop = follow_bounds(occ, row, valid, (grid, params), follow_base, contact)
    out.bounds_set[r] |= FOLLOW_BASE | CONTACT
    if not np.isnan(final_stop):
        _add_stop(out, r, final_stop)


@rule
def _add_hold(out: Decided, r: int, t_plan: np.ndarray, held: tuple[float, float]) -> None:
    """Row r's s_max becomes the hold `held` (hold [m], release [s]); a stop if it outlasts the
    plan."""
    if held_bound(t_plan, held, out.bounds[r, 0]):
        _add_stop(out, r, held[0])
    out.bounds_set[r] |= S_MAX


@rule
def _add_stop(out: Decided, r: int, stop: float) -> None:
    """Appends a stop [m] to row r's stops for the envelope."""
    out.stops[r, out.n_stops[r]] = stop
    out.n_stops[r] += 1


@rule
def decide_rows(
    scene: tuple[tuple[Any, ...], ...],
    rows: np.ndarray,
    force: np.ndarray,
    n1: int,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Decides the objects at `rows` (M,) of the occupancy, each forced to yield where `force`
    (M,) says so, on a planner grid of n1 steps. Returns the Decided of the M rows packed in
    three arrays (few to return to Python): (M, 4) ints (code, bounds_set, n_stops, merging),
    (M, 8) floats (zone, window, block_s, stops) and the bounds (M, 3, n1). `scene` is a
    DecisionScene as plain tuples (its records too), named again here: numba types a plain
    tuple from Python in a few hundred nanoseconds, a NamedTuple in tens of microseconds."""
    named = DecisionScene(
        CorridorOccupancy(*scene[0]),
        EgoTimes(*scene[1]),
        RouteLanes(*scene[2]),
        RuleParameters(*scene[3]),
        PlanGrid(*scene[4]),
    )
    m = rows.size
    ints = np.empty((m, 4), dtype=np.int64)
    floats = np.empty((m, 8))
    bounds = np.empty((m, 3, n1))
    decided = Decided(
        code=ints[:, 0],
        merging=np.empty(m, dtype=np.bool_),
        bounds_set=ints[:, 1],
        zone=floats[:, 0:2],
        window=floats[:, 2:4],
        block_s=floats[:, 4],
        stops=floats[:, 5:8],
        n_stops=ints[:, 2],
        bounds=bounds,
    )
    valid = np.empty(named.occ.t.size, dtype=np.bool_)
    for r in range(m):
        decide_object(named, rows[r], force[r], decided, r, valid)
        ints[r, 3] = decided.merging[r]
    return ints, floats, bounds
