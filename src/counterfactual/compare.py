"""The label distribution of a dataset, side by side with the authors' released labels.

    python -m counterfactual.compare DIR [--reference CSV] [--density LOW HIGH]

prints a markdown table: share of objects with relevance exactly 0, > 0.1 m and > 1 m; the
median, 90th percentile and maximum of the non-zero relevance; the share of relevant objects
(> 0.1 m) by the object's distance from the junction centre; the relevance of relevant objects
by ego speed. --density adds a column for the runs whose drawn density [veh/km^2] lies in
[LOW, HIGH). Distances here are Euclidean from the junction centre, as in the authors'
polar coordinates (their `obj_initial_distance`, `ego_speed`, `relevance` columns).
"""

from __future__ import annotations

import argparse
import itertools
import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.csv as pcsv

from counterfactual.shards import read_dataset
from planner.cli import fail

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


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    parser = argparse.ArgumentParser(
        prog="python -m counterfactual.compare",
        description="Label distribution of a dataset, optionally beside the authors' CSV.",
    )
    parser.add_argument("dataset", help="dataset directory (python -m counterfactual.generate)")
    parser.add_argument("--reference", help="the authors' released CSV")
    parser.add_argument(
        "--density",
        nargs=2,
        type=float,
        metavar=("LOW", "HIGH"),
        help="also summarise the runs with a density [veh/km^2] in [LOW, HIGH)",
    )
    args = parser.parse_args(argv)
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
