"""Loading and predicting: scenarios, batches, compiled trees, and broken model directories."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest

from model import FeatureError, ModelError, RelevanceModel, compile_model
from model.features import ObjectRows
from planner import Scenario

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def copy(model_dir: Path, tmp_path: Path) -> Path:
    target = tmp_path / "model"
    shutil.copytree(model_dir, target)
    return target


def test_predict_a_scenario(extended_model: Path) -> None:
    model = RelevanceModel.load(extended_model)
    scenario = Scenario.load(EXAMPLES / "fig1_confounding_two_cars.json")
    out = model.predict(scenario)
    assert list(out) == list(scenario.objects.ids)
    assert all(np.isfinite(v) and v >= 0.0 for v in out.values())
    assert model.predict(scenario.empty()) == {}


def test_batch_form_matches_the_scenario_form(extended_model: Path) -> None:
    model = RelevanceModel.load(extended_model)
    scenario = Scenario.load(EXAMPLES / "fig3_crossing_left_turn.json")
    rows = ObjectRows.from_scenario(scenario)
    batch = model.predict_features(model.features_of(rows))
    np.testing.assert_array_equal(batch, list(model.predict(scenario).values()))
    with pytest.raises(FeatureError, match="feature matrix"):
        model.predict_features(np.zeros((3, 5)))


def test_compiled_trees_reproduce_lightgbm(extended_model: Path, tmp_path: Path) -> None:
    folder = copy(extended_model, tmp_path)
    reference = RelevanceModel.load(folder)
    assert not reference.compiled
    written = compile_model(folder, inline=False)
    # The plain compile has its own file: it never replaces an inlined one.
    assert written.name.endswith("-plain.so") and written.parent == folder
    fast = RelevanceModel.load(folder)
    assert fast.compiled
    x = np.load(folder / "probe.npz")["features"]
    rng = np.random.default_rng(0)
    x = np.concatenate([x, x * rng.uniform(0.5, 1.5, x.shape)])
    np.testing.assert_allclose(fast.predict_features(x), reference.predict_features(x), atol=1e-9)


def test_a_corrupt_model_file_gets_a_clear_error(extended_model: Path, tmp_path: Path) -> None:
    folder = copy(extended_model, tmp_path)
    (folder / "model.txt").write_text("tree\nversion=v4\nnot a model\n")
    with pytest.raises(ModelError, match="does not match its metadata"):
        RelevanceModel.load(folder)
    # Even with a matching checksum the file itself is rejected.
    meta = json.loads((folder / "metadata.json").read_text())
    import hashlib

    meta["model_sha256"] = hashlib.sha256((folder / "model.txt").read_bytes()).hexdigest()
    (folder / "metadata.json").write_text(json.dumps(meta))
    with pytest.raises(ModelError, match="corrupt LightGBM model"):
        RelevanceModel.load(folder)


def test_mismatched_metadata_is_rejected(extended_model: Path, tmp_path: Path) -> None:
    folder = copy(extended_model, tmp_path)
    meta = json.loads((folder / "metadata.json").read_text())
    meta["feature_set"] = "paper"
    (folder / "metadata.json").write_text(json.dumps(meta))
    with pytest.raises(ModelError, match="feature names do not match"):
        RelevanceModel.load(folder)
    (folder / "metadata.json").write_text("{not json")
    with pytest.raises(ModelError, match="corrupt metadata"):
        RelevanceModel.load(folder)
    with pytest.raises(ModelError, match="no such model directory"):
        RelevanceModel.load(tmp_path / "missing")


def test_a_probe_that_disagrees_is_rejected(extended_model: Path, tmp_path: Path) -> None:
    folder = copy(extended_model, tmp_path)
    with np.load(folder / "probe.npz") as probe:
        features, predictions = probe["features"], probe["predictions"]
    np.savez(folder / "probe.npz", features=features, predictions=predictions + 1.0)
    with pytest.raises(ModelError, match="does not reproduce"):
        RelevanceModel.load(folder)
