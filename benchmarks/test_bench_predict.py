"""Benchmarks of the per-frame predict, `RelevanceModel.predict(scenario)` (run with `pytest
benchmarks --benchmark`): a perception stack's call every frame, for the same ego and goal as
the frame before (warm: the ego's route and reference plan come from the model's ego cache)
and for a new ego (cold: the cache emptied before each call); and a heatmap-sized scene of
1,100 objects with the extended features, their features computed in the call.

The models timed are, per feature set, the directory in RELEVANCE_BENCH_PREDICT_MODEL (paper)
or RELEVANCE_BENCH_MODEL (extended), else `make reproduce`'s model
(artifacts/reproduce/models/, compiled with inlining here once: conftest.full_size_model), else
a stand-in trained here on 100 scenarios (at most 300 trees, compiled inlined). The 1,100-object
target is for a model trained at the paper's size (bench_models.FULL_SIZE_ROWS rows or
more); a stand-in's deeper trees are reported without it. The scenes are the dataset's: one
object, 30 and 1,100 (the biggest scene's objects repeated, renamed).
"""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path

import numpy as np
import pytest

from bench_models import FULL_SIZE_ROWS, dataset_of, full_size_model, training_rows
from model import FeatureSet, LightGBMConfig, RelevanceModel, TrainConfig, compile_model, load_data
from model.train import save_model, train_model
from planner import Scenario

HEATMAP_OBJECTS = 1100  # objects of a heatmap-sized scene


def _stand_in(dataset: Path, out: Path, feature_set: FeatureSet) -> RelevanceModel:
    config = TrainConfig(feature_set=feature_set, lightgbm=LightGBMConfig(max_rounds=300))
    data = load_data(dataset, config.feature_set, config.features)
    result = train_model(data, config)
    save_model(out, data, config, result, dataset)
    compile_model(out)
    loaded = RelevanceModel.load(out)
    assert loaded.compiled
    return loaded


@pytest.fixture(scope="module")
def model(dataset: Path, tmp_path_factory: pytest.TempPathFactory) -> RelevanceModel:
    given = full_size_model("RELEVANCE_BENCH_PREDICT_MODEL", "paper")
    if given is not None:
        return RelevanceModel.load(given)
    out = tmp_path_factory.mktemp("bench-predict") / "model"
    return _stand_in(dataset, out, FeatureSet.PAPER)


@pytest.fixture(scope="module")
def extended_model(dataset: Path, tmp_path_factory: pytest.TempPathFactory) -> RelevanceModel:
    given = full_size_model("RELEVANCE_BENCH_MODEL", "extended")
    if given is not None:
        loaded = RelevanceModel.load(given)
        assert loaded.feature_set is FeatureSet.EXTENDED, f"{given}: not the extended features"
        return loaded
    out = tmp_path_factory.mktemp("bench-predict") / "extended"
    return _stand_in(dataset, out, FeatureSet.EXTENDED)


def _objects(scene: Scenario, n: int) -> Scenario:
    """The scene with its objects repeated to n, renamed o0, o1, ..."""
    objects = scene.objects.subset(np.resize(np.arange(len(scene.objects)), n))
    objects = dataclasses.replace(objects, ids=tuple(f"o{k}" for k in range(n)))
    return dataclasses.replace(scene, objects=objects)


@pytest.fixture(scope="module")
def scene(dataset: Path, model: RelevanceModel) -> Scenario:
    """The biggest scene among the first 200 of the model's own dataset when it is there (the
    model's map), else of the benchmarks' dataset; made to hold at least 30 objects (repeated
    objects renamed)."""
    from counterfactual.dataset import scenarios_from_table
    from model.data import read_rows

    table, _ = read_rows(dataset_of(model, dataset))
    scenes = (s for k, (_, s) in enumerate(scenarios_from_table(table)) if k < 200)
    biggest = max(scenes, key=lambda s: len(s.objects))
    return biggest if len(biggest.objects) >= 30 else _objects(biggest, 30)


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


def test_per_frame_predict_heatmap_sized_scene(
    benchmark, record_target, extended_model, scene
) -> None:
    """1,100 objects around one ego, the extended features computed in the call. The same
    objects each call (a heatmap's hypothetical cars: their projections onto the ego's path
    are reused), and objects moved since the last call (a perception frame: projected anew)."""
    crowd = _objects(scene, HEATMAP_OBJECTS)
    assert len(extended_model.predict(crowd)) == HEATMAP_OBJECTS
    benchmark(extended_model.predict, crowd)
    per_object = benchmark.stats.stats.median / HEATMAP_OBJECTS
    trees = extended_model.metadata.get("num_trees", "?")
    if training_rows(extended_model) >= FULL_SIZE_ROWS:
        name, target = f"1,100 objects, extended, per object ({trees} trees)", 3e-6
    else:
        name, target = "1,100 objects, extended, per object, stand-in (no target)", float("inf")
    record_target(name, per_object, target, "us")
    # Ten frames in turn, each object 0.1 m further along x than in the frame before.
    frames = []
    for k in range(1, 11):
        objects = crowd.objects
        moved = dataclasses.replace(
            objects, x=objects.x + 0.1 * k, traj=objects.traj + np.array([0.1 * k, 0.0])
        )
        frames.append(dataclasses.replace(crowd, objects=moved))
    cycle = iter(frames * 1000)
    times = []
    for _ in range(30):
        frame = next(cycle)
        start = time.perf_counter()
        extended_model.predict(frame)
        times.append(time.perf_counter() - start)
    record_target(
        "  the same, objects moved since the last call (no target)",
        float(np.median(times)) / HEATMAP_OBJECTS,
        float("inf"),
        "us",
    )
