"""Simple predicted trajectories for hypothetical objects (examples, tests, heatmaps).

Real predictions come from SUMO's ground truth (counterfactual.traffic); these make objects that
drive along a lane route at a speed profile, or stand still.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from planner.frenet import build_reference_path
from planner.lanemap import LaneMap
from planner.route import find_route


def along_route(
    lane_map: LaneMap,
    xy: ArrayLike,
    heading: float,
    goal_xy: ArrayLike,
    speed: float,
    grid: tuple[float, int] = (0.5, 20),
    accel: float = 0.0,
    delay: float = 0.0,
) -> np.ndarray:
    """Centre positions (steps, 2) [m] at t = dt, 2 dt, ... of an object driving its lane route
    (grid = (dt [s], steps)).

    The object follows the lane centre lines from its position to goal_xy: it waits `delay`
    seconds, then moves at `speed` [m/s] changing at `accel` [m/s^2] (never below 0), and stops
    at the goal.

    Raises:
        planner.route.RouteError: when the object is off the road or the goal is unreachable.
    """
    route = find_route(lane_map, np.asarray(xy, float), heading, np.asarray(goal_xy, float))
    path = build_reference_path(lane_map, route.lane_ids)
    s0, _ = path.to_frenet(np.asarray(xy, float))
    s_goal = float(path.lane_start_s[-1] + route.goal_s)
    dt, steps = grid
    t = np.arange(1, steps + 1) * dt
    moving = np.maximum(t - delay, 0.0)
    if accel < 0.0 and speed > 0.0:
        moving = np.minimum(moving, speed / -accel)
    travelled = speed * moving + 0.5 * accel * moving**2
    s = np.minimum(float(s0) + np.maximum(travelled, 0.0), s_goal)
    x, y, _ = path.to_cartesian(s)
    return np.stack([x, y], axis=-1)


def standing(xy: ArrayLike, steps: int = 20) -> np.ndarray:
    """Positions (steps, 2) [m] of an object that stays where it is."""
    return np.repeat(np.asarray(xy, float).reshape(1, 2), steps, axis=0)


def ego_dict(
    x: float, y: float, heading: float, speed: float, goal: tuple[float, float]
) -> dict[str, object]:
    """The ego of the scenario JSON format: position [m], heading [rad], speed [m/s] and the
    goal (x, y) [m] (the default 5.0 x 2.1 m box, DEFAULT_EGO_LENGTH and _WIDTH)."""
    return {
        "x": x,
        "y": y,
        "heading": heading,
        "speed": speed,
        "goal": {"x": goal[0], "y": goal[1]},
    }


def object_dict(
    oid: str,
    x: float,
    y: float,
    heading: float,
    speed: float,
    points: ArrayLike,
    dt: float = 0.5,
    size: tuple[float, float] = (5.0, 2.1),
) -> dict[str, object]:
    """One vehicle of the scenario JSON format (a 5.0 x 2.1 m car by default, the paper's only
    object type; size = (length, width) [m]), with its predicted centre positions `points`
    (K, 2) [m] at t = dt, 2 dt, ..."""
    return {
        "id": oid,
        "class": "vehicle",
        "length": size[0],
        "width": size[1],
        "x": x,
        "y": y,
        "heading": heading,
        "speed": speed,
        "predicted_trajectory": {"dt": dt, "points": np.asarray(points, float).tolist()},
    }
