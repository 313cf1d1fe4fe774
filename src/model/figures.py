"""Figures of `make reproduce` (model.reproduce) besides the heatmaps: the paper's Fig. 3 and 4
(the ego's plan with and without one object), predicted against labelled relevance and the
error by the object's distance from the junction.

Each function writes one PNG and returns the numbers it drew.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from counterfactual import ade
from model.metrics import regression_metrics
from planner import PlanResult, Scenario, plan
from planner.lanemap import load_map
from planner.plot import draw_map, draw_scene

# [m] bins of the object's distance from the junction centre for the error breakdown
DISTANCE_BINS: tuple[float, ...] = (0.0, 20.0, 40.0, 80.0, 150.0, math.inf)


def _pyplot() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def plot_counterfactual_pair(
    scenario: Scenario, out: str | Path, title: str, view_radius: float = 40.0
) -> dict[str, Any]:
    """The ego's plan in the empty scene and with the scenario's objects (the paper's Fig. 3
    and 4): the two paths on the map with a dot per second, and the two speed profiles.

    Args:
        scenario: The scene (its objects are the ones added to the empty scene).
        out: PNG path.
        title: Figure title; the ADE is appended.
        view_radius: Least half-size of the square map view [m]; it holds the ego, both plans
            and the objects.

    Returns:
        {"ade_m": ADE between the two plans [m], "status_empty", "status_with",
        "decisions": {object id: decision}, "end_speed_empty_mps", "end_speed_with_mps"}.
    """
    empty = plan(scenario.empty())
    full = plan(scenario)
    value = ade(full.trajectory, empty.trajectory)
    plt = _pyplot()
    fig, (ax, speed_ax) = plt.subplots(1, 2, figsize=(11.0, 5.0), width_ratios=(1.1, 1.0))
    draw_map(ax, load_map(scenario.map))
    draw_scene(ax, scenario)
    ego, objs = scenario.ego, scenario.objects
    styles = (("without the object", empty, "tab:blue", "-"), ("with it", full, "tab:orange", "--"))
    for name, result, colour, line in styles:
        tr = result.trajectory
        ax.plot(tr.x, tr.y, line, color=colour, linewidth=2.0, zorder=4, label=name)
        every_second = np.flatnonzero(np.isclose(np.mod(tr.t + 1e-9, 1.0), 0.0, atol=1e-6))
        ax.plot(tr.x[every_second], tr.y[every_second], "o", color=colour, markersize=4, zorder=5)
        speed_ax.plot(tr.t, tr.speed, line, color=colour, linewidth=2.0, label=name)
    points = np.concatenate(
        [[[ego.x, ego.y]], empty.trajectory.xy, full.trajectory.xy, np.stack([objs.x, objs.y], 1)]
    )
    centre = 0.5 * (points.min(axis=0) + points.max(axis=0))
    half = max(view_radius, 0.5 * float(np.ptp(points, axis=0).max()) + 10.0)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.legend(loc="lower right", fontsize=8)
    ax.set_title("plans (a dot per second)", fontsize=10)
    speed_ax.set_xlabel("t [s]")
    speed_ax.set_ylabel("planned speed [m/s]")
    top_speed = max(float(empty.trajectory.speed.max()), float(full.trajectory.speed.max()))
    speed_ax.set_ylim(0.0, 1.1 * top_speed + 0.5)
    speed_ax.grid(alpha=0.3)
    speed_ax.legend(fontsize=8)
    fig.suptitle(f"{title}: ADE {value:.2f} m", fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)
    return {
        "ade_m": value,
        "status_empty": empty.status.value,
        "status_with": full.status.value,
        "decisions": _decisions(full),
        "end_speed_empty_mps": float(empty.trajectory.speed[-1]),
        "end_speed_with_mps": float(full.trajectory.speed[-1]),
    }


def _decisions(result: PlanResult) -> dict[str, str]:
    return {d.object_id: d.decision.value for d in result.decisions}


def plot_predicted_vs_label(
    truth: np.ndarray, predicted: Mapping[str, np.ndarray], out: str | Path
) -> None:
    """Predicted against labelled relevance of the test objects, one panel per model.

    Args:
        truth: (N,) labels [m].
        predicted: {model name: (N,) predictions [m]}.
        out: PNG path.
    """
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(predicted), figsize=(5.0 * len(predicted), 4.8), squeeze=False)
    top = max(1.0, float(np.max(truth, initial=0.0)), *(float(p.max()) for p in predicted.values()))
    for ax, (name, values) in zip(axes[0], predicted.items(), strict=True):
        m = regression_metrics(truth, values)
        ax.scatter(truth, values, s=3, alpha=0.25, color="tab:blue", linewidths=0)
        ax.plot([0.0, top], [0.0, top], color="0.4", linewidth=0.8)
        ax.set_xlim(-0.2, top * 1.03)
        ax.set_ylim(-0.2, top * 1.03)
        ax.set_aspect("equal")
        ax.set_xlabel("label: add-one ADE [m]")
        ax.set_ylabel("predicted [m]")
        ax.set_title(f"{name}: RMSE {m['rmse']:.3f} m, R^2 {m['r2']:.3f}", fontsize=10)
        ax.grid(alpha=0.3)
    fig.suptitle(f"held-out objects (n = {len(truth)})", fontsize=11)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)


def error_by_distance(
    truth: np.ndarray,
    predicted: Mapping[str, np.ndarray],
    distance: np.ndarray,
    bins: Sequence[float] = DISTANCE_BINS,
) -> list[dict[str, Any]]:
    """RMSE [m] per bin of the object's distance from the junction centre.

    Args:
        truth: (N,) labels [m].
        predicted: {model name: (N,) predictions [m]}.
        distance: (N,) object distance from the junction centre [m].
        bins: Bin edges [m].

    Returns:
        One entry per non-empty bin: {"bin": "lo-hi m", "n", "share_relevant", name: RMSE}.
    """
    rows = []
    for lo, hi in itertools.pairwise(bins):
        mask = (distance >= lo) & (distance < hi)
        if not mask.any():
            continue
        row: dict[str, Any] = {
            "bin": f"{lo:g}-{hi:g} m" if math.isfinite(hi) else f">= {lo:g} m",
            "n": int(mask.sum()),
            "share_relevant": float(np.mean(truth[mask] > 0.1)),
        }
        for name, values in predicted.items():
            row[name] = regression_metrics(truth[mask], values[mask])["rmse"]
        rows.append(row)
    return rows


def plot_error_by_distance(
    rows: Sequence[dict[str, Any]], names: Sequence[str], out: str | Path
) -> None:
    """Bars of the RMSE per distance bin (error_by_distance), one colour per model."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7.0, 4.2))
    x = np.arange(len(rows))
    width = 0.8 / max(1, len(names))
    for k, name in enumerate(names):
        ax.bar(x + (k - (len(names) - 1) / 2) * width, [r[name] for r in rows], width, label=name)
    ax.set_xticks(x, [f"{r['bin']}\nn={r['n']}" for r in rows], fontsize=8)
    ax.set_xlabel("object distance from the junction centre")
    ax.set_ylabel("RMSE [m]")
    ax.set_title("error by the object's distance (held-out objects)", fontsize=10)
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=90)
    plt.close(fig)
