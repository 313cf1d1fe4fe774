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


def test_traffic_behind_the_ego_is_reported_as_exactly_0(
    causal_dataset: Path, extended_model: Path
) -> None:
    """Objects whose centre is behind the ego's along its path and whose box is across the
    ego's are ignored by the planner (following traffic): every such label of the dataset is
    exactly 0, and the model reports exactly 0 for them, whatever its trees say."""
    from model.data import load_data
    from model.features import following_ego
    from model.inference import reported_relevance

    data = load_data(causal_dataset, "extended")
    behind = following_ego(data.features, data.names)
    assert behind is not None and behind.sum() > 20
    assert (data.relevance[behind] == 0.0).all()
    model = RelevanceModel.load(extended_model)
    predicted = model.predict_features(data.features)
    assert (predicted[behind] == 0.0).all()
    assert (predicted[~behind] > 0.0).any()
    # The rule's edges: at the ego's centre and overlapping laterally is behind; ahead by a
    # centimetre, or clear of the ego's box laterally, is not.
    names = ("obj_s_0s", "obj_lat_gap_0s")
    x = np.array([[0.0, -0.1], [0.01, -0.1], [-20.0, 0.0], [-20.0, -2.0]])
    assert following_ego(x, names).tolist() == [True, False, False, True]
    raw = np.array([3.0, 3.0, 0.04, 3.0])
    assert reported_relevance(raw, x, names, 0.05).tolist() == [0.0, 3.0, 0.0, 0.0]
    assert following_ego(x, ("obj_s_0s", "other")) is None
