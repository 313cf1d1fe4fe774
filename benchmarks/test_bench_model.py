"""Benchmarks of the learned relevance model (run with `pytest benchmarks --benchmark`).

The model timed is the directory in RELEVANCE_BENCH_MODEL, else `make reproduce`'s extended
model (artifacts/reproduce/models/extended, compiled with inlining here once:
bench_models.full_size_model), else a stand-in trained here on 100 scenarios with early stopping
off, so that it holds the full tree cap (LightGBMConfig.max_rounds), and compiled (inlined) for
this CPU. The stand-in's trees are much deeper than those of a model trained on 10,000
scenarios: on the same rows a prediction visits 14.8 nodes per tree on average against 4.6
(little data leaves long chains of small splits). So its batch prediction is reported without
the per-object target, which is for a model trained at the paper's size
(bench_models.FULL_SIZE_ROWS rows or more).
"""

from __future__ import annotations

import dataclasses
import math
import time
from pathlib import Path

import numpy as np
import pytest

from bench_models import (
    FULL_SIZE_ROWS,
    dataset_of,
    full_size_model,
    model_junction,
    training_rows,
)
from model import FeatureSet, LightGBMConfig, RelevanceModel, TrainConfig, compile_model, load_data
from model.heatmap import HeatmapBuilder
from model.paper_scenes import figure_egos
from model.train import save_model, train_model


@pytest.fixture(scope="module")
def model(dataset: Path, tmp_path_factory: pytest.TempPathFactory) -> RelevanceModel:
    given = full_size_model("RELEVANCE_BENCH_MODEL", "extended")
    if given is not None:
        return RelevanceModel.load(given)
    cap = LightGBMConfig().max_rounds
    config = TrainConfig(
        feature_set=FeatureSet.EXTENDED,
        lightgbm=LightGBMConfig(early_stopping_rounds=cap, max_rounds=cap, min_data_in_leaf=5),
    )
    data = load_data(dataset, config.feature_set, config.features)
    result = train_model(data, config)
    out = tmp_path_factory.mktemp("bench") / "model"
    save_model(out, data, config, result, dataset)
    compile_model(out)
    loaded = RelevanceModel.load(out)
    assert loaded.compiled
    return loaded


@pytest.fixture(scope="module")
def features(dataset: Path, model: RelevanceModel) -> np.ndarray:
    """The feature rows of the model's own dataset when it is there, else the benchmarks'."""
    data = load_data(dataset_of(model, dataset), model.feature_set, model.feature_config)
    return data.features[:20_000]


def test_predict_one_object(benchmark, record_target, model, features) -> None:
    one = np.ascontiguousarray(features[:1])
    benchmark(model.predict_features, one)
    record_target("model predict, 1 object (median)", benchmark.stats.stats.median, 200e-6, "us")


def test_predict_a_batch_of_1100_objects(benchmark, record_target, model, features) -> None:
    rows = np.resize(np.arange(len(features)), 1100)
    batch = np.ascontiguousarray(features[rows])
    benchmark(model.predict_features, batch)
    per_object = benchmark.stats.stats.median / 1100
    rows = training_rows(model)
    trees = model.metadata.get("num_trees", "?")
    if rows >= FULL_SIZE_ROWS:
        name, target = f"model predict, 1,100-object batch, per object ({trees} trees)", 5e-6
    else:
        # The stand-in (module docstring): reported, not held to the target.
        name, target = "model predict, batch, per object, stand-in (no target)", float("inf")
    record_target(name, per_object, target, "us")


def test_whole_heatmap(benchmark, record_target, model) -> None:
    """The Fig. 5 (50 km/h) heatmap on the model's map, at its junction (model.paper_scenes)."""
    map_name, junction = model_junction(model)
    ego = figure_egos(map_name, junction)["fig5_top_straight_50kmh"]
    builder = HeatmapBuilder(model)
    start = time.perf_counter()
    grid = builder.grid(map_name, ego, junction)
    cold = time.perf_counter() - start
    assert np.isfinite(grid.relevance).sum() > 400
    benchmark(builder.grid, map_name, ego, junction)
    cells = int(np.isfinite(grid.relevance).sum())
    where = f"{map_name}, {cells} cells, {grid.hypotheticals:,} cars"
    record_target(f"heatmap ({where}), warm", benchmark.stats.stats.median, 50e-3, "ms")
    record_target("  heatmap cold: map template + features (no target)", cold, float("inf"), "ms")
    # The use the target is for: a heatmap per planning cycle while the ego drives on (a new
    # ego pose each time; the map's cells and hypothetical objects stay cached).
    times = []
    for k in range(1, 11):
        d = 1.4 * k
        moved = dataclasses.replace(
            ego,
            x=ego.x + d * math.cos(ego.heading),
            y=ego.y + d * math.sin(ego.heading),
            speed=ego.speed - 0.1 * k,
        )
        start = time.perf_counter()
        builder.grid(map_name, moved, junction)
        times.append(time.perf_counter() - start)
    record_target("heatmap, new ego pose each time (median)", float(np.median(times)), 50e-3, "ms")


def test_learned_model_against_online_counterfactuals(benchmark, record_target, model, dataset):
    """The same objects: the model (features + prediction per scene) against a planner call
    per object (counterfactual.label, add mode, no pruning: the paper's online analysis)."""
    from counterfactual import LabelConfig, label
    from counterfactual.dataset import scenarios_from_table
    from model.data import read_rows

    table, _ = read_rows(dataset_of(model, dataset))
    scenes = [s for _, s in scenarios_from_table(table)][:10]
    objects = sum(len(s.objects) for s in scenes)
    config = LabelConfig(prune=False)
    start = time.perf_counter()
    for scene in scenes:
        label(scene, modes=("add",), config=config)
    online = time.perf_counter() - start

    def learned() -> None:
        model.ego_cache.clear()  # each scene's first call: its route and plan are computed
        for scene in scenes:
            model.predict(scene)

    benchmark.pedantic(learned, rounds=5, iterations=1)
    ratio = benchmark.stats.stats.median / online
    record_target(f"  model vs counterfactual time, {objects} objects (ratio)", ratio, 1.0, "x")
    record_target(
        "  counterfactual analysis per object (no target)", online / objects, float("inf"), "us"
    )
    record_target(
        "  model.predict(scenario) per object (no target)",
        benchmark.stats.stats.median / objects,
        float("inf"),
        "us",
    )
