"""Open loop: on a labelled dataset, each scene's plan with only the objects a filter keeps
against its plan with all of them (docs/closed_loop.md, "Open loop").

    python -m counterfactual.open_loop --data DATASET --filter FILTER [--filter FILTER ...]
        [--model DIR] --out DIR [--scenarios N]

Per scene and filter (counterfactual.filters; the oracle reads the dataset's exact add-one
labels instead of computing them again): the ADE [m] between the filtered and the full plan,
the dropped objects whose predicted boxes the filtered plan overlaps while the full plan does
not (a conflict the filter caused), and the planning time of both (timed as in the closed loop:
the route made beforehand, the per-ego caches cold, the two back to back in alternating
order). Writes DIR/open_loop.parquet (one row per scene and filter) and DIR/open_loop.md (one
row per filter). Invalid input: one line `error: ...` on stderr, exit code 2.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa

from counterfactual import shards
from counterfactual.closed_loop import plan_both, timed_plan
from counterfactual.config import ConfigError, LabelConfig
from counterfactual.dataset import scenarios_from_table
from counterfactual.filters import (
    FilterContext,
    FilterKind,
    FilterSpec,
    Selection,
    parse_filter,
    select,
)
from counterfactual.labels import ade
from counterfactual.shards import DatasetError, read_dataset
from planner import PlannerConfig, Scenario, Trajectory
from planner.scenario import ObjectTracks, boxes_overlap

RESULTS = "open_loop.parquet"
REPORT = "open_loop.md"


def hit_objects(
    trajectory: Trajectory, length: float, width: float, objects: ObjectTracks
) -> np.ndarray:
    """(N,) whether the ego's planned box (length, width [m]) overlaps each object's predicted
    box at any planned step (oriented boxes, the objects at ObjectTracks.positions_at and
    headings_at, as the planner's own collision check samples them)."""
    if not len(objects):
        return np.zeros(0, dtype=bool)
    pos = objects.positions_at(trajectory.t)
    heading = objects.headings_at(pos)
    hit = boxes_overlap(
        (trajectory.x[None], trajectory.y[None], trajectory.heading[None], length, width),
        (pos[..., 0], pos[..., 1], heading, objects.length[:, None], objects.width[:, None]),
    )
    return np.asarray(hit.any(axis=1))


def scene_rows(
    scene_id: int,
    scenario: Scenario,
    labels: np.ndarray,
    filters: Sequence[FilterSpec],
    context: FilterContext,
) -> list[dict[str, Any]]:
    """One row per filter for one scene; labels (N,) are the dataset's add-one relevance [m]."""
    cfg = context.labels.planner
    full = timed_plan(scenario, cfg)
    ego = scenario.ego
    full_hits = hit_objects(full.trajectory, ego.length, ego.width, scenario.objects)
    n = len(scenario.objects)
    rows = []
    for k, spec in enumerate(filters):
        if spec.kind is FilterKind.ORACLE:
            selection = Selection(np.flatnonzero(labels > spec.value), labels, 0.0)
        else:
            selection = select(spec, scenario, context)
        # Timed back to back with the full scene, in alternating order (closed_loop.plan_both):
        # the plan made second would otherwise find what the first left warm.
        filtered, full_time = plan_both(scenario, selection.keep, cfg, scene_id + k)
        dropped = np.setdiff1d(np.arange(n), selection.keep)
        hits = hit_objects(
            filtered.trajectory, ego.length, ego.width, scenario.objects.subset(dropped)
        )
        new_hits = hits & ~full_hits[dropped]
        distance = ade(filtered.trajectory, full.trajectory)
        rows.append(
            {
                "scenario_id": scene_id,
                "filter": spec.name,
                "objects": n,
                "kept": int(selection.keep.size),
                "ade_m": distance,
                "identical": distance == 0.0,
                "conflicts_with_dropped": int(new_hits.sum()),
                "conflict_objects": [scenario.objects.ids[i] for i in dropped[new_hits]],
                "status_full": full.status.value,
                "status": filtered.status.value,
                "plan_time_full_s": full_time,
                "plan_time_s": filtered.plan_time_s,
                "filter_time_s": selection.time_s,
            }
        )
    return rows


def evaluate(
    data: str | Path,
    filters: Sequence[FilterSpec],
    context: FilterContext,
    scenarios: int | None = None,
) -> pd.DataFrame:
    """Rows of every (scene, filter) of a dataset (its first `scenarios` scenes)."""
    table = read_dataset(data)
    if not table.num_rows:
        raise DatasetError(f"{data}: no labelled rows")
    relevance = table.column("relevance").to_numpy()
    junctions = table.column("junction_id").to_pylist()
    rows: list[dict[str, Any]] = []
    start = 0
    for count, (scene_id, scenario) in enumerate(scenarios_from_table(table)):
        if scenarios is not None and count >= scenarios:
            break
        n = len(scenario.objects)
        labels = relevance[start : start + n]
        here = dataclasses.replace(context, junction=junctions[start])
        start += n
        rows.extend(scene_rows(scene_id, scenario, labels, filters, here))
    return pd.DataFrame(rows)


def summary(df: pd.DataFrame) -> pd.DataFrame:
    """One row per filter: scenes, objects dropped, ADE, identical plans, conflicts caused,
    planning time against the full scene's."""
    out = []
    for name, g in df.groupby("filter", sort=False):
        out.append(
            {
                "filter": name,
                "scenes": len(g),
                "dropped_share": 1.0 - g["kept"].sum() / max(g["objects"].sum(), 1),
                "ade_mean_m": float(g["ade_m"].mean()),
                "ade_max_m": float(g["ade_m"].max()),
                "identical_share": float(g["identical"].mean()),
                "scenes_with_conflict": int((g["conflicts_with_dropped"] > 0).sum()),
                "plan_time_vs_full": float(g["plan_time_s"].sum() / g["plan_time_full_s"].sum()),
                "filter_ms": 1000.0 * float(g["filter_time_s"].mean()),
            }
        )
    return pd.DataFrame(out)


def markdown(summary_df: pd.DataFrame) -> str:
    """The summary as a Markdown table."""
    lines = [
        "| filter | scenes | dropped | ADE mean / max [m] | identical plans "
        "| scenes with a conflict caused | plan time vs full | filter time / scene |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for r in summary_df.to_dict("records"):
        lines.append(
            f"| {r['filter']} | {r['scenes']} | {100 * r['dropped_share']:.1f}% "
            f"| {r['ade_mean_m']:.3f} / {r['ade_max_m']:.3f} | {100 * r['identical_share']:.1f}% "
            f"| {r['scenes_with_conflict']} | {100 * r['plan_time_vs_full']:.1f}% "
            f"| {r['filter_ms']:.2f} ms |"
        )
    return "\n".join(lines) + "\n"


def write_results(df: pd.DataFrame, out: str | Path) -> pd.DataFrame:
    """Writes DIR/open_loop.parquet and DIR/open_loop.md; returns the summary."""
    root = Path(out)
    root.mkdir(parents=True, exist_ok=True)
    shards.write_parquet(root / RESULTS, pa.Table.from_pandas(df, preserve_index=False))
    summ = summary(df)
    (root / REPORT).write_text(
        "# Open loop: the plan with only the filtered objects against the full scene's\n\n"
        + markdown(summ)
    )
    return summ


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    from model.inference import ModelError, RelevanceModel
    from planner.cli import DefaultsHelpFormatter, fail

    parser = argparse.ArgumentParser(
        prog="python -m counterfactual.open_loop",
        description="Each scene's plan with only the filtered objects against the full plan.",
        formatter_class=DefaultsHelpFormatter,
    )
    parser.add_argument("--data", required=True, help="a labelled dataset directory")
    parser.add_argument("--filter", action="append", required=True, help="as closed_loop's")
    parser.add_argument("--model", help="relevance model directory (model and topk filters)")
    parser.add_argument("--out", required=True, help="output directory")
    parser.add_argument("--scenarios", type=int, help="only the first N scenes")
    args = parser.parse_args(argv)
    if args.scenarios is not None and args.scenarios < 1:
        fail(f"--scenarios must be >= 1, got {args.scenarios}")
    try:
        filters = list(dict.fromkeys(parse_filter(f) for f in args.filter))
        needs = [f.name for f in filters if f.needs_model]
        if needs and not args.model:
            raise ConfigError(f"filter {needs[0]} needs --model DIR")
        model = RelevanceModel.load(args.model) if args.model else None
        context = FilterContext(model=model, labels=LabelConfig(planner=PlannerConfig()))
        df = evaluate(args.data, filters, context, args.scenarios)
        summ = write_results(df, args.out)
    except (ConfigError, DatasetError, ModelError, OSError) as e:
        fail(str(e))
    json.dump(
        {
            "out": str(args.out),
            "filters": {
                r["filter"]: {
                    "dropped": round(r["dropped_share"], 4),
                    "ade_mean_m": round(r["ade_mean_m"], 4),
                    "scenes_with_conflict": r["scenes_with_conflict"],
                }
                for r in summ.to_dict("records")
            },
        },
        sys.stdout,
    )
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
