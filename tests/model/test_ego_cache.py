"""The per-frame predict: the ego's route and reference plan are reused between calls, and
the predictions are those of a computation from scratch, bit for bit."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from counterfactual.dataset import scenarios_from_table
from model import RelevanceModel
from model.data import read_rows
from model.ego_cache import EgoCache
from model.features import ObjectRows
from planner import Scenario
from planner.route import RouteError


@pytest.fixture(scope="module")
def scenes(causal_dataset: Path) -> list[Scenario]:
    table, _ = read_rows(causal_dataset)
    return [scene for _, scene in scenarios_from_table(table)][:8]


@pytest.fixture(scope="module")
def paper_model(causal_dataset: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The paper's features trained on the generated dataset (not compiled)."""
    from model import LightGBMConfig, TrainConfig, load_data
    from model.train import save_model, train_model

    config = TrainConfig(lightgbm=LightGBMConfig(max_rounds=100))
    data = load_data(causal_dataset, config.feature_set, config.features)
    out = tmp_path_factory.mktemp("models") / "paper"
    save_model(out, data, config, train_model(data, config), causal_dataset)
    return out


def from_scratch(model: RelevanceModel, scene: Scenario) -> dict[str, float]:
    """The prediction without any cache: rows, features (one empty-scene plan), trees."""
    rows = ObjectRows.from_scenario(scene)
    values = model.predict_rows(rows)
    return {str(k): float(v) for k, v in zip(rows.object_id, values, strict=True)}


@pytest.mark.parametrize("kind", ["paper", "extended"])
def test_cached_predictions_are_those_from_scratch(
    kind: str, request: pytest.FixtureRequest, scenes: list[Scenario]
) -> None:
    folder = request.getfixturevalue(f"{kind}_model")
    model = RelevanceModel.load(folder)
    uncached = RelevanceModel.load(folder)
    uncached.ego_cache = EgoCache(size=0)
    assert any(v > 0 for scene in scenes for v in from_scratch(model, scene).values())
    for scene in scenes:
        expected = from_scratch(model, scene)
        assert model.predict(scene) == expected  # a new ego: computed and kept
        assert model.predict(scene) == expected  # the same ego again: reused
        # Other objects around the same ego (the next frame): reused, still exact.
        fewer = scene.with_objects(np.arange(len(scene.objects)) % 2 == 0)
        assert model.predict(fewer) == from_scratch(model, fewer)
        assert uncached.predict(scene) == expected
    stats = model.ego_cache.stats()
    assert stats["junction_misses"] == len(scenes)
    assert stats["junction_hits"] == 2 * len(scenes)
    # Only the extended features plan the ego's empty scene.
    planned = len(scenes) if kind == "extended" else 0
    assert (stats["motion_misses"], stats["motion_hits"]) == (planned, 2 * planned)
    assert uncached.ego_cache.stats()["junction_entries"] == 0


def test_a_changed_ego_state_is_a_new_entry(extended_model: Path, scenes: list[Scenario]) -> None:
    model = RelevanceModel.load(extended_model)
    scene = scenes[0]
    model.predict(scene)
    faster = Scenario(
        map=scene.map,
        ego=dataclasses.replace(scene.ego, speed=scene.ego.speed + 2.0),
        objects=scene.objects,
    )
    # Same position and goal: the route is reused, the reference plan is not.
    assert model.predict(faster) == from_scratch(model, faster)
    stats = model.ego_cache.stats()
    assert (stats["junction_hits"], stats["junction_misses"]) == (1, 1)
    assert (stats["motion_hits"], stats["motion_misses"]) == (0, 2)


def test_the_cache_is_bounded_and_keeps_no_error(scenes: list[Scenario]) -> None:
    cache = EgoCache(size=2)
    egos = [scene.ego for scene in scenes[:3]]
    for ego in egos:
        cache.junction(scenes[0].map, ego)
    assert cache.stats()["junction_entries"] == 2
    cache.junction(scenes[0].map, egos[2])  # the latest: kept
    cache.junction(scenes[0].map, egos[0])  # the oldest: dropped, searched again
    assert cache.stats()["junction_hits"] == 1
    assert cache.stats()["junction_misses"] == 4
    off_road = dataclasses.replace(egos[0], x=1.0e4, y=1.0e4)
    for _ in range(2):
        with pytest.raises(RouteError, match="off the road"):
            cache.junction(scenes[0].map, off_road)
    assert cache.stats()["junction_entries"] == 2
    with pytest.raises(ValueError, match="cache size must be >= 0"):
        EgoCache(size=-1)
