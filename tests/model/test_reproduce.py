"""model.reproduce (`make reproduce`): the real pipeline, small (40 scenarios, two workers):
the report's paper-vs-ours table and its numbers, the figures, a second run that resumes the
dataset, and invalid arguments."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from model.reproduce import DEFAULT_REFERENCE, main

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def _shards(dataset: Path) -> dict[str, tuple[int, int]]:
    """{shard name: (inode, mtime [ns])}."""
    return {p.name: (p.stat().st_ino, p.stat().st_mtime_ns) for p in (dataset / "shards").iterdir()}


def test_a_small_run_reports_beside_the_paper_and_a_second_run_resumes(tmp_path: Path) -> None:
    out = tmp_path / "reproduce"
    args = ["--out", str(out), "--scenarios", "40", "--seed", "0", "--workers", "2"]
    assert main([*args, "--generalisation-scenarios", "4"]) == 0

    report = json.loads((out / "report.json").read_text())
    text = (out / "report.md").read_text()
    assert "| quantity | paper | this run |" in text
    for row in (
        "| ADE label range [m] | [0, 10.4] | [0, ",
        "| RMSE [m], paper features (12) | 0.5 | ",
        "| R^2, paper features | 0.79 | ",
        "| traffic density [veh/km^2] | 50-400 | 50-400 (drawn ",
        "| scenarios | 10,000 | ",
    ):
        assert row in text
    assert "| model inference per object [ms]" in text and "| 0.9 | " in text
    assert "| heatmap rate [Hz] (time per grid) | ~1 (~1 s) | " in text

    dataset = report["dataset"]
    assert dataset["scenarios"] == 40 and dataset["objects"] > 100
    assert dataset["density_range_veh_per_km2"] == [50.0, 400.0]
    low, high = dataset["ade_range_m"]
    assert low == 0.0 and 0.0 < high < 20.0
    assert report["same_split"]
    for kind in ("paper", "extended"):
        m = report["models"][kind]
        assert math.isfinite(m["rmse_m"]) and m["rmse_m"] > 0.0
        assert math.isfinite(m["r2"]) and m["r2"] <= 1.0
        assert 0.0 <= m["f1_relevant_0_1m"] <= 1.0
        assert m["test_ade_range_m"][0] == 0.0
        assert m["ap_relevant"] is None or 0.0 <= m["ap_relevant"] <= 1.0
    assert set(report["baselines"]) == {
        "always_zero",
        "nearest_to_ego",
        "nearest_to_junction",
        "remove_one",
    }
    assert "## Ranking, beside trivial predictors" in text
    assert "| remove-one labels | " in text and "| always zero | " in text

    latency = report["latency"]
    assert latency["objects"] > 0 and latency["online"]["max_abs_diff_to_dataset_m"] == 0.0
    online = latency["online"]["ms_per_object"]
    for kind in ("paper", "extended"):
        assert 0.0 < latency[kind]["batch_ms_per_object"] < online
        assert 0.0 < latency[kind]["predict_scene_ms_per_object"]
    assert report["heatmap"]["hz"] > 1.0  # the paper's ~1 Hz
    assert report["heatmap"]["cells"] > 400

    figures = report["figures"]
    assert figures["fig3_crossing_left_turn"]["ade_m"] > 1.0  # the ego yields to the car
    assert figures["fig4_waiting_at_stop_line"]["ade_m"] == 0.0  # identical plans
    assert len(figures["files"]) == 8  # Fig. 3, 4, four heatmaps, two of the predictions
    for relative in figures["files"].values():
        assert (out / relative).read_bytes()[:8] == PNG_MAGIC
        assert f"]({relative})" in text
    assert set(report["wall_s"]) >= {"1_dataset", "3_latency", "total"}
    assert report["authors"]["available"] == DEFAULT_REFERENCE.is_file()
    # The models at Town01's 11 other T-junctions, each on its own small dataset.
    others = report["generalisation"]
    assert sorted(r["junction"] for r in others) == sorted(
        ["26", "54", "87", "110", "143", "171", "194", "222", "255", "306", "332"]
    )
    for r in others:
        assert (out / "generalisation" / r["junction"] / "_manifest.json").is_file()
        assert r["extended"]["objects"] == r["paper"]["objects"] > 0
    assert text.count("| 194 | ") == 1 and "other T-junctions" in text
    if report["authors"]["available"]:
        assert "| | ours, add (paper) | ours, remove (baseline) | authors |" in text

    # A second run resumes the dataset: no shard is written again; the reference is absent.
    before = _shards(out / "dataset")
    absent = tmp_path / "no-reference.csv"
    assert main([*args, "--reference", str(absent), "--generalisation-scenarios", "0"]) == 0
    again = json.loads((out / "report.json").read_text())
    assert again["dataset"]["units_run"] == 0 and again["dataset"]["units_resumed"] == 2
    assert _shards(out / "dataset") == before
    assert again["dataset"]["ade_range_m"] == dataset["ade_range_m"]
    assert not again["authors"]["available"]
    assert f"Skipped: `{absent}` is absent" in (out / "report.md").read_text()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--scenarios", "0"], "--scenarios must be >= 10"),
        (["--scenarios", "9"], "--scenarios must be >= 10"),
        (["--workers", "0"], "--workers must be >= 1"),
        (["--seed", "-1"], "--seed must be >= 0"),
        (["--generalisation-scenarios", "-1"], "--generalisation-scenarios must be >= 0"),
        (["--map", "no_such_map"], "no_such_map"),
        (["--junction", "no_such_junction"], "is not a junction of map town01"),
    ],
)
def test_invalid_arguments_exit_2_with_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], message: str
) -> None:
    with pytest.raises(SystemExit) as exit_info:
        main(["--out", str(tmp_path / "out"), *args])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and message in err
    assert err.count("\n") == 1
    assert not (tmp_path / "out").exists()


def test_an_out_path_that_is_a_file_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    target = tmp_path / "file"
    target.write_text("")
    with pytest.raises(SystemExit) as exit_info:
        main(["--out", str(target), "--scenarios", "40"])
    assert exit_info.value.code == 2
    assert "is not a directory" in capsys.readouterr().err
