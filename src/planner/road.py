"""The ego's road: its route, Frenet reference path and speed limits (the part of a plan that
depends on the ego's pose and goal alone; cached per pose and goal), and those limits as the
ego's state relaxes them (road_from_state; cached per road and state)."""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from planner.config import LimitsConfig
from planner.frenet import ReferencePath, build_reference_path
from planner.lanemap import LaneMap, load_map
from planner.profiles import (
    backward_envelope,
    curve_speed_limit,
    lateral_filter_floor,
)
from planner.route import find_route


@dataclass(frozen=True, eq=False)
class RoadContext:
    """Everything about the ego's road that does not depend on the objects (compared and
    hashed by identity: road_context caches one per ego pose and goal).

    Attributes:
        path: The Frenet reference path along the route.
        s0: Ego position along the path [m].
        d0: Ego lateral offset from the path [m].
        s_goal: Goal position along the path [m]; the plan stops there.
        road_limit: (K,) lane and curve speed limit [m/s], 0 from the goal on.
        envelopes: Jerk-aware backward envelopes (K,) of road_limit [m/s], keyed by the
            deceleration magnitude they were built with [m/s^2] (the comfortable and the hard
            one, each with its tier's jerk).
        lane_map: The map the route was found on (for the objects' right of way).
        curve_limit: (K,) the curve speed limit alone [m/s] (curve_speed_limit).
    """

    path: ReferencePath
    s0: float
    d0: float
    s_goal: float
    road_limit: np.ndarray
    envelopes: Mapping[float, np.ndarray]
    lane_map: LaneMap
    curve_limit: np.ndarray


@functools.lru_cache(maxsize=4096)
def road_context(
    map_name: str,
    ego_xy: tuple[float, float],
    ego_heading: float,
    goal_xy: tuple[float, float],
    path_resolution: float,
    limits: LimitsConfig,
) -> RoadContext:
    """Route, reference path and road speed limits for an ego pose and goal (cached: the
    counterfactual labeller plans the same ego once per object)."""
    lane_map = load_map(map_name)
    route = find_route(lane_map, np.array(ego_xy), ego_heading, np.array(goal_xy))
    path = build_reference_path(lane_map, route.lane_ids, path_resolution)
    s_arr, d_arr = path.to_frenet(np.array(ego_xy))
    s_goal = float(path.lane_start_s[-1] + route.goal_s)
    curve = curve_speed_limit(path.curvature, limits.max_lateral_accel, limits.min_curve_speed)
    curve.setflags(write=False)
    road = _road_limit(path, curve, s_goal)
    return RoadContext(
        path=path,
        s0=float(s_arr),
        d0=float(d_arr),
        s_goal=s_goal,
        road_limit=road,
        envelopes=_envelopes(path, road, limits),
        lane_map=lane_map,
        curve_limit=curve,
    )


def _road_limit(path: ReferencePath, curve: np.ndarray, s_goal: float) -> np.ndarray:
    """(K,) the lane limit and the curve limit (K,) [m/s], 0 from the goal s_goal [m] on
    (read-only)."""
    road = np.where(path.s >= s_goal, 0.0, np.minimum(path.speed_limit, curve))
    road.setflags(write=False)
    return road


def _envelopes(
    path: ReferencePath, road: np.ndarray, limits: LimitsConfig
) -> dict[float, np.ndarray]:
    """The backward envelopes of the road limit (K,) [m/s] for the comfortable and the hard
    deceleration, each with its tier's jerk (read-only)."""
    envelopes = {}
    for decel, jerk in (
        (-limits.min_accel, -limits.min_jerk),
        (-limits.hard_min_accel, -limits.hard_min_jerk),
    ):
        envelopes[decel] = backward_envelope(path.s, road, decel, jerk)
        envelopes[decel].setflags(write=False)
    return envelopes


@functools.lru_cache(maxsize=4096)
def road_from_state(
    road: RoadContext, initial: tuple[float, float], limits: LimitsConfig
) -> RoadContext:
    """The road's limits from the ego's state initial = (v0 [m/s], a0 [m/s^2]), as Autoware's
    velocity smoother takes the curves: its lateral acceleration filter (enable_smooth_limit)
    never sets the curve limit below the speed the ego keeps braking from its state at
    normal.min_jerk down to min_decel_for_lateral_acc_lim_filter (profiles.
    lateral_filter_floor), so a curve too near for that deceleration is taken faster than
    sqrt(a_lat / kappa) rather than braked for harder. The road itself (same object) where the
    floor raises no limit; cached per road and state."""
    path = road.path
    v0, a0 = initial
    decel, jerk = -limits.lateral_filter_min_accel, -limits.min_jerk
    peak = v0 + max(a0, 0.0) ** 2 / (2.0 * jerk)
    # The floor never exceeds the ego's peak speed, and is 0 once that braking has stopped:
    # where no curve within 1.5 times its distance (ramp, then the full deceleration) is
    # slower than the peak, the floor raises nothing (and is not integrated).
    reach = peak * (max(a0, 0.0) + decel) / jerk + peak * peak / (2.0 * decel)
    near = (path.s >= road.s0) & (path.s <= road.s0 + 1.5 * reach + 1.0)
    if not near.any() or road.curve_limit[near].min() >= peak:
        return road
    floor = lateral_filter_floor(
        path.s,
        road.s0,
        initial,
        limits.min_jerk,
        (limits.lateral_filter_min_accel, limits.max_accel),
    )
    curve = np.maximum(road.curve_limit, floor)
    limit = _road_limit(path, curve, road.s_goal)
    if np.array_equal(limit, road.road_limit):
        return road
    return dataclasses.replace(road, road_limit=limit, envelopes=_envelopes(path, limit, limits))
