"""Ranking metrics and baselines: known answers by hand, ties by enumeration, and
model.evaluate's JSON on a generated dataset."""

from __future__ import annotations

import itertools
import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from model.ranking import (
    average_precision,
    baseline_scores,
    finite_or_none,
    ranking_metrics,
    recall_at_k,
)


def test_average_precision_by_hand() -> None:
    truth = np.array([1.0, 0.0, 1.0, 0.0, 0.0])
    # Ranked: relevant, not, relevant, not, not: (1/1 + 2/3) / 2.
    assert average_precision(truth, np.array([0.9, 0.8, 0.7, 0.1, 0.0])) == pytest.approx(5 / 6)
    # A perfect ranking, and the worst one.
    assert average_precision(truth, truth) == 1.0
    worst = np.array([0.0, 0.9, 0.1, 0.8, 0.7])
    assert average_precision(truth, worst) == pytest.approx((1 / 4 + 2 / 5) / 2)
    # Ties form one threshold: a constant score has the share of relevant objects as its AP.
    assert average_precision(truth, np.zeros(5)) == pytest.approx(2 / 5)
    # The first two tie (one relevant), then all: 0.5 * 1/2 + 0.5 * 2/5.
    tied = np.array([1.0, 1.0, 0.0, 0.0, 0.0])
    assert average_precision(truth, tied) == pytest.approx(0.5 * 0.5 + 0.5 * 0.4)


def test_relevant_means_above_a_tenth_of_a_metre() -> None:
    truth = np.array([0.05, 0.1, 0.3])
    assert average_precision(truth, np.array([3.0, 2.0, 1.0])) == pytest.approx(1 / 3)
    assert average_precision(truth, np.array([3.0, 2.0, 1.0]), relevant=0.0) == pytest.approx(1.0)
    assert average_precision(np.zeros(4), np.arange(4.0)) is None


def test_recall_at_k_by_hand() -> None:
    # Scene 0: truly most relevant is row 0, scored only second; rows 0 and 1 are relevant.
    # Scene 1: one relevant object among three equal scores: found first with chance 1/3.
    # Scene 2: nothing relevant, left out.
    truth = np.array([2.0, 0.5, 0.0, 0.0, 0.3, 0.0, 0.0, 0.0, 0.0])
    score = np.array([0.1, 0.9, 0.5, 0.0, 0.0, 0.0, 0.0, 7.0, 1.0])
    scene = np.array([0, 0, 0, 0, 1, 1, 1, 2, 2])
    assert recall_at_k(truth, score, scene, 1) == pytest.approx((0.0 + 1 / 3) / 2)
    assert recall_at_k(truth, score, scene, 3) == pytest.approx(1.0)
    # Scenes need not be contiguous.
    order = np.array([8, 3, 0, 5, 1, 7, 2, 4, 6])
    shuffled = recall_at_k(truth[order], score[order], scene[order], 1)
    assert shuffled == pytest.approx(1 / 6)
    assert recall_at_k(np.zeros(3), np.ones(3), np.zeros(3), 1) is None
    with pytest.raises(ValueError, match="k must be >= 1"):
        recall_at_k(truth, score, scene, 0)


def test_tied_scores_count_as_a_random_order() -> None:
    """recall@k of tied scores equals its mean over every order of the tied objects."""
    truth = np.array([0.9, 0.0, 0.4, 0.2, 0.0, 0.0])
    score = np.array([1.0, 1.0, 1.0, 0.5, 0.5, 0.0])
    scene = np.zeros(6, dtype=int)
    for k in (1, 2, 3, 4):
        found = []
        for perm in itertools.permutations(range(6)):
            # Break ties by the permutation: a tiny, distinct offset per object.
            jitter = score + 1e-6 * np.array(perm)
            found.append(recall_at_k(truth, jitter, scene, k))
        assert recall_at_k(truth, score, scene, k) == pytest.approx(np.mean(found))


def test_baselines_score_nearest_first() -> None:
    columns = {
        "ego_object_distance_m": np.array([30.0, 5.0, 12.0]),
        "obj_junction_distance_m": np.array([2.0, 40.0, 9.0]),
        "relevance_remove": np.array([0.0, 1.5, 0.2]),
    }
    scores = baseline_scores(columns, 3)
    assert list(scores) == ["always_zero", "nearest_to_ego", "nearest_to_junction", "remove_one"]
    assert np.argmax(scores["nearest_to_ego"]) == 1
    assert np.argmax(scores["nearest_to_junction"]) == 0
    np.testing.assert_array_equal(scores["always_zero"], np.zeros(3))
    assert list(baseline_scores({}, 3)) == ["always_zero"]
    truth = np.array([0.0, 2.0, 0.4])
    metrics = ranking_metrics(truth, scores["nearest_to_ego"], np.zeros(3))
    assert metrics == {"ap_relevant": 1.0, "recall_at_1": 1.0, "recall_at_3": 1.0}


def test_undefined_metrics_become_null() -> None:
    nested = {"a": math.nan, "b": [1.0, np.float64(math.inf)], "c": {"d": np.int64(3)}, "e": None}
    assert finite_or_none(nested) == {"a": None, "b": [1.0, None], "c": {"d": 3}, "e": None}
    json.dumps(finite_or_none(nested), allow_nan=False)


def run(module: str, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", module, *args], capture_output=True, text=True, check=False
    )


def test_evaluate_prints_ranking_metrics_and_baselines(
    causal_dataset: Path, extended_model: Path
) -> None:
    from counterfactual import read_dataset
    from model.evaluate import evaluate
    from model.inference import RelevanceModel

    done = run("model.evaluate", "--model", str(extended_model), "--data", str(causal_dataset))
    assert done.returncode == 0, done.stderr
    assert "NaN" not in done.stdout and "Infinity" not in done.stdout
    out = json.loads(done.stdout)
    assert set(out["baselines"]) == {
        "always_zero",
        "nearest_to_ego",
        "nearest_to_junction",
        "remove_one",
    }
    rows = read_dataset(causal_dataset)
    truth = np.asarray(rows["relevance"].to_numpy())
    # The always-zero predictor: AP is the share of relevant objects, its RMSE the labels'.
    zero = out["baselines"]["always_zero"]
    assert zero["ap_relevant"] == pytest.approx(np.mean(truth > 0.1))
    assert zero["rmse"] == pytest.approx(np.sqrt(np.mean(truth**2)))
    for name in ("nearest_to_ego", "nearest_to_junction"):
        assert set(out["baselines"][name]) == {"ap_relevant", "recall_at_1", "recall_at_3"}
    for metrics in (out, *out["baselines"].values()):
        for key in ("ap_relevant", "recall_at_1", "recall_at_3"):
            assert 0.0 <= metrics[key] <= 1.0
    # The model's own scores as computed in process, and its predictions as the ranking.
    model = RelevanceModel.load(extended_model)
    from model.data import load_data

    data = load_data(causal_dataset, model.feature_set, model.feature_config)
    metrics, predicted = evaluate(model, data)
    assert out["ap_relevant"] == pytest.approx(metrics["ap_relevant"])
    assert metrics["recall_at_3"] == recall_at_k(data.relevance, predicted, data.scenario_id, 3)
