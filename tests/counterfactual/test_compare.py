"""The label distribution and its comparison with the authors' released labels."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from counterfactual.compare import (
    main,
    markdown,
    summarise_labels,
    summarise_reference,
    summarise_table,
)
from counterfactual.shards import read_dataset

# The authors' sample (../shared/reference/README.md); tests that need it skip without it.
REFERENCE = (
    Path(__file__).resolve().parents[3]
    / "shared"
    / "reference"
    / "authors-causal-dataset-sample.csv"
)
needs_reference = pytest.mark.skipif(not REFERENCE.is_file(), reason=f"{REFERENCE} is absent")


def test_summary_known_answers() -> None:
    relevance = np.array([0.0, 0.0, 0.05, 0.5, 2.0, 8.0])
    distance = np.array([10.0, 100.0, 30.0, 10.0, 30.0, 50.0])
    speed = np.array([1.0, 2.0, 6.0, 6.0, 12.0, 12.0])
    s = summarise_labels(relevance, distance, speed)
    assert s.objects == 6
    assert s.share_zero == pytest.approx(2 / 6)
    assert s.share_relevant == pytest.approx(3 / 6)
    assert s.share_above_1m == pytest.approx(2 / 6)
    assert s.nonzero_median == pytest.approx(1.25)
    assert s.max == 8.0
    assert s.objects_by_distance == (2, 2, 1, 1)
    assert s.relevant_by_distance == pytest.approx((0.5, 0.5, 1.0, 0.0))
    assert s.relevant_by_speed[0] == 0.0 and math.isnan(s.relevant_median_by_speed[0])
    assert s.relevant_median_by_speed[1:] == pytest.approx((0.5, 5.0))
    assert s.relevant_mean_by_speed[1:] == pytest.approx((0.5, 5.0))


@needs_reference
def test_reference_sample_matches_its_readme() -> None:
    s = summarise_reference(REFERENCE)
    assert s.objects == 1206
    assert s.share_zero == pytest.approx(0.82, abs=0.01)
    assert s.share_relevant == pytest.approx(0.11, abs=0.01)
    assert s.share_above_1m == pytest.approx(0.058, abs=0.005)
    assert s.nonzero_median == pytest.approx(0.49, abs=0.01)
    assert s.nonzero_p90 == pytest.approx(4.3, abs=0.05)
    assert s.max == pytest.approx(9.4, abs=0.05)
    assert s.relevant_by_distance[0] == pytest.approx(0.39, abs=0.01)
    assert s.relevant_by_distance[2] == pytest.approx(0.07, abs=0.01)
    assert s.relevant_by_distance[3] == pytest.approx(0.004, abs=0.002)


@needs_reference
def test_reference_relevance_grows_with_ego_speed() -> None:
    s = summarise_reference(REFERENCE)
    assert s.relevant_mean_by_speed[0] < s.relevant_mean_by_speed[2]


def test_our_relevance_falls_with_distance(small_dataset: Path) -> None:
    s = summarise_table(read_dataset(small_dataset))
    near, _, _, far = s.relevant_by_distance
    assert near > far
    assert 0.0 < s.share_relevant < 0.5
    assert 0.0 < s.max < 15.0


def test_markdown_has_one_column_per_summary(small_dataset: Path) -> None:
    table = read_dataset(small_dataset)
    text = markdown(
        {"add": summarise_table(table), "remove": summarise_table(table, "relevance_remove")}
    )
    lines = text.splitlines()
    assert lines[0] == "| | add | remove |"
    assert all(line.count("|") == 4 for line in lines)


def test_command_line(small_dataset: Path, capsys: pytest.CaptureFixture[str]) -> None:
    args = [str(small_dataset)] + (["--reference", str(REFERENCE)] if REFERENCE.is_file() else [])
    assert main(args) == 0
    out = capsys.readouterr().out
    assert out.startswith("| | ours, add (paper) | ours, remove (baseline) |")


def test_command_line_rejects_an_empty_directory(tmp_path: Path) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "counterfactual.compare", str(tmp_path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.startswith("error: ") and proc.stderr.count("\n") == 1
