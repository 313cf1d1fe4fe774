"""Cruise: follow a lead at the RSS distance, never into its box.

Follows Autoware's obstacle_cruise_planner: the safe distance to a lead is RSS's,
    d_rss = v_e t_idle + v_e^2 / (2 |a_e|) - v_o^2 / (2 |a_o|) + safe_distance_margin,
with t_idle (`idling_time`, 2 s), a_e (`min_ego_accel_for_rss`, -1 m/s^2), a_o
(`min_object_accel_for_rss`, -1 m/s^2) and the margin (`safe_distance_margin`, 6 m). The
speed QP keeps s_k + t_idle v_k + v_k^2 / (2 |a_e|) <= follow_base_k, the right-hand side built
here from the lead's rear; the ego-speed terms are linearised by the speed solve.
"""

from __future__ import annotations

import numpy as np

from planner.rules.compile import rule
from planner.rules.corridor import last_step
from planner.rules.obstacle_stop import plan_step, stop_position
from planner.rules.types import CorridorOccupancy, PlanGrid, RuleParameters


@rule
def rss_base(s_rear: float, v_obj: float, grid: PlanGrid, params: RuleParameters) -> float:
    """The RSS row's right-hand side [m] for a lead whose rear is at s_rear [m] at speed v_obj
    [m/s]: s_rear - L / 2 - safe_distance_margin + v_o^2 / (2 |a_o|) (inf where that is NaN)."""
    base = (
        s_rear - grid.half_len - params.safe_distance_margin + v_obj * v_obj / params.object_decel2
    )
    return np.inf if np.isnan(base) else base


@rule
def contact_bound(s_rear: float, grid: PlanGrid, params: RuleParameters) -> float:
    """The ego centre's bound [m] that keeps its front contact_margin behind the lead's rear."""
    return s_rear - grid.half_len - params.contact_margin


@rule
def follow_bounds(
    occ: CorridorOccupancy,
    row: int,
    valid: np.ndarray,
    scene_grid: tuple[PlanGrid, RuleParameters],
    follow_base: np.ndarray,
    contact: np.ndarray,
) -> float:
    """Writes the RSS right-hand side follow_base (N1,) and the box's bound contact (N1,) [m]
    wherever object `row` is predicted in the corridor (inf elsewhere). Returns the stop
    behind its final position when it ends slower than stop_speed_threshold (beyond the
    prediction it holds there), else NaN."""
    grid, params = scene_grid
    steps = occ.t.size
    for j in range(grid.t_plan.size):
        at = plan_step(grid.t_plan[j], grid, steps)
        base, box = np.inf, np.inf
        if valid[at]:
            base = rss_base(occ.s_lo[row, at], occ.speed[row, at], grid, params)
            box = contact_bound(occ.s_lo[row, at], grid, params)
        follow_base[j] = base
        contact[j] = box
    k_last = last_step(valid)
    if occ.speed[row, k_last] < params.stop_speed_threshold:
        return stop_position(occ.s_lo[row, k_last], grid, params)
    return np.nan
