"""The ego's road: its route, Frenet reference path and speed limits (the part of a plan that
depends on the ego's pose and goal alone; cached per pose and goal)."""

from __future__ import annotations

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
    """

    path: ReferencePath
    s0: float
    d0: float
    s_goal: float
    road_limit: np.ndarray
    envelopes: Mapping[float, np.ndarray]
    lane_map: LaneMap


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
    road = np.minimum(
        path.speed_limit,
        curve_speed_limit(path.curvature, limits.max_lateral_accel, limits.min_curve_speed),
    )
    road = np.where(path.s >= s_goal, 0.0, road)
    road.setflags(write=False)
    envelopes = {}
    for decel, jerk in (
        (-limits.min_accel, -limits.min_jerk),
        (-limits.hard_min_accel, -limits.hard_min_jerk),
    ):
        envelopes[decel] = backward_envelope(path.s, road, decel, jerk)
        envelopes[decel].setflags(write=False)
    return RoadContext(
        path=path,
        s0=float(s_arr),
        d0=float(d_arr),
        s_goal=s_goal,
        road_limit=road,
        envelopes=envelopes,
        lane_map=lane_map,
    )
