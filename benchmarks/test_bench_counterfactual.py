"""Counterfactual labelling and dataset generation speed (targets from issue #4).

The target: 10,000 scenarios generated and labelled in 15 minutes on a 2-core machine, i.e.
0.09 s of wall time per scenario with two workers and 0.18 s of one worker's time per scenario.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from counterfactual import GenerateConfig, label, relevance
from counterfactual.dataset import generate_dataset, scenarios_from_table
from counterfactual.shards import read_dataset
from planner import Scenario
from planner.planner import clear_caches

BUDGET_S = 15 * 60  # [s] for the paper's dataset
SCENARIOS = 10_000
CORES = 2
PER_SCENARIO_2_WORKERS = BUDGET_S / SCENARIOS  # [s] wall time
PER_SCENARIO_1_WORKER = CORES * BUDGET_S / SCENARIOS  # [s] one worker's time


def _clear_planner_caches() -> None:
    """Every generated scenario has a new ego: plan without the per-ego caches."""
    clear_caches()


@pytest.fixture(scope="module")
def scene_20(tmp_path_factory: pytest.TempPathFactory) -> Scenario:
    """A generated scene cut to the 20 objects nearest the ego (road distance): the one of ten
    in which the planner reacts to the most of them."""
    out = tmp_path_factory.mktemp("bench") / "scene"
    generate_dataset(GenerateConfig(scenarios=10, seed=5, scenarios_per_run=10), out)
    table = read_dataset(out)
    sid = np.asarray(table.column("scenario_id").to_numpy())
    distance = np.asarray(table.column("obj_distance_m").to_numpy())
    best: tuple[int, Scenario] | None = None
    for scenario_id, scene in scenarios_from_table(table):
        if len(scene.objects) < 20:
            continue
        nearest = np.sort(np.argsort(distance[sid == scenario_id], kind="stable")[:20])
        cut = scene.with_objects(nearest.tolist())
        active = sum(d != "ignore" for d in label(cut).decisions)
        if best is None or active > best[0]:
            best = (active, cut)
    assert best is not None
    return best[1]


@pytest.mark.parametrize("mode", ["add", "remove"])
def test_relevance_20_objects(benchmark, record_target, scene_20: Scenario, mode: str) -> None:
    scores = benchmark.pedantic(
        relevance, args=(scene_20, mode), setup=_clear_planner_caches, rounds=15, iterations=1
    )
    assert len(scores) == 20
    record_target(
        f"relevance, {mode}, 20 objects (median)",
        benchmark.stats.stats.median,
        PER_SCENARIO_1_WORKER,
        "ms",
    )


@pytest.mark.parametrize(("workers", "scenarios"), [(1, 100), (2, 200)])
def test_generate(benchmark, record_target, tmp_path: Path, workers: int, scenarios: int) -> None:
    config = GenerateConfig(scenarios=scenarios, seed=11)
    runs = iter(range(100))

    def generate() -> dict:
        return generate_dataset(config, tmp_path / f"run{next(runs)}", workers=workers)

    manifest = benchmark.pedantic(generate, rounds=1, iterations=1)
    wall = manifest["last_invocation"]["wall_s"]
    counts, timing = manifest["counts"], manifest["timing_s"]
    busy = timing["sumo"] + timing["sampling"] + timing["planning"] + timing["table"]
    benchmark.extra_info.update(
        {
            "scenarios_per_s": scenarios / wall,
            "scenarios_per_s_per_worker": scenarios / wall / workers,
            "objects_per_s_per_worker": counts["rows"] / wall / workers,
            "objects_per_scenario": counts["objects_per_labelled_scenario"],
            "scenarios_per_cpu_s": scenarios / timing["cpu"],
            "share_sumo": timing["sumo"] / busy,
            "share_planning": timing["planning"] / busy,
            "share_planning_qp": timing["planning_qp"] / busy,
            "share_sampling": timing["sampling"] / busy,
            "share_table_and_write": (timing["table"] + manifest["last_invocation"]["write_s"])
            / busy,
        }
    )
    print(f"\ngenerate, {workers} worker(s): {json.dumps(benchmark.extra_info, indent=1)}")
    target = PER_SCENARIO_1_WORKER if workers == 1 else PER_SCENARIO_2_WORKERS
    record_target(
        f"generate, {workers} worker(s), wall time per scenario", wall / scenarios, target, "ms"
    )
