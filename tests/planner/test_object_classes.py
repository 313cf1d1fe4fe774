"""Object classes: the documented set is accepted (and, for now, planned alike); any other class
is invalid input, exit code 2 and one line from every command that reads a scenario."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from planner import Scenario, plan
from planner.scenario import OBJECT_CLASSES, ScenarioError


def scene(cls: Any) -> dict[str, Any]:
    """A car crossing the ego's path at the junction, of the given class."""
    return {
        "map": "town01_t",
        "ego": {
            "x": -2.0,
            "y": 40.0,
            "heading": -math.pi / 2,
            "speed": 10.0,
            "goal": {"x": -2.0, "y": -250.0},
        },
        "objects": [
            {
                "id": "o1",
                "class": cls,
                "length": 5.0,
                "width": 2.1,
                "x": -35.0,
                "y": -2.0,
                "heading": 0.0,
                "speed": 8.0,
                "predicted_trajectory": {
                    "dt": 0.5,
                    "points": [[-35.0 + 4.0 * k, -2.0] for k in range(1, 21)],
                },
            }
        ],
    }


def test_the_documented_classes() -> None:
    assert OBJECT_CLASSES == ("vehicle", "truck", "bus", "motorcycle", "bicycle", "pedestrian")


def test_every_class_is_accepted_and_planned_alike() -> None:
    plans = []
    for cls in OBJECT_CLASSES:
        scenario = Scenario.from_dict(scene(cls))
        assert scenario.objects.classes == (cls,)
        plans.append(plan(scenario).trajectory.speed)
    for speeds in plans[1:]:
        np.testing.assert_array_equal(speeds, plans[0])


def test_a_missing_class_is_a_vehicle() -> None:
    doc = scene("vehicle")
    del doc["objects"][0]["class"]
    assert Scenario.from_dict(doc).objects.classes == ("vehicle",)


@pytest.mark.parametrize("cls", ["banana", "Vehicle", "car", "", 3, None])
def test_another_class_is_invalid(cls: Any) -> None:
    with pytest.raises(ScenarioError, match=r"^objects\[0\]\.class: must be one of vehicle, "):
        Scenario.from_dict(scene(cls))


@pytest.mark.parametrize("module", ["planner.plan", "counterfactual.relevance"])
def test_an_unknown_class_exits_2_with_one_line(module: str, tmp_path: Path) -> None:
    path = tmp_path / "banana.json"
    path.write_text(json.dumps(scene("banana")))
    proc = subprocess.run(
        [sys.executable, "-m", module, str(path)], capture_output=True, text=True, check=False
    )
    assert proc.returncode == 2
    assert proc.stdout == ""
    lines = proc.stderr.splitlines()
    assert len(lines) == 1
    assert lines[0].startswith(f"error: {path}: objects[0].class: must be one of vehicle")
    assert "'banana'" in lines[0]
