"""Cruise: follow a lead at the RSS distance, never into its box.

Follows Autoware's obstacle_cruise_planner: the safe distance to a lead is RSS's,
    d_rss = v_e t_idle + v_e^2 / (2 |a_e|) - v_o^2 / (2 |a_o|) + safe_distance_margin,
with t_idle (`idling_time`, 2 s), a_e (`min_ego_accel_for_rss`, -1 m/s^2), a_o
(`min_object_accel_for_rss`, -1 m/s^2) and the margin (`safe_distance_margin`, 6 m). The
speed QP keeps s_k + t_idle v_k + v_k^2 / (2 |a_e|) <= follow_base_k, the right-hand side built
here from the lead's rear; the ego-speed terms are linearised by the speed solve.

A lead in the corridor at t = 0 also sets a velocity limit from the gap now, as the
planner's PID cruise does (obstacle_cruise_planner pid_based_planner, the velocity limit based
planner that autoware_launch runs): with d the gap from the ego's front to the lead's rear and
e = (d - d_rss) / d its relative error,
    v_limit = max(min_cruise_target_vel, v_e + kp sign(e) e^2 (x output_ratio_during_accel
              where e > 0)),
sent to the velocity smoother, which holds the whole plan at or below the ego's speed and, from
where min_accel_during_cruise reaches it, at or below v_limit (cruise_speed; the speed solve
applies it as planner.speed_solve.SpeedCap). The limit reads only the state now, not the lead's
predicted path: a lead too close slows the ego down even if it turns off the ego's path soon.

A car not yet in the corridor (merging, or turning in) is a cruise target only as the planner's
"outside" obstacles are (outside_cruise_target): its box within max_lat_margin of the ego's
band now, its speed at or above the outside obstacles' velocity threshold, and its predicted
path overlapping the ego's for the overlap time threshold; else this plan neither follows nor
stops for it (the next plan, with it on the path, does), unless the ego's plan would run into
it (rules.decide: then it is followed all the same).
"""

from __future__ import annotations

import math

import numpy as np

from planner.config import ObstacleConfig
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


def cruise_speed(gap: float, v_ego: float, v_obj: float, config: ObstacleConfig) -> float:
    """The cruise's velocity limit [m/s] for a lead whose rear is `gap` [m] ahead of the ego's
    front, the ego at v_ego and the lead at v_obj [m/s] along the path (module docstring; the
    PID's integral and derivative terms, and its low-pass filters, have nothing to act on in
    one plan). A gap of 0 or less gives the floor, cruise_min_speed. (Plain Python: it runs
    once per lead and plan, outside the decisions.)"""
    if gap <= 0.0:
        return config.cruise_min_speed
    d_rss = (
        v_ego * config.idle_time
        + v_ego * v_ego / (2.0 * -config.ego_min_accel)
        - v_obj * v_obj / (2.0 * -config.object_min_accel)
        + config.safe_distance_margin
    )
    error = (gap - d_rss) / gap
    change = config.cruise_kp * math.copysign(error * error, error)
    if change > 0.0:
        change *= config.cruise_accel_ratio
    return max(config.cruise_min_speed, v_ego + change)


@rule
def outside_cruise_target(
    occ: CorridorOccupancy, row: int, valid: np.ndarray, k_in: int, params: RuleParameters
) -> bool:
    """Whether object `row`, in the corridor only from step k_in on (`valid` (T,): where its
    occupancy matters), is followed: within the cruise band at t = 0 (obstacle_cruise_planner
    behavior_determination.cruise.max_lat_margin), at outside_cruise_speed or faster then
    (outside_obstacle.obstacle_velocity_threshold) and in the corridor for outside_cruise_overlap
    or longer (ego_obstacle_overlap_time_threshold)."""
    k_last = last_step(valid)
    return bool(
        occ.in_band0[row]
        and occ.speed0[row] >= params.outside_cruise_speed
        and occ.t[k_last] - occ.t[k_in] >= params.outside_cruise_overlap
    )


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
