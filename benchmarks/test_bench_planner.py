"""Planner speed: `plan()` on the built-in map (targets from issues #2 and #3)."""

from __future__ import annotations

import itertools
from math import inf
from pathlib import Path

import numpy as np

from dense_scene import dense_scene
from planner import Scenario, plan
from planner.planner import clear_ego_caches, plan_prepared, prepare

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def test_plan_free_road(benchmark, record_target) -> None:
    """The QP is solved every call: the per-ego caches are emptied before each (the map,
    route and OSQP set-up stay cached, as they do in any process that plans more than once)."""
    scenario = Scenario.load(EXAMPLES / "free_road.json")
    plan(scenario)
    result = benchmark.pedantic(
        plan, args=(scenario,), setup=clear_ego_caches, rounds=500, warmup_rounds=5
    )
    assert result.status.value == "ok" and result.iterations > 0
    record_target("plan, free road (median)", benchmark.stats.stats.median, 1.0e-3, "ms")


def test_plan_free_road_cached(benchmark, record_target) -> None:
    """The same ego planned again (as the counterfactual labeller does for its reference)."""
    scenario = Scenario.load(EXAMPLES / "free_road.json")
    plan(scenario)
    benchmark(plan, scenario)
    record_target(
        "plan, free road, reference cached (median)", benchmark.stats.stats.median, 1.0e-3, "ms"
    )


def test_plan_standstill_start(benchmark) -> None:
    scenario = Scenario.load(EXAMPLES / "standstill_start.json")
    plan(scenario)
    # No target of its own: reported for comparison.
    benchmark.pedantic(plan, args=(scenario,), setup=clear_ego_caches, rounds=300)


def test_plan_one_crossing_object(benchmark) -> None:
    scenario = Scenario.load(EXAMPLES / "fig3_crossing_left_turn.json")
    plan(scenario)
    result = benchmark(plan, scenario)
    assert result.decisions[0].decision.value == "yield"


DENSE_SEEDS = range(25)


def test_plan_dense_scenes_of_20_objects(benchmark, record_target) -> None:
    """20 objects, 25 dense scenes in turn, each planned before (its ego's reference plan and
    timing cached, as when the labeller plans a scene's counterfactuals): the target. The
    scenes differ in how many solves they take (3 to 6: a pass that the re-check turns into a
    yield solves again), so one scene alone is not the median."""
    scenes = [dense_scene(20, seed=k) for k in DENSE_SEEDS]
    for scenario in scenes:
        plan(scenario)
    turn = itertools.cycle(scenes)
    result = benchmark.pedantic(
        plan, setup=lambda: ((next(turn),), {}), rounds=500, warmup_rounds=25
    )
    assert result.status.value == "ok"
    record_target("plan, 20 objects (median)", benchmark.stats.stats.median, 2.0e-3, "ms")
    # How much of a plan is the QP solve itself: the median plan's, and the share of all the
    # planning time (four rounds of the 25 scenes).
    results = [plan(scenario) for scenario in scenes * 4]
    solves = [r.solve_time_s for r in results]
    record_target("  of which QP solve (median, no target)", float(np.median(solves)), inf, "ms")
    planning = sum(r.plan_time_s for r in results)
    record_target("  QP share of planning time (no target)", sum(solves) / planning, inf, "%")
    # What the planner adds to the QP: its own time (all but OSQP's calls) over OSQP's.
    own = (planning - sum(solves)) / sum(solves)
    record_target("  planner's own time over the QP's (no target)", own, inf, "x")


def test_plan_one_dense_scene_again(benchmark, record_target) -> None:
    """The dense scene of seed 3 (3 solves) planned again and again: no target, kept for
    comparison with earlier measurements, which took this scene alone for the target."""
    scenario = dense_scene(20)
    plan(scenario)
    result = benchmark(plan, scenario)
    assert result.status.value == "ok"
    record_target(
        "plan, 20 objects, one scene (median, no target)",
        benchmark.stats.stats.median,
        inf,
        "ms",
    )


def test_plan_new_dense_scenes(benchmark, record_target) -> None:
    """20 objects, a different scene every call (other speeds, so other follow rows) with the
    per-ego caches emptied: what a planner on the road pays each cycle (routes and OSQP
    objects stay cached)."""
    scenes = [dense_scene(20, seed=k) for k in range(25)]
    for scenario in scenes:
        plan(scenario)
    turn = itertools.cycle(scenes)

    def next_scene():
        clear_ego_caches()
        return (next(turn),), {}

    result = benchmark.pedantic(plan, setup=next_scene, rounds=200, warmup_rounds=5)
    assert result.status.value == "ok"
    record_target(
        "plan, 20 objects, new scene (median, no target)",
        benchmark.stats.stats.median,
        inf,
        "ms",
    )
    # Its QP solves: the empty scene's (the reference the objects' timing comes from) and the
    # constrained one (none when the objects leave the empty-scene plan as it is).
    solves = []
    for scenario in scenes * 4:
        clear_ego_caches()
        prepared = prepare(scenario)
        constrained = plan_prepared(prepared)
        own = 0.0 if constrained.speed_reused else constrained.solve_time_s
        solves.append(prepared.free.solve_time_s + own)
    record_target("  of which QP solves (median, no target)", float(np.median(solves)), inf, "ms")
