"""Ranking and retrieval metrics of relevance scores, and trivial predictors to compare with.

A relevance target is mostly exactly zero (82-97% of the objects here), so besides the
regression errors a model is judged the way object-importance work judges rankings (e.g.
Waymo's agent prioritisation, Refaat et al., IROS 2019; HOIST's object importance): how well
the scores retrieve the relevant objects, and whether each scene's most relevant objects are
among its top-scored ones. Pure numpy; higher scores mean more relevant.

- :func:`average_precision`: average precision of "relevant" (label > 0.1 m) over all
  objects, the step-wise sum over distinct score thresholds, sum_n (R_n - R_{n-1}) P_n (the
  definition of scikit-learn's average_precision_score; tied scores form one threshold, so a
  constant score has the share of relevant objects as its AP).
- :func:`recall_at_k`: per scene with at least one relevant object, the share of its
  min(k, #relevant) truly most relevant objects that are among its k top-scored ones, averaged
  over those scenes. Tied scores are counted by their expected share under a random order (a
  constant score is not credited with the row order).

Undefined metrics (no relevant object, no scene with one) are None, never NaN.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

RELEVANT_M = 0.1  # [m] a label above this ADE is "relevant" for the ranking metrics
RECALL_KS: tuple[int, ...] = (1, 3)


def average_precision(
    truth: np.ndarray, score: np.ndarray, relevant: float = RELEVANT_M
) -> float | None:
    """Average precision of retrieving the objects whose label exceeds `relevant`.

    Args:
        truth: (N,) labels [m].
        score: (N,) scores, higher = more relevant (any unit).
        relevant: Label threshold [m].

    Returns:
        AP in [0, 1], or None when no object is relevant.
    """
    positive = np.asarray(truth, float) > relevant
    total = int(positive.sum())
    if total == 0:
        return None
    s = np.asarray(score, float)
    order = np.argsort(-s, kind="stable")
    s, positive = s[order], positive[order]
    last = np.r_[np.flatnonzero(np.diff(s) != 0), len(s) - 1]  # end of each tie group
    tp = np.cumsum(positive)[last]
    precision = tp / (last + 1)
    recall = tp / total
    return float(np.sum(np.diff(np.r_[0.0, recall]) * precision))


def _chance_in_top(score: np.ndarray, k: int) -> np.ndarray:
    """(n,) probability of each item to be among the k top-scored ones, ties in random order."""
    n = len(score)
    if n <= k:
        return np.ones(n)
    kth = np.sort(score)[::-1][k - 1]
    above = score > kth
    tied = score == kth
    return np.where(above, 1.0, np.where(tied, (k - above.sum()) / tied.sum(), 0.0))


def recall_at_k(
    truth: np.ndarray,
    score: np.ndarray,
    scene: np.ndarray,
    k: int,
    relevant: float = RELEVANT_M,
) -> float | None:
    """Mean per-scene recall of the truly most relevant objects among the top-k scores.

    Args:
        truth: (N,) labels [m].
        score: (N,) scores, higher = more relevant.
        scene: (N,) scene of each object.
        k: How many top-scored objects count as retrieved, >= 1.
        relevant: Label threshold [m]; scenes without a relevant object are left out.

    Returns:
        The mean over scenes with a relevant object, in [0, 1], or None when there is none.
    """
    if k < 1:
        raise ValueError(f"k must be >= 1, got {k}")
    truth = np.asarray(truth, float)
    score = np.asarray(score, float)
    scene = np.asarray(scene)
    order = np.argsort(scene, kind="stable")
    bounds = np.flatnonzero(np.diff(scene[order]) != 0) + 1
    recalls = []
    for rows in np.split(order, bounds):
        t = truth[rows]
        count = int((t > relevant).sum())
        if count == 0:
            continue
        best = np.argsort(-t, kind="stable")[: min(k, count)]
        recalls.append(float(_chance_in_top(score[rows], k)[best].mean()))
    return float(np.mean(recalls)) if recalls else None


def ranking_metrics(
    truth: np.ndarray, score: np.ndarray, scene: np.ndarray, relevant: float = RELEVANT_M
) -> dict[str, Any]:
    """{"ap_relevant", "recall_at_1", "recall_at_3"} of scores (None where undefined)."""
    out: dict[str, Any] = {"ap_relevant": average_precision(truth, score, relevant)}
    for k in RECALL_KS:
        out[f"recall_at_{k}"] = recall_at_k(truth, score, scene, k, relevant)
    return out


def baseline_scores(columns: Mapping[str, np.ndarray], n: int) -> dict[str, np.ndarray]:
    """The trivial predictors' scores (higher = more relevant) of N objects.

    Args:
        columns: What the data holds of: "obj_junction_distance_m" (N,) the object's distance
            from the junction centre [m], "ego_object_distance_m" (N,) from the ego's centre
            [m], "relevance_remove" (N,) the remove-one labels [m]; a baseline whose column is
            absent is left out.
        n: N.

    Returns:
        {"always_zero", "nearest_to_ego", "nearest_to_junction", "remove_one"}, those present.
    """
    out: dict[str, np.ndarray] = {"always_zero": np.zeros(n)}
    if "ego_object_distance_m" in columns:
        out["nearest_to_ego"] = -np.asarray(columns["ego_object_distance_m"], float)
    if "obj_junction_distance_m" in columns:
        out["nearest_to_junction"] = -np.asarray(columns["obj_junction_distance_m"], float)
    if "relevance_remove" in columns:
        out["remove_one"] = np.asarray(columns["relevance_remove"], float)
    return out


def finite_or_none(value: Any) -> Any:
    """A metrics structure with every NaN or infinite float replaced by None (valid JSON)."""
    if isinstance(value, Mapping):
        return {k: finite_or_none(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [finite_or_none(v) for v in value]
    if isinstance(value, float | np.floating):
        return float(value) if np.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    return value
