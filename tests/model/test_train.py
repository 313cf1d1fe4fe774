"""Training and evaluation: the grouped split, a learnable relation, the CLIs, the authors' CSV."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from model import DataError, LabelledData, LightGBMConfig, TrainConfig, grouped_split, load_data
from model.features import PAPER_FEATURES
from model.inference import RelevanceModel
from model.train import save_model, train_model

REFERENCE_CSV = (
    Path(__file__).resolve().parents[3] / "shared/reference/authors-causal-dataset-sample.csv"
)


def run(module: str, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", module, *args], capture_output=True, text=True, timeout=300
    )


@given(
    groups=st.lists(st.integers(0, 30), min_size=2, max_size=200),
    fraction=st.floats(0.05, 0.95),
    seed=st.integers(0, 2**31),
)
@settings(max_examples=60, deadline=None)
def test_grouped_split_never_puts_a_scenario_on_both_sides(
    groups: list[int], fraction: float, seed: int
) -> None:
    g = np.asarray(groups)
    train, test = grouped_split(g, fraction, seed)
    assert np.all(train ^ test)
    assert not set(g[train]) & set(g[test])
    if len(set(groups)) >= 2:
        assert train.any() and test.any()


def test_grouped_split_is_seeded_and_near_the_fraction() -> None:
    g = np.repeat(np.arange(1000), 3)
    a, _ = grouped_split(g, 0.2, seed=5)
    b, _ = grouped_split(g, 0.2, seed=5)
    np.testing.assert_array_equal(a, b)
    assert len(np.unique(g[~a])) == 200


def synthetic(n_scenarios: int, seed: int) -> LabelledData:
    """A learnable relation of the paper's columns: relevance 4 m in front of the junction,
    falling linearly to 0 at 40 m, times the ego speed over 10 m/s; 0 for other sides."""
    rng = np.random.default_rng(seed)
    n = n_scenarios * 4
    x = np.zeros((n, len(PAPER_FEATURES)))
    col = {name: k for k, name in enumerate(PAPER_FEATURES)}
    x[:, col["obj_initial_distance"]] = rng.uniform(0, 80, n)
    x[:, col["obj_initial_angle"]] = rng.integers(0, 3, n)
    x[:, col["ego_speed"]] = np.repeat(rng.uniform(0, 14, n_scenarios), 4)
    x[:, col["ego_distance"]] = np.repeat(15.0 + 0.01 * np.arange(n_scenarios), 4)
    d = x[:, col["obj_initial_distance"]]
    y = np.where(
        x[:, col["obj_initial_angle"]] == 1,
        np.clip(4.0 * (1 - d / 40.0), 0, None) * x[:, col["ego_speed"]] / 10.0,
        0.0,
    )
    return LabelledData(
        features=x,
        names=PAPER_FEATURES,
        relevance=y,
        scenario_id=np.repeat(np.arange(n_scenarios), 4),
        object_id=np.arange(n).astype(str),
        ego_side=np.zeros(n),
        obj_side=x[:, col["obj_initial_angle"]],
        ego_speed=x[:, col["ego_speed"]],
        source="dataset",
        manifest=None,
    )


def test_a_learnable_relation_is_learnt(tmp_path: Path) -> None:
    data = synthetic(1500, seed=0)
    config = TrainConfig(lightgbm=LightGBMConfig(max_rounds=300))
    result = train_model(data, config)
    assert result.metrics["r2"] > 0.97
    assert result.metrics["rmse"] < 0.15
    assert result.metrics["f1_relevant"] > 0.95
    assert set(result.train_scenarios).isdisjoint(result.test_scenarios)
    save_model(tmp_path / "m", data, config, result, tmp_path)
    model = RelevanceModel.load(tmp_path / "m")
    probe = np.zeros((2, len(PAPER_FEATURES)))
    probe[:, PAPER_FEATURES.index("obj_initial_angle")] = [1, 0]
    probe[:, PAPER_FEATURES.index("obj_initial_distance")] = [10.0, 10.0]
    probe[:, PAPER_FEATURES.index("ego_speed")] = [10.0, 10.0]
    left, top = model.predict_features(probe)
    assert left == pytest.approx(3.0, abs=0.3)
    assert top == 0.0  # below the relevant threshold: exactly 0


def test_search_runs_its_trials(tmp_path: Path) -> None:
    data = synthetic(300, seed=1)
    config = TrainConfig(search_trials=3, lightgbm=LightGBMConfig(max_rounds=60))
    result = train_model(data, config)
    assert len(result.search) == 3
    assert result.search[0]["params"]["num_leaves"] == 75  # the paper's configuration first
    assert result.metrics["r2"] > 0.8


def test_train_and_evaluate_clis_on_a_generated_dataset(
    causal_dataset: Path, tmp_path: Path
) -> None:
    out = tmp_path / "paper"
    done = run("model.train", "--data", str(causal_dataset), "--out", str(out), "--no-compile")
    assert done.returncode == 0, done.stderr
    headline = json.loads(done.stdout)
    assert {"rmse", "r2", "mae", "n", "f1_relevant"} <= set(headline)
    meta = json.loads((out / "metadata.json").read_text())
    assert meta["feature_set"] == "paper"
    assert meta["feature_names"] == list(PAPER_FEATURES)
    assert meta["dataset"]["manifest"]["counts"]["scenarios"] == 60
    assert meta["versions"]["lightgbm"]
    metrics = json.loads((out / "metrics.json").read_text())
    assert metrics["n"] == headline["n"] and "by_ego_speed" in metrics
    split = json.loads((out / "split.json").read_text())
    assert not set(split["test_scenarios"]) & set(split["train_scenarios"])

    pred = tmp_path / "pred.parquet"
    args = ["--model", str(out), "--data", str(causal_dataset), "--split", "test"]
    done = run("model.evaluate", *args, "--predictions", str(pred))
    assert done.returncode == 0, done.stderr
    evaluated = json.loads(done.stdout)
    assert set(evaluated) == {
        *("rmse", "r2", "mae", "n", "f1_relevant"),
        *("ap_relevant", "recall_at_1", "recall_at_3", "baselines"),
    }
    assert evaluated["rmse"] == pytest.approx(metrics["rmse"])
    table = pq.read_table(pred)
    assert table.column_names == ["scenario_id", "object_id", "relevance", "predicted"]
    assert table.num_rows == evaluated["n"]
    assert set(table["scenario_id"].to_pylist()) <= set(split["test_scenarios"])


@pytest.mark.parametrize(
    "args",
    [
        ["--data", "/nonexistent", "--out", "OUT"],
        ["--data", "DATA", "--out", "OUT", "--search", "-1"],
        ["--data", "CSV", "--out", "OUT", "--features", "extended"],
    ],
)
def test_train_cli_rejects_bad_input(args: list[str], tmp_path: Path, causal_dataset: Path) -> None:
    csv = tmp_path / "a.csv"
    csv.write_text(",".join([*PAPER_FEATURES, "relevance"]) + "\n" + ",".join(["1"] * 13) + "\n")
    names = {"OUT": str(tmp_path / "out"), "DATA": str(causal_dataset), "CSV": str(csv)}
    done = run("model.train", *[names.get(a, a) for a in args])
    assert done.returncode == 2
    assert done.stderr.startswith("error: ") and done.stderr.count("\n") == 1


def test_evaluate_cli_rejects_a_missing_model(tmp_path: Path, causal_dataset: Path) -> None:
    done = run("model.evaluate", "--model", str(tmp_path), "--data", str(causal_dataset))
    assert done.returncode == 2
    assert "metadata.json" in done.stderr


def test_a_csv_of_the_authors_columns_trains(tmp_path: Path) -> None:
    data = synthetic(400, seed=2)
    csv = tmp_path / "authors.csv"
    lines = [",".join([*PAPER_FEATURES, "relevance"])]
    for row, label in zip(data.features, data.relevance, strict=True):
        lines.append(",".join(f"{v:.6g}" for v in [*row, label]))
    csv.write_text("\n".join(lines) + "\n")
    loaded = load_data(csv, "paper")
    assert loaded.source == "authors_csv"
    assert len(loaded) == 1600
    # Rows with equal ego and goal columns form one scenario.
    assert len(np.unique(loaded.scenario_id)) == 400
    with pytest.raises(DataError, match="only --features paper"):
        load_data(csv, "extended")
    done = run("model.train", "--data", str(csv), "--out", str(tmp_path / "m"), "--no-compile")
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["r2"] > 0.8


@pytest.mark.skipif(not REFERENCE_CSV.is_file(), reason="the authors' sample is not in shared/")
def test_the_authors_released_sample_loads_and_trains(tmp_path: Path) -> None:
    data = load_data(REFERENCE_CSV, "paper")
    assert len(data) == 1206
    assert data.names == PAPER_FEATURES
    # Rows with equal ego and goal columns are one scenario; the sample holds few such pairs.
    assert 1000 < len(np.unique(data.scenario_id)) < 1206
    result = train_model(data, TrainConfig(lightgbm=LightGBMConfig(max_rounds=200)))
    assert np.isfinite(result.metrics["rmse"])
