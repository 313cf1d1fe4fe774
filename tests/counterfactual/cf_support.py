"""Test support: scenes with known answers (the paper's Fig. 1 and Fig. 4 on the built-in map)
and the small generated dataset's arguments."""

from __future__ import annotations

import math
import os
from pathlib import Path

from counterfactual import ade
from counterfactual.dataset import WorkUnit
from planner import Scenario, plan
from planner.predict import object_dict

HALF_PI = math.pi / 2.0


def car(oid: str, x: float, y: float, heading: float, speed: float) -> dict[str, object]:
    """A 5 x 2.1 m car predicted straight on at constant speed, 20 points at 0.5 s."""
    vx, vy = speed * math.cos(heading), speed * math.sin(heading)
    points = [[x + vx * 0.5 * k, y + vy * 0.5 * k] for k in range(1, 21)]
    return object_dict(oid, x, y, heading, speed, points)


def fig1(ego_speed: float = 8.0) -> Scenario:
    """The paper's Fig. 1: the ego turns left from the stem; car A comes down the top arm, car
    B up the bottom arm, both straight through the junction. Either alone makes the ego yield;
    with both there, removing one changes nothing (the other still makes it yield)."""
    return Scenario.from_dict(
        {
            "map": "town01_t",
            "ego": {
                "x": -30.0,
                "y": -2.0,
                "heading": 0.0,
                "speed": ego_speed,
                "goal": {"x": 2.0, "y": 250.0},
            },
            "objects": [
                car("A", -2.0, 40.0, -HALF_PI, 10.0),
                car("B", 2.0, -40.0, HALF_PI, 10.0),
            ],
        }
    )


def fig4() -> Scenario:
    """The paper's Fig. 4: the ego drives straight through on the priority road; a car stands
    at the stem's stop line, predicted to stay."""
    return Scenario.from_dict(
        {
            "map": "town01_t",
            "ego": {
                "x": -2.0,
                "y": 40.0,
                "heading": -HALF_PI,
                "speed": 13.89,
                "goal": {"x": -2.0, "y": -250.0},
            },
            "objects": [car("S", -10.5, -2.0, 0.0, 0.0)],
        }
    )


# Tens of scenarios in four simulation runs of six snapshots: every property of the full
# dataset, in seconds.
SMALL = {"map": "town01_t", "scenarios": 24, "seed": 3, "scenarios_per_run": 6}


def cli_args(out: Path, **overrides: object) -> list[str]:
    """`python -m counterfactual.generate` arguments for the small dataset."""
    values = {**SMALL, **overrides}
    return [
        "--map",
        str(values["map"]),
        "--scenarios",
        str(values["scenarios"]),
        "--seed",
        str(values["seed"]),
        "--scenarios-per-run",
        str(values["scenarios_per_run"]),
        "--out",
        str(out),
        "--no-progress",
    ]


def exit_on_unit_one(unit: WorkUnit) -> int:
    """A work function whose process dies on unit 1 (as a crash inside SUMO would)."""
    if unit.index == 1:
        os._exit(3)
    return unit.index


def by_definition(scene: Scenario) -> dict[str, list[float] | list[str]]:
    """Both labels by their definition, with a fresh plan of every counterfactual scene."""
    n = len(scene.objects)
    empty, full = plan(scene.empty()), plan(scene)
    alone = [plan(scene.with_objects([i])) for i in range(n)]
    without = [plan(scene.with_objects([j for j in range(n) if j != i])) for i in range(n)]
    return {
        "add": [ade(p.trajectory, empty.trajectory) for p in alone],
        "remove": [ade(p.trajectory, full.trajectory) for p in without],
        "add_status": [p.status.value for p in alone],
        "remove_status": [p.status.value for p in without],
    }
