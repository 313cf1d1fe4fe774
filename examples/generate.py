"""Writes the interaction examples (the paper's figures and Autoware's behaviours) as JSON, on
the built-in map, and the paper's Fig. 3 and 4 at Town01 junction 278 in examples/town01/.

    .venv/bin/python examples/generate.py

Predicted trajectories follow the lanes at constant speed (planner.predict.along_route): 20
points at 0.5 s, as in the paper.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from planner.lanemap import load_map
from planner.predict import along_route, object_dict, standing
from planner.predict import ego_dict as ego

SOUTH, NORTH, EAST = -math.pi / 2, math.pi / 2, 0.0
BOTTOM, TOP = (-2.0, -250.0), (2.0, 250.0)
HERE = Path(__file__).resolve().parent


def car(oid, x, y, heading, speed, goal=None, points=None):
    lane_map = load_map("town01_t")
    if points is None:
        points = (
            standing((x, y))
            if goal is None
            else along_route(lane_map, (x, y), heading, goal, speed)
        )
        points = points.round(3).tolist()
    return object_dict(oid, x, y, heading, speed, points)


EXAMPLES = {
    "fig3_crossing_left_turn": (
        ego(-2.0, 60.0, SOUTH, 13.89, BOTTOM),
        [car("o1", -35.0, -2.0, EAST, 8.0, TOP)],
    ),
    "fig4_waiting_at_stop_line": (
        ego(-2.0, 60.0, SOUTH, 13.89, BOTTOM),
        [car("o1", -10.5, -2.0, EAST, 0.0)],
    ),
    "fig1_confounding_two_cars": (
        ego(-30.0, -2.0, EAST, 6.0, TOP),
        [car("A", -2.0, 40.0, SOUTH, 10.0, BOTTOM), car("B", 2.0, -40.0, NORTH, 10.0, TOP)],
    ),
    "car_behind": (
        ego(-2.0, 40.0, SOUTH, 13.89, BOTTOM),
        [car("o1", -2.0, 75.0, SOUTH, 13.89, BOTTOM)],
    ),
    "oncoming_car": (
        ego(-2.0, 40.0, SOUTH, 13.89, BOTTOM),
        [car("o1", 2.0, -30.0, NORTH, 13.89, TOP)],
    ),
    "stopped_car_ahead": (
        ego(-2.0, 100.0, SOUTH, 13.89, BOTTOM),
        [car("o1", -2.0, 20.0, SOUTH, 0.0)],
    ),
    "slower_lead": (
        ego(-2.0, 110.0, SOUTH, 10.0, BOTTOM),
        [car("o1", -2.0, 60.0, SOUTH, 8.0, BOTTOM)],
    ),
    "right_turn_yield_to_top": (
        ego(-30.0, -2.0, EAST, 6.0, BOTTOM),
        [car("o1", -2.0, 40.0, SOUTH, 10.0, BOTTOM)],
    ),
    "past_the_pass_judge_line": (
        ego(-2.0, 15.0, SOUTH, 10.0, BOTTOM),
        [car("o1", -26.0, -2.0, EAST, 8.0, TOP)],
    ),
    "parked_car_nudge": (
        ego(-2.0, 100.0, SOUTH, 10.0, BOTTOM),
        [car("o1", -3.6, 60.0, SOUTH, 0.0)],
    ),
    "unavoidable_cut_in": (
        ego(-2.0, 40.0, SOUTH, 13.89, BOTTOM),
        [
            car(
                "o1",
                1.0,
                30.0,
                SOUTH - 0.6,
                2.0,
                points=[[0.2, 29.3], [-1.0, 28.8], [-2.0, 28.6]] + [[-2.0, 28.5]] * 17,
            )
        ],
    ),
}


def main() -> None:
    for name, (ego_state, objects) in EXAMPLES.items():
        doc = {"map": "town01_t", "ego": ego_state, "objects": objects}
        (HERE / f"{name}.json").write_text(json.dumps(doc, indent=1) + "\n")
        print(f"wrote examples/{name}.json")
    # The paper's Fig. 3 and 4 at CARLA's Town01 junction 278 (model.paper_scenes).
    from model.paper_scenes import pair_scene_dicts

    (HERE / "town01").mkdir(exist_ok=True)
    for name, doc in pair_scene_dicts("town01", "278").items():
        (HERE / "town01" / f"{name}.json").write_text(json.dumps(doc, indent=1) + "\n")
        print(f"wrote examples/town01/{name}.json")


if __name__ == "__main__":
    main()
