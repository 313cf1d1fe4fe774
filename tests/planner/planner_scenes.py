"""Scene builders shared by the planner tests (known geometry of maps/town01_t)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from planner import PlanResult, Scenario
from planner.lanemap import load_map
from planner.predict import along_route, ego_dict, object_dict, standing

SOUTH = -math.pi / 2
NORTH = math.pi / 2
EAST = 0.0
ego = ego_dict  # the scene builders' name for it
WEST = math.pi
V_LIMIT = 13.89  # [m/s]
STOP_LINE_STEM_X = -8.0  # [m] the stem's lane ends at the junction's edge
# Goals on each exit arm.
GOAL_BOTTOM = (-2.0, -250.0)
GOAL_TOP = (2.0, 250.0)
GOAL_LEFT = (-250.0, 2.0)


def car(
    oid: str,
    x: float,
    y: float,
    heading: float,
    speed: float,
    goal: tuple[float, float] | None = None,
    **motion: Any,
) -> dict:
    """A 5.0 x 2.1 m car predicted along its lane route to `goal` (standing still if None)."""
    lane_map = load_map("town01_t")
    if goal is None or (speed == 0.0 and not motion):
        pts = standing((x, y))
    else:
        pts = along_route(lane_map, (x, y), heading, goal, speed, **motion)
    return object_dict(oid, x, y, heading, speed, pts)


def scene(ego_state: dict, *objects: dict) -> Scenario:
    return Scenario.from_dict({"map": "town01_t", "ego": ego_state, "objects": list(objects)})


def ade(a: PlanResult, b: PlanResult) -> float:
    """The paper's eq. 2: mean distance between the ego positions of two plans [m]."""
    return float(
        np.mean(np.hypot(a.trajectory.x - b.trajectory.x, a.trajectory.y - b.trajectory.y))
    )


def identical(a: PlanResult, b: PlanResult) -> bool:
    """Bit-for-bit equal trajectories."""
    ta, tb = a.trajectory, b.trajectory
    return all(
        np.array_equal(getattr(ta, f), getattr(tb, f)) for f in ("x", "y", "heading", "speed")
    )
