"""Hand-made closed-loop scenes on the built-in map (real SUMO, real planner)."""

from __future__ import annotations

import numpy as np

from counterfactual.closed_loop import ClosedLoopConfig, ScriptedScene
from counterfactual.network import lane_point
from counterfactual.sampling import EgoSample
from counterfactual.traffic import ScriptedVehicle
from planner.lanemap import load_map
from planner.route import find_route

# The ego on the stem, 20 m before its stop line at 5 m/s, turning left (north). A car comes
# down the through road from the top at 13.89 m/s, 50 m before its stop line: it reaches the
# junction as the ego does (found by trying 50-100 m: with the car dropped the ego drives into
# it at 4.7 s; with it, the ego waits and the boxes stay > 3 m apart).
EGO_BEFORE_STOP_LINE = 20.0  # [m]
EGO_SPEED = 5.0  # [m/s]
CAR_BEFORE_STOP_LINE = 50.0  # [m]
CAR_SPEED = 13.89  # [m/s]


def ego_sample(
    lane_id: str, before_end: float, speed: float, goal: tuple[float, float]
) -> EgoSample:
    """An ego `before_end` [m] before the end of a lane of town01_t, its route to `goal`."""
    lane_map = load_map("town01_t")
    lane = lane_map.lanes[lane_id]
    start = lane_point(lane, lane.length - before_end)
    route = find_route(lane_map, np.array([start.x, start.y]), start.heading, np.array(goal))
    goal_point = lane_point(lane_map.lanes[route.lane_ids[-1]], route.goal_s)
    return EgoSample(
        junction_id="C",
        junction_xy=np.zeros(2),
        start=start,
        speed=speed,
        distance_to_junction=before_end + 8.0,
        goal=goal_point,
        goal_distance=float(route.length),
        route=route.lane_ids,
        length=5.0,
        width=2.1,
    )


def crossing_scene(time_limit: float = 12.0) -> ClosedLoopConfig:
    """The stem's left turn across the one car coming from the top (see above)."""
    lane_length = load_map("town01_t").lanes["top_in_0"].length
    car = ScriptedVehicle(
        "crossing", ("top_in", "bottom_out"), lane_length - CAR_BEFORE_STOP_LINE, CAR_SPEED
    )
    ego = ego_sample("left_in_0", EGO_BEFORE_STOP_LINE, EGO_SPEED, (2.0, 150.0))
    return ClosedLoopConfig(time_limit=time_limit, scripted=ScriptedScene((car,), ego))
