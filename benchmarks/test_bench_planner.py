"""Planner speed: `plan()` on the built-in map (targets from issues #2 and #3)."""

from __future__ import annotations

import math
from pathlib import Path

from planner import Scenario, plan

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_plan_free_road(benchmark, record_target) -> None:
    scenario = Scenario.load(EXAMPLES / "free_road.json")
    plan(scenario)  # map, route and OSQP set-up are cached once per process
    result = benchmark(plan, scenario)
    assert result.status.value == "ok"
    record_target("plan, free road (median)", benchmark.stats.stats.median, 1.0e-3, "ms")


def test_plan_standstill_start(benchmark, record_target) -> None:
    scenario = Scenario.load(EXAMPLES / "standstill_start.json")
    plan(scenario)
    benchmark(plan, scenario)  # no target of its own: reported for comparison


def test_plan_left_turn(benchmark, record_target) -> None:
    scenario = Scenario.from_dict(
        {
            "map": "town01_t",
            "ego": {
                "x": -30.0,
                "y": -2.0,
                "heading": 0.0,
                "speed": 6.0,
                "goal": {"x": 2.0, "y": 250.0},
            },
        }
    )
    assert math.isfinite(plan(scenario).trajectory.x[-1])
    benchmark(plan, scenario)  # no target of its own: reported for comparison
