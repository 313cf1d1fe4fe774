"""Regression and relevant/irrelevant metrics of predicted relevance (pure numpy)."""

from __future__ import annotations

from typing import Any

import numpy as np

# Ego speed bands [m/s] of the error breakdown: slow, medium, fast (the lanes allow 13.89).
SPEED_BANDS: tuple[tuple[float, float], ...] = ((0.0, 5.0), (5.0, 10.0), (10.0, np.inf))
SIDE_NAMES: tuple[str, ...] = ("top", "left", "bottom")


def regression_metrics(truth: np.ndarray, predicted: np.ndarray) -> dict[str, float]:
    """RMSE [m], R^2, MAE [m] and n of predictions.

    Args:
        truth: (N,) labels [m].
        predicted: (N,) predictions [m].
    """
    truth = np.asarray(truth, float)
    predicted = np.asarray(predicted, float)
    n = len(truth)
    if n == 0:
        return {"rmse": float("nan"), "r2": float("nan"), "mae": float("nan"), "n": 0}
    err = predicted - truth
    ss_res = float(np.sum(err**2))
    ss_tot = float(np.sum((truth - truth.mean()) ** 2))
    return {
        "rmse": float(np.sqrt(ss_res / n)),
        "r2": 1.0 - ss_res / ss_tot if ss_tot > 0 else float("nan"),
        "mae": float(np.mean(np.abs(err))),
        "n": n,
    }


def f1_relevant(
    truth: np.ndarray, predicted: np.ndarray, threshold: float, label_threshold: float = 0.0
) -> float:
    """F1 of the 'relevant' class: label ADE > label_threshold [m] (0: the paper's ADE > 0),
    prediction > threshold [m]."""
    actual = np.asarray(truth) > label_threshold
    guess = np.asarray(predicted) > threshold
    tp = float(np.sum(actual & guess))
    fp = float(np.sum(~actual & guess))
    fn = float(np.sum(actual & ~guess))
    return 2 * tp / (2 * tp + fp + fn) if tp + fp + fn > 0 else 1.0


def evaluate_predictions(
    truth: np.ndarray,
    predicted: np.ndarray,
    threshold: float,
    ego_side: np.ndarray | None = None,
    obj_side: np.ndarray | None = None,
    ego_speed: np.ndarray | None = None,
) -> dict[str, Any]:
    """All metrics: {"rmse", "r2", "mae", "n", "f1_relevant"} and, when the columns are
    given, the same by the ego's side, by the object's side and by ego speed band."""
    out: dict[str, Any] = regression_metrics(truth, predicted)
    out["f1_relevant"] = f1_relevant(truth, predicted, threshold)

    def breakdown(labels: dict[str, np.ndarray]) -> dict[str, Any]:
        return {
            name: {
                **regression_metrics(truth[mask], predicted[mask]),
                "f1_relevant": f1_relevant(truth[mask], predicted[mask], threshold),
            }
            for name, mask in labels.items()
            if mask.any()
        }

    for key, sides in (("by_ego_side", ego_side), ("by_object_side", obj_side)):
        if sides is not None:
            labels = {
                (SIDE_NAMES[k] if k < len(SIDE_NAMES) else str(k)): np.asarray(sides) == k
                for k in np.unique(np.asarray(sides).astype(int))
            }
            out[key] = breakdown(labels)
    if ego_speed is not None:
        speed = np.asarray(ego_speed)
        labels = {f"{lo:g}-{hi:g} m/s": (speed >= lo) & (speed < hi) for lo, hi in SPEED_BANDS}
        out["by_ego_speed"] = breakdown(labels)
    return out
