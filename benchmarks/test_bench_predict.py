"""Benchmarks of the per-frame predict, `RelevanceModel.predict(scenario)` (run with `pytest
benchmarks --benchmark`): a perception stack's call every frame, for the same ego and goal as
the frame before (warm: the ego's route and reference plan come from the model's ego cache)
and for a new ego (cold: the cache emptied before each call).

The model timed is the directory in RELEVANCE_BENCH_PREDICT_MODEL, else a stand-in: the paper's
features (the default of model.train) trained here on 100 scenarios, at most 300 trees, and
compiled (inlined) for this CPU. The scenes are the dataset's: one object, and 30.
"""

from __future__ import annotations

import dataclasses
import os
from pathlib import Path

import numpy as np
import pytest

from model import FeatureSet, LightGBMConfig, RelevanceModel, TrainConfig, compile_model, load_data
from model.train import save_model, train_model
from planner import Scenario


@pytest.fixture(scope="module")
def model(dataset: Path, tmp_path_factory: pytest.TempPathFactory) -> RelevanceModel:
    given = os.environ.get("RELEVANCE_BENCH_PREDICT_MODEL")
    if given:
        return RelevanceModel.load(given)
    config = TrainConfig(feature_set=FeatureSet.PAPER, lightgbm=LightGBMConfig(max_rounds=300))
    data = load_data(dataset, config.feature_set, config.features)
    result = train_model(data, config)
    out = tmp_path_factory.mktemp("bench-predict") / "model"
    save_model(out, data, config, result, dataset)
    compile_model(out)
    loaded = RelevanceModel.load(out)
    assert loaded.compiled
    return loaded


@pytest.fixture(scope="module")
def scene(dataset: Path) -> Scenario:
    """The dataset's scene with the most objects, made to hold at least 30 (repeated objects
    renamed)."""
    from counterfactual.dataset import scenarios_from_table
    from model.data import read_rows

    table, _ = read_rows(dataset)
    biggest = max((s for _, s in scenarios_from_table(table)), key=lambda s: len(s.objects))
    if len(biggest.objects) >= 30:
        return biggest
    objects = biggest.objects.subset(np.resize(np.arange(len(biggest.objects)), 30))
    objects = dataclasses.replace(objects, ids=tuple(f"o{k}" for k in range(30)))
    return dataclasses.replace(biggest, objects=objects)


def _label(model: RelevanceModel) -> str:
    return f"{model.feature_set.value} features"


def test_per_frame_predict_one_object(benchmark, record_target, model, scene) -> None:
    one = scene.with_objects([0])
    model.predict(one)
    benchmark(model.predict, one)
    name = f"per-frame predict, 1 object, same ego ({_label(model)}, median)"
    record_target(name, benchmark.stats.stats.median, 50e-6, "us")


def test_per_frame_predict_30_objects(benchmark, record_target, model, scene) -> None:
    thirty = scene.with_objects(np.arange(30))
    assert len(model.predict(thirty)) == 30
    benchmark(model.predict, thirty)
    name = f"per-frame predict, 30 objects, same ego ({_label(model)}, median)"
    record_target(name, benchmark.stats.stats.median, 100e-6, "us")


def test_per_frame_predict_new_ego(benchmark, record_target, model, scene) -> None:
    one = scene.with_objects([0])

    def cold() -> None:
        model.ego_cache.clear()
        model.predict(one)

    benchmark(cold)
    name = f"per-frame predict, 1 object, new ego ({_label(model)}, median)"
    # The extended features plan the ego's empty scene for a new ego: no target then.
    target = 0.3e-3 if model.feature_set is FeatureSet.PAPER else float("inf")
    record_target(name, benchmark.stats.stats.median, target, "ms")


def test_new_ego_route(benchmark, record_target, scene) -> None:
    from planner.lanemap import load_map
    from planner.route import find_route

    lane_map = load_map(scene.map)
    ego = scene.ego
    benchmark(find_route, lane_map, ego.xy, ego.heading, ego.goal_xy)
    record_target("  a new ego's route (find_route, median)", benchmark.stats.stats.median, 0.2e-3)
