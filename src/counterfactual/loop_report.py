"""The closed loop's report: one row per filter (report.md) and a plot (report.png), from the
episode rows of counterfactual.closed_loop (pandas; matplotlib for the plot).

Per filter, over its episodes that did not fail:

- collisions per 1,000 episodes with the exact (Clopper-Pearson) 95% interval; those from
  behind and those in the first EARLY_S apart; those not in `all`'s run of the episode and
  those only in it;
- progress: its summed distance travelled over the `all` filter's on the same episodes [%];
  the share of episodes that reached the goal;
- comfort: the mean of the episodes' largest deceleration and largest jerk, over `all`'s;
- objects: perceived and planned per step, and the share dropped (1 - planned / perceived,
  summed over all steps);
- planning time: the plans with the kept objects over the same scenes planned with all
  objects, back to back in the same step (the planner alone, from cold per-ego caches), on all
  episodes and on the densest quarter (the episodes whose `all` run perceived the most objects
  per plan); the filter's own time per plan (model inference, online labels) apart.

Relative columns compare paired episodes (the same episode index under both filters) and are
empty without an `all` run.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow as pa
from scipy.special import betaincinv

REFERENCE = "all"
# Collisions this soon after the start [s] are counted apart: the ego is placed as in the
# dataset (1 m from other cars, at a random speed), and some starts leave no time to react.
EARLY_S = 2.0
REPORT = "report.md"
PLOT = "report.png"


def clopper_pearson(k: int, n: int, level: float = 0.95) -> tuple[float, float]:
    """The exact binomial interval of k events in n trials (as fractions): the quantiles
    alpha/2 of Beta(k, n - k + 1) and 1 - alpha/2 of Beta(k + 1, n - k), alpha = 1 - level
    (Clopper and Pearson 1934), 0 and 1 at the ends."""
    if n == 0:
        return math.nan, math.nan
    alpha = 1.0 - level
    low = float(betaincinv(k, n - k + 1, alpha / 2.0)) if k > 0 else 0.0
    high = float(betaincinv(k + 1, n - k, 1.0 - alpha / 2.0)) if k < n else 1.0
    return low, high


def summary(table: pa.Table) -> pd.DataFrame:
    """One row per filter (module docstring), filters in name order with `all` first."""
    df = table.to_pandas()
    ok = df[df["outcome"] != "failed"]
    ref = ok[ok["filter"] == REFERENCE].set_index("episode")
    dense: set[int] = set()
    if len(ref):
        cut = ref["perceived_mean"].quantile(0.75)
        dense = set(ref.index[ref["perceived_mean"] >= cut])
    names = sorted(df["filter"].unique(), key=lambda n: (n != REFERENCE, n))
    rows = []
    for name in names:
        mine = ok[ok["filter"] == name].set_index("episode")
        n = len(mine)
        k = int(mine["collision"].sum())
        low, high = clopper_pearson(k, n)
        paired = mine.index.intersection(ref.index)
        row = {
            "filter": name,
            "episodes": n,
            "failed": int(((df["filter"] == name) & (df["outcome"] == "failed")).sum()),
            "collisions": k,
            "from_behind": int(mine["collision_from_behind"].sum()),
            "early": int((mine["collision"] & (mine["collision_time_s"] < EARLY_S)).sum()),
            "per_1000": 1000.0 * k / n if n else math.nan,
            "per_1000_low": 1000.0 * low,
            "per_1000_high": 1000.0 * high,
            "goal_share": float(mine["reached_goal"].mean()) if n else math.nan,
            "fallbacks_per_episode": float(mine["fallbacks"].mean()) if n else math.nan,
            "min_gap_m": float(mine["min_gap_m"].replace(np.inf, np.nan).min()) if n else math.nan,
            "perceived_per_plan": _ratio(mine["perceived_total"].sum(), mine["plans"].sum()),
            "planned_per_plan": _ratio(mine["planned_total"].sum(), mine["plans"].sum()),
            "dropped_share": 1.0
            - _ratio(mine["planned_total"].sum(), mine["perceived_total"].sum()),
            "plan_ms_per_step": 1000.0 * float(mine["plan_time_mean_s"].mean()) if n else math.nan,
            "filter_ms_per_step": 1000.0 * float(mine["filter_time_mean_s"].mean())
            if n
            else math.nan,
        }
        if len(paired):
            a, b = mine.loc[paired], ref.loc[paired]
            row["extra_collisions"] = int((a["collision"] & ~b["collision"]).sum())
            row["avoided_collisions"] = int((~a["collision"] & b["collision"]).sum())
            row["progress_vs_all"] = _ratio(a["distance_m"].sum(), b["distance_m"].sum())
            row["decel_vs_all"] = _ratio(a["max_decel_mps2"].mean(), b["max_decel_mps2"].mean())
            row["jerk_vs_all"] = _ratio(a["max_jerk_mps3"].mean(), b["max_jerk_mps3"].mean())
            hard = paired.intersection(sorted(dense))
            row["plan_time_vs_all_dense"] = _time_ratio(a.loc[hard]) if len(hard) else math.nan
        row["plan_time_vs_all"] = _time_ratio(mine) if n else math.nan
        rows.append(row)
    return pd.DataFrame(rows)


def _time_ratio(df: pd.DataFrame) -> float:
    """Planning time with the kept objects over the same scenes' with all of them, timed back
    to back in each plan (closed_loop.plan_both), summed over the episodes' plans."""
    mine = float((df["plan_time_mean_s"] * df["plans"]).sum())
    full = float((df["plan_time_full_mean_s"] * df["plans"]).sum())
    return _ratio(mine, full)


def _ratio(a: float, b: float) -> float:
    return float(a) / float(b) if b else math.nan


def _pct(x: float) -> str:
    return "" if not np.isfinite(x) else f"{100.0 * x:.1f}%"


def _int(x: object) -> str:
    return "" if x is None or (isinstance(x, float) and not np.isfinite(x)) else str(int(x))  # type: ignore[call-overload]


def _num(x: float, digits: int = 2) -> str:
    return "" if not np.isfinite(x) else f"{x:.{digits}f}"


def markdown(summary_df: pd.DataFrame) -> str:
    """The report's table as Markdown."""
    head = (
        "| filter | episodes | collisions (from behind, in the first 2 s) | per 1,000 [95% CI] "
        "| not in all / only in all | goal reached "
        "| progress vs all | max decel vs all | max jerk vs all | fallbacks / episode "
        "| objects perceived / planned per plan | dropped | plan time / plan | vs all "
        "| vs all, densest quarter | filter time / plan |\n"
        "|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n"
    )
    lines = []
    for r in summary_df.to_dict("records"):
        lines.append(
            f"| {r['filter']} | {r['episodes']} | {r['collisions']} ({r['from_behind']}, "
            f"{r['early']}) "
            f"| {_num(r['per_1000'], 0)} [{_num(r['per_1000_low'], 0)}, "
            f"{_num(r['per_1000_high'], 0)}] "
            f"| {_int(r.get('extra_collisions'))} / {_int(r.get('avoided_collisions'))} "
            f"| {_pct(r['goal_share'])} "
            f"| {_pct(r.get('progress_vs_all', math.nan))} "
            f"| {_pct(r.get('decel_vs_all', math.nan))} | {_pct(r.get('jerk_vs_all', math.nan))} "
            f"| {_num(r['fallbacks_per_episode'])} "
            f"| {_num(r['perceived_per_plan'], 1)} / {_num(r['planned_per_plan'], 1)} "
            f"| {_pct(r['dropped_share'])} | {_num(r['plan_ms_per_step'])} ms "
            f"| {_pct(r.get('plan_time_vs_all', math.nan))} "
            f"| {_pct(r.get('plan_time_vs_all_dense', math.nan))} "
            f"| {_num(r['filter_ms_per_step'])} ms |"
        )
    return head + "\n".join(lines) + "\n"


def write_report(table: pa.Table, root: Path) -> pd.DataFrame:
    """Writes root/report.md and root/report.png; returns the summary."""
    df = summary(table)
    text = (
        "# Closed loop: driving with only the objects a filter keeps\n\n"
        f"{len(table)} episode rows in {root}. Collisions: the ego's box against any SUMO "
        "vehicle's (from behind: the other vehicle's centre behind the ego's). Relative "
        "columns: the same episodes under `all`. Plan time: the planner alone; the filter's "
        "own time (model inference, the oracle's online labels) apart.\n\n"
        + markdown(df)
        + f"\n![closed loop]({PLOT})\n"
    )
    (root / REPORT).write_text(text)
    plot(df, root / PLOT)
    return df


def plot(summary_df: pd.DataFrame, path: Path) -> None:
    """Collisions per 1,000 (95% interval), objects dropped against progress, and planning
    time against `all` per filter."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(summary_df["filter"])
    x = np.arange(len(names))
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    rate = summary_df["per_1000"].to_numpy(float)
    err = np.stack(
        [
            rate - summary_df["per_1000_low"].to_numpy(float),
            summary_df["per_1000_high"].to_numpy(float) - rate,
        ]
    )
    axes[0].bar(x, rate, yerr=err, capsize=4, color="tab:red")
    axes[0].set_ylabel("collisions per 1,000 episodes (95% CI)")
    progress = summary_df.get("progress_vs_all", pd.Series([np.nan] * len(names)))
    axes[1].scatter(100 * summary_df["dropped_share"], 100 * progress.to_numpy(float))
    for i, name in enumerate(names):
        axes[1].annotate(name, (100 * summary_df["dropped_share"][i], 100 * progress.iloc[i]))
    axes[1].set_xlabel("objects dropped [%]")
    axes[1].set_ylabel("progress vs all [%]")
    for key, label, shift in (
        ("plan_time_vs_all", "all episodes", -0.2),
        ("plan_time_vs_all_dense", "densest quarter", 0.2),
    ):
        values = summary_df.get(key, pd.Series([np.nan] * len(names))).to_numpy(float)
        axes[2].bar(x + shift, 100 * values, width=0.4, label=label)
    axes[2].set_ylabel("planning time per plan vs all [%]")
    axes[2].legend()
    for ax in (axes[0], axes[2]):
        ax.set_xticks(x, names, rotation=30, ha="right")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
