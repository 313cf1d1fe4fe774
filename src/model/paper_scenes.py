"""The ego states and scenes of the paper's figures at a map's T-junction: Fig. 3 and 4 (the
ego's plan with and without one car) and Fig. 5 and 6 (the heatmaps' ego states).

On the built-in map they are the fixed states of `model.heatmap.PAPER_FIGURES` and the scenes
of `examples/`. On another map (CARLA's Town01 at junction 278, the paper's) they are placed by
the same description on the junction's arms (`junction_arms`: top, left, bottom, counter-
clockwise from the one nearest +y; the stem is the left arm, as on the built-in map):

- Fig. 5 and 6: the ego on the lane towards the junction of its arm, its centre FIGURE_DISTANCE
  from the junction centre, at 50 or 20 km/h; its goal on the exit lane of the arm it turns to
  (or goes straight to), EXIT_DISTANCE from the centre and then GOAL_BEYOND further along the
  lanes (the straightest way on), so that the goal does not end the plan.
- Fig. 3: the ego from the top going straight at 13.89 m/s, PAIR_EGO_DISTANCE from the centre;
  a car on the stem PAIR_CAR_DISTANCE from the centre at 8 m/s turning left (towards the top),
  its predicted path along the lanes at constant speed (planner.predict.along_route).
- Fig. 4: the same ego; a car standing on the stem with its front at the stop line (the end of
  its lane).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from counterfactual.authors import PAPER_JUNCTION  # the paper's T on PAPER_MAP
from planner import EgoState, Scenario
from planner.lanemap import load_map
from planner.predict import along_route, object_dict, standing

REPO_ROOT = Path(__file__).resolve().parents[2]
BUILT_IN = "town01_t"
PAPER_MAP = "town01"  # CARLA's Town01 (maps/town01), the paper's map: the CLIs' default
_KMH = 1.0 / 3.6  # [m/s] per km/h

FIGURE_DISTANCE = 30.0  # [m] ego centre from the junction centre, Fig. 5 and 6
EXIT_DISTANCE = 40.0  # [m] from the centre to the goal's placement on the exit arm
GOAL_BEYOND = 160.0  # [m] the goal this far past that point along the lanes
PAIR_EGO_DISTANCE = 60.0  # [m] Fig. 3 and 4: the ego from the centre
PAIR_EGO_SPEED = 13.89  # [m/s] (50 km/h)
PAIR_CAR_DISTANCE = 35.0  # [m] Fig. 3: the crossing car from the centre
PAIR_CAR_SPEED = 8.0  # [m/s]
CAR_LENGTH, CAR_WIDTH = 5.0, 2.1  # [m]
TOP, LEFT, BOTTOM = 0, 1, 2  # arm indices (model.features.junction_arms)

# name: (arm the ego comes from, arm it leaves by, speed [km/h])
FIGURE_EGOS: dict[str, tuple[int, int, float]] = {
    "fig5_top_straight_50kmh": (TOP, BOTTOM, 50.0),
    "fig5_top_straight_20kmh": (TOP, BOTTOM, 20.0),
    "fig6_left_turning_right_50kmh": (LEFT, BOTTOM, 50.0),
    "fig6_bottom_turning_left_50kmh": (BOTTOM, LEFT, 50.0),
}

# The scenes of the paper's Fig. 3 and 4: name: (title, example file on the built-in map).
PAIR_FIGURES: dict[str, tuple[str, str]] = {
    "fig3_crossing_left_turn": (
        "Fig. 3: a car crossing to turn left, the ego yields",
        "fig3_crossing_left_turn.json",
    ),
    "fig4_waiting_at_stop_line": (
        "Fig. 4: a car standing at the stop line, plans identical",
        "fig4_waiting_at_stop_line.json",
    ),
}


def default_junction(map_name: str, junction: str | None) -> str | None:
    """The junction a run's egos approach: `junction` when given, else PAPER_JUNCTION on the
    paper's map and None (one drawn per scenario) elsewhere."""
    if junction is None and map_name == PAPER_MAP:
        return PAPER_JUNCTION
    return junction


class SceneError(ValueError):
    """The figures cannot be placed at this junction (not a T, or an arm without a lane)."""


def _sumo_bin(heading: float) -> int:
    from counterfactual.authors import sumo_heading_bin

    return int(sumo_heading_bin(heading))


def _placer(map_name: str, junction: str):  # type: ignore[no-untyped-def]
    """place(distance, arm, inbound) -> LanePoint on the arm's lane towards (inbound) or away
    from the junction, `distance` [m] from its centre."""
    from counterfactual.authors import RebuildConfig, junction_sides, place

    lane_map = load_map(map_name)
    found = lane_map.junctions.get(junction)
    if found is None:
        raise SceneError(f"{junction!r} is not a junction of map {map_name}")
    centre = tuple(float(v) for v in found.center)
    config = RebuildConfig(map=map_name, junction=junction, centre=centre)  # type: ignore[arg-type]
    arms = junction_sides(lane_map, junction)

    def at(distance: float, arm: int, inbound: bool):  # type: ignore[no-untyped-def]
        heading = arms[arm] + math.pi if inbound else arms[arm]
        point = place(lane_map, config, distance, arm, _sumo_bin(heading))
        if point is None:
            way = "towards" if inbound else "away from"
            raise SceneError(
                f"junction {junction}: no lane {way} it on arm {arm} at {distance:g} m"
            )
        return point

    return lane_map, at


def figure_egos(map_name: str = BUILT_IN, junction: str | None = None) -> dict[str, EgoState]:
    """The ego states of the paper's Fig. 5 and 6 at a junction (module docstring); on the
    built-in map model.heatmap.PAPER_FIGURES."""
    if map_name == BUILT_IN:
        from model.heatmap import PAPER_FIGURES

        return dict(PAPER_FIGURES)
    if junction is None:
        raise SceneError(f"map {map_name}: name the junction of the figures")
    from counterfactual.authors import point_beyond

    lane_map, at = _placer(map_name, junction)
    out = {}
    for name, (arm_from, arm_to, kmh) in FIGURE_EGOS.items():
        start = at(FIGURE_DISTANCE, arm_from, inbound=True)
        goal = point_beyond(lane_map, at(EXIT_DISTANCE, arm_to, inbound=False), GOAL_BEYOND)
        out[name] = EgoState(start.x, start.y, start.heading, kmh * _KMH, goal.x, goal.y)
    return out


def pair_scenes(map_name: str = BUILT_IN, junction: str | None = None) -> dict[str, Scenario]:
    """The scenes of the paper's Fig. 3 and 4 (module docstring), by PAIR_FIGURES name; on the
    built-in map the example files."""
    if map_name == BUILT_IN:
        return {
            name: Scenario.load(REPO_ROOT / "examples" / example)
            for name, (_, example) in PAIR_FIGURES.items()
        }
    return {name: Scenario.from_dict(d) for name, d in pair_scene_dicts(map_name, junction).items()}


def pair_scene_dicts(map_name: str, junction: str | None) -> dict[str, dict[str, Any]]:
    """pair_scenes as scenario dicts (the JSON form)."""
    if junction is None:
        raise SceneError(f"map {map_name}: name the junction of the figures")
    from counterfactual.authors import point_beyond
    from planner.predict import ego_dict

    lane_map, at = _placer(map_name, junction)
    start = at(PAIR_EGO_DISTANCE, TOP, inbound=True)
    goal = point_beyond(lane_map, at(EXIT_DISTANCE, BOTTOM, inbound=False), GOAL_BEYOND)
    ego = ego_dict(start.x, start.y, start.heading, PAIR_EGO_SPEED, (goal.x, goal.y))
    car = at(PAIR_CAR_DISTANCE, LEFT, inbound=True)
    car_goal = point_beyond(lane_map, at(EXIT_DISTANCE, TOP, inbound=False), GOAL_BEYOND)
    points = along_route(
        lane_map, (car.x, car.y), car.heading, (car_goal.x, car_goal.y), PAIR_CAR_SPEED
    )
    crossing = object_dict(
        "o1", car.x, car.y, car.heading, PAIR_CAR_SPEED, np.round(points, 3).tolist()
    )
    lane = lane_map.lanes[car.lane_id]
    end = lane.shape[-1] - lane.shape[-2]
    heading = math.atan2(end[1], end[0])
    x = round(float(lane.shape[-1][0]) - 0.5 * CAR_LENGTH * math.cos(heading), 3)
    y = round(float(lane.shape[-1][1]) - 0.5 * CAR_LENGTH * math.sin(heading), 3)
    waiting = object_dict("o1", x, y, heading, 0.0, standing((x, y)).round(3).tolist())
    objects = {"fig3_crossing_left_turn": crossing, "fig4_waiting_at_stop_line": waiting}
    scenes = {name: {"map": map_name, "ego": ego, "objects": [o]} for name, o in objects.items()}
    return json.loads(json.dumps(scenes))  # plain JSON types
