"""The label distribution of a dataset, side by side with the authors' released labels; or
the authors' rows relabelled by our planner.

    python -m counterfactual.compare DIR [--reference CSV] [--density LOW HIGH]
    python -m counterfactual.compare --relabel AUTHORS.csv [--map town01 --junction 278] [--json]

prints a markdown table: share of objects with relevance exactly 0, > 0.1 m and > 1 m; the
median, 90th percentile and maximum of the non-zero relevance; the share of relevant objects
(> 0.1 m) by the object's distance from the junction centre; the relevance of relevant objects
by ego speed. --density adds a column for the runs whose drawn density [veh/km^2] lies in
[LOW, HIGH). Distances here are Euclidean from the junction centre, as in the authors'
polar coordinates (their `obj_initial_distance`, `ego_speed`, `relevance` columns).

--relabel rebuilds each row of a CSV in the authors' format as a one-object scene at the
paper's junction (counterfactual.authors; docs/counterfactual.md, "Relabelling the authors'
rows"), labels it with counterfactual.relevance (mode add) and prints how far the labels
agree: rows rebuilt and skipped (with the reasons), precision, recall and F1 of relevant
(> 0.1 m), Spearman's rank correlation and the RMSE [m], over all rows, beyond 12.5 m of the
centre, per ego side, per object side and heading, per object distance bin. --json adds one
JSON object with the overall numbers (keys n, skipped, precision, recall, f1, spearman, rmse,
f1_beyond_12_5m, ...) as the last line.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.csv as pcsv

from counterfactual.authors import (
    NEAR_CENTRE,
    Agreement,
    AuthorsError,
    RebuildConfig,
    Relabelled,
    agreement_groups,
    read_authors_csv,
    relabel,
)
from counterfactual.shards import read_dataset
from planner.cli import DefaultsHelpFormatter, fail
from planner.lanemap import MapError

RELEVANT = 0.1  # [m] an object counts as relevant above this ADE
DISTANCE_BINS = (0.0, 20.0, 40.0, 80.0, math.inf)  # [m] from the junction centre
SPEED_BINS = (0.0, 5.0, 10.0, math.inf)  # [m/s] ego speed


@dataclass(frozen=True)
class LabelSummary:
    """The distribution of relevance labels, M objects.

    Attributes:
        objects: M.
        share_zero: Share with relevance exactly 0.
        share_relevant: Share above RELEVANT (0.1 m).
        share_above_1m: Share above 1 m.
        nonzero_median: Median of the non-zero relevance [m] (NaN if none).
        nonzero_p90: 90th percentile of the non-zero relevance [m].
        max: Largest relevance [m].
        relevant_by_distance: Per DISTANCE_BINS bin, the share of relevant objects (NaN where
            the bin is empty).
        objects_by_distance: Per DISTANCE_BINS bin, the number of objects.
        relevant_median_by_speed: Per SPEED_BINS bin of ego speed, the median relevance of
            the relevant objects [m].
        relevant_mean_by_speed: Per SPEED_BINS bin, their mean relevance [m].
        relevant_by_speed: Per SPEED_BINS bin, the share of relevant objects.
    """

    objects: int
    share_zero: float
    share_relevant: float
    share_above_1m: float
    nonzero_median: float
    nonzero_p90: float
    max: float
    relevant_by_distance: tuple[float, ...]
    objects_by_distance: tuple[int, ...]
    relevant_median_by_speed: tuple[float, ...]
    relevant_mean_by_speed: tuple[float, ...]
    relevant_by_speed: tuple[float, ...]


def summarise_labels(
    relevance: np.ndarray, distance: np.ndarray, ego_speed: np.ndarray
) -> LabelSummary:
    """The summary of M labels.

    Args:
        relevance: (M,) ADE [m].
        distance: (M,) object distance from the junction centre [m].
        ego_speed: (M,) ego speed [m/s].
    """
    r = np.asarray(relevance, dtype=float)
    d = np.asarray(distance, dtype=float)
    v = np.asarray(ego_speed, dtype=float)
    nonzero = r[r > 0.0]
    relevant = r > RELEVANT

    def share(mask: np.ndarray) -> float:
        return float(np.mean(relevant[mask])) if mask.any() else math.nan

    d_bins = [(d >= lo) & (d < hi) for lo, hi in itertools.pairwise(DISTANCE_BINS)]
    v_bins = [(v >= lo) & (v < hi) for lo, hi in itertools.pairwise(SPEED_BINS)]
    return LabelSummary(
        objects=int(r.size),
        share_zero=float(np.mean(r == 0.0)) if r.size else math.nan,
        share_relevant=float(np.mean(relevant)) if r.size else math.nan,
        share_above_1m=float(np.mean(r > 1.0)) if r.size else math.nan,
        nonzero_median=float(np.median(nonzero)) if nonzero.size else math.nan,
        nonzero_p90=float(np.percentile(nonzero, 90)) if nonzero.size else math.nan,
        max=float(r.max()) if r.size else math.nan,
        relevant_by_distance=tuple(share(m) for m in d_bins),
        objects_by_distance=tuple(int(m.sum()) for m in d_bins),
        relevant_median_by_speed=tuple(
            float(np.median(r[m & relevant])) if (m & relevant).any() else math.nan for m in v_bins
        ),
        relevant_mean_by_speed=tuple(
            float(np.mean(r[m & relevant])) if (m & relevant).any() else math.nan for m in v_bins
        ),
        relevant_by_speed=tuple(share(m) for m in v_bins),
    )


def summarise_table(table: pa.Table, column: str = "relevance") -> LabelSummary:
    """The summary of a dataset's rows (counterfactual.shards.SCHEMA), plan fallbacks included."""
    c = table.select([column, "obj_x", "obj_y", "junction_x", "junction_y", "ego_speed"])
    cols = {name: np.asarray(c.column(name).to_numpy(), dtype=float) for name in c.column_names}
    distance = np.hypot(cols["obj_x"] - cols["junction_x"], cols["obj_y"] - cols["junction_y"])
    return summarise_labels(cols[column], distance, cols["ego_speed"])


def summarise_reference(path: str | Path) -> LabelSummary:
    """The summary of the authors' released CSV (columns relevance, obj_initial_distance,
    ego_speed)."""
    table = pcsv.read_csv(path)
    return summarise_labels(
        table.column("relevance").to_numpy(),
        table.column("obj_initial_distance").to_numpy(),
        table.column("ego_speed").to_numpy(),
    )


def comparison_columns(
    table: pa.Table,
    reference: str | Path | None = None,
    density: tuple[float, float] | None = None,
) -> dict[str, LabelSummary]:
    """The columns of the comparison: our add and remove labels, our add labels of the runs
    with a density [veh/km^2] in [low, high) when `density` is given, the authors' CSV when
    `reference` is given.

    Raises:
        ValueError: no rows in the density range.
        OSError, pyarrow.ArrowInvalid, KeyError: the reference cannot be read.
    """
    columns = {
        "ours, add (paper)": summarise_table(table, "relevance"),
        "ours, remove (baseline)": summarise_table(table, "relevance_remove"),
    }
    if density is not None:
        low, high = density
        drawn = table.column("density_veh_per_km2").to_numpy()
        subset = table.filter(pa.array((drawn >= low) & (drawn < high)))
        if subset.num_rows == 0:
            raise ValueError(f"no rows with a density in [{low:g}, {high:g}) veh/km^2")
        columns[f"ours, add, {low:g}-{high:g} veh/km^2"] = summarise_table(subset, "relevance")
    if reference is not None:
        columns["authors"] = summarise_reference(reference)
    return columns


def _bin_names(bins: Sequence[float], unit: str) -> list[str]:
    names = []
    for lo, hi in itertools.pairwise(bins):
        names.append(f"{lo:g}-{hi:g} {unit}" if math.isfinite(hi) else f">= {lo:g} {unit}")
    return names


def markdown_table(head: Sequence[str], rows: Sequence[Sequence[object]]) -> list[str]:
    """The lines of a markdown table: the header, the rule, one line per row (an empty cell
    is written "| |")."""

    def line(cells: Sequence[object]) -> str:
        return "|" + "|".join(f" {c} " if str(c) else " " for c in cells) + "|"

    return [line(head), "|" + "---|" * len(head), *(line(row) for row in rows)]


def markdown(columns: dict[str, LabelSummary]) -> str:
    """A markdown table with one column per summary."""

    def pct(x: float) -> str:
        return "-" if math.isnan(x) else f"{100.0 * x:.1f}%"

    def metres(x: float) -> str:
        return "-" if math.isnan(x) else f"{x:.2f} m"

    rows: list[tuple[str, list[str]]] = [
        ("objects", [str(s.objects) for s in columns.values()]),
        ("relevance = 0", [pct(s.share_zero) for s in columns.values()]),
        (f"relevance > {RELEVANT:g} m", [pct(s.share_relevant) for s in columns.values()]),
        ("relevance > 1 m", [pct(s.share_above_1m) for s in columns.values()]),
        ("non-zero: median", [metres(s.nonzero_median) for s in columns.values()]),
        ("non-zero: 90th percentile", [metres(s.nonzero_p90) for s in columns.values()]),
        ("max", [metres(s.max) for s in columns.values()]),
    ]
    for k, name in enumerate(_bin_names(DISTANCE_BINS, "m")):
        rows.append(
            (
                f"share > {RELEVANT:g} m, object {name} from the junction",
                [
                    f"{pct(s.relevant_by_distance[k])} (n={s.objects_by_distance[k]})"
                    for s in columns.values()
                ],
            )
        )
    for k, name in enumerate(_bin_names(SPEED_BINS, "m/s")):
        rows.append(
            (
                f"ego speed {name}: share > {RELEVANT:g} m / their median / mean",
                [
                    f"{pct(s.relevant_by_speed[k])} / {metres(s.relevant_median_by_speed[k])}"
                    f" / {metres(s.relevant_mean_by_speed[k])}"
                    for s in columns.values()
                ],
            )
        )
    table = markdown_table(["", *columns], [[name, *values] for name, values in rows])
    return "\n".join(table)


def relabel_report(result: Relabelled) -> tuple[str, dict[str, object]]:
    """The markdown report of a relabelling and its JSON summary."""
    groups = agreement_groups(result)
    skipped: dict[str, int] = {}
    for reason in result.reasons:
        if reason:
            skipped[reason] = skipped.get(reason, 0) + 1

    def num(x: float) -> str:
        return "-" if math.isnan(x) else f"{x:.2f}"

    def cells(a: Agreement) -> list[object]:
        rel = f"{a.relevant_theirs} / {a.relevant_ours} / {a.relevant_both}"
        return [a.n, rel, num(a.precision), num(a.recall), num(a.f1), num(a.spearman)]

    head = ["rows", "n", "relevant theirs / ours / both", "precision", "recall", "F1"]
    head += ["Spearman"]
    rows = [[name, *cells(a)] for name, a in groups.items()]
    total = len(result.reasons)
    lines = [f"rebuilt {groups['all'].n} of {total} rows; skipped {total - groups['all'].n}:"]
    lines += [f"- {reason}: {count}" for reason, count in sorted(skipped.items())]
    lines += ["", f"RMSE {num(groups['all'].rmse)} m over the rebuilt rows", ""]
    lines += markdown_table(head, rows)
    overall = groups["all"]
    beyond = groups[f"object beyond {NEAR_CENTRE:g} m"]

    def finite(x: float) -> float | None:
        return None if math.isnan(x) else round(x, 6)

    summary: dict[str, object] = {
        "n": overall.n,
        "skipped": total - overall.n,
        "skipped_reasons": dict(sorted(skipped.items())),
        "relevant_theirs": overall.relevant_theirs,
        "relevant_ours": overall.relevant_ours,
        "relevant_both": overall.relevant_both,
        "precision": finite(overall.precision),
        "recall": finite(overall.recall),
        "f1": finite(overall.f1),
        "spearman": finite(overall.spearman),
        "rmse": finite(overall.rmse),
        "n_beyond_12_5m": beyond.n,
        "f1_beyond_12_5m": finite(beyond.f1),
        "spearman_beyond_12_5m": finite(beyond.spearman),
    }
    return "\n".join(lines), summary


def relabel_main(args: argparse.Namespace) -> int:
    """--relabel: rebuild, label and compare the rows of an authors' CSV."""
    if args.dataset or args.reference or args.density:
        fail("--relabel takes no dataset, --reference or --density")
    try:
        rows = read_authors_csv(args.relabel)
    except AuthorsError as e:
        fail(f"--relabel: {e}")
    if len(rows) == 0:
        fail(f"--relabel {args.relabel}: no rows")
    config = RebuildConfig(map=args.map, junction=args.junction)
    try:
        result = relabel(rows, config, progress=args.progress)
    except (MapError, AuthorsError) as e:
        fail(f"--map {args.map} --junction {args.junction}: {e}")
    text, summary = relabel_report(result)
    sys.stdout.write(text + "\n")
    if args.json:
        sys.stdout.write(json.dumps(summary) + "\n")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    parser = argparse.ArgumentParser(
        prog="python -m counterfactual.compare",
        description="Label distribution of a dataset, optionally beside the authors' CSV.",
        formatter_class=DefaultsHelpFormatter,
    )
    parser.add_argument(
        "dataset", nargs="?", help="dataset directory (python -m counterfactual.generate)"
    )
    parser.add_argument("--reference", help="the authors' released CSV")
    parser.add_argument(
        "--density",
        nargs=2,
        type=float,
        metavar=("LOW", "HIGH"),
        help="also summarise the runs with a density [veh/km^2] in [LOW, HIGH)",
    )
    parser.add_argument(
        "--relabel", metavar="CSV", help="relabel the rows of a CSV in the authors' format"
    )
    parser.add_argument("--map", default="town01", help="--relabel: the map (default town01)")
    parser.add_argument(
        "--junction", default="278", help="--relabel: the paper's junction on it (default 278)"
    )
    parser.add_argument("--json", action="store_true", help="--relabel: also a JSON summary")
    parser.add_argument(
        "--progress", action="store_true", help="--relabel: a progress bar on stderr"
    )
    args = parser.parse_args(argv)
    if args.relabel:
        return relabel_main(args)
    if args.dataset is None:
        fail("give a dataset directory, or --relabel CSV")
    table = read_dataset(args.dataset)
    if table.num_rows == 0:
        fail(f"{args.dataset}: no rows")
    density = (args.density[0], args.density[1]) if args.density else None
    try:
        columns = comparison_columns(table, density=density)
    except ValueError:
        low, high = args.density
        fail(f"--density {low:g} {high:g}: no rows in that range")
    if args.reference:
        try:
            columns["authors"] = summarise_reference(args.reference)
        except (OSError, pa.ArrowInvalid, KeyError) as e:
            fail(f"--reference {args.reference}: {e}")
    sys.stdout.write(markdown(columns) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
