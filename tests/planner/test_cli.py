"""`python -m planner.plan`: JSON out, and every invalid input gets exit code 2 and one line."""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

from planner.plan import main

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def base() -> dict[str, Any]:
    return {
        "map": "town01_t",
        "ego": {
            "x": -2.0,
            "y": 40.0,
            "heading": -math.pi / 2,
            "speed": 13.89,
            "goal": {"x": -2.0, "y": -250.0},
        },
        "objects": [
            {
                "id": "o1",
                "class": "vehicle",
                "length": 5.0,
                "width": 2.1,
                "x": -35.0,
                "y": -2.0,
                "heading": 0.0,
                "speed": 8.0,
                "predicted_trajectory": {"dt": 0.5, "points": [[-31.0, -2.0], [-27.0, -2.0]]},
            }
        ],
    }


def run_main(tmp_path: Path, doc: Any, capsys: pytest.CaptureFixture[str], raw: str | None = None):
    path = tmp_path / "scenario.json"
    path.write_text(raw if raw is not None else json.dumps(doc))
    with pytest.raises(SystemExit) as exc:
        main([str(path)])
    out, err = capsys.readouterr()
    return exc.value.code, out, err


def test_plan_prints_the_trajectory_as_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main([str(EXAMPLES / "free_road.json")]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["status"] == "ok"
    assert len(doc["trajectory"]) == 50
    assert doc["trajectory"][0]["t"] == pytest.approx(0.1)
    assert doc["trajectory"][-1]["t"] == pytest.approx(5.0)
    assert set(doc["trajectory"][0]) == {"t", "x", "y", "heading", "speed"}
    assert doc["iterations"] > 0 and doc["solve_time_ms"] > 0


def test_plan_as_a_subprocess_with_a_plot(tmp_path: Path) -> None:
    png = tmp_path / "plan.png"
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "planner.plan",
            str(EXAMPLES / "left_turn_from_stem.json"),
            "--plot",
            str(png),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["status"] == "ok"
    assert png.stat().st_size > 10_000
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def _set(doc: dict[str, Any], path: str, value: Any) -> dict[str, Any]:
    keys = path.split(".")
    target: Any = doc
    for k in keys[:-1]:
        target = target[int(k)] if isinstance(target, list) else target[k]
    if value is _DELETE:
        del target[keys[-1]]
    else:
        target[keys[-1]] = value
    return doc


_DELETE = object()

INVALID = [
    ("missing ego speed", "ego.speed", _DELETE, "ego.speed"),
    ("string speed", "ego.speed", "fast", "ego.speed"),
    ("negative speed", "ego.speed", -1.0, "ego.speed"),
    ("missing goal", "ego.goal", _DELETE, "ego.goal"),
    ("unknown map", "map", "atlantis", "map"),
    ("ego off the road", "ego.x", 30.0, "ego"),
    ("ego against traffic", "ego.heading", math.pi / 2, "ego"),
    ("goal behind the ego, no U-turns", "ego.goal", {"x": -2.0, "y": 100.0}, "ego.goal"),
    ("goal off the road", "ego.goal", {"x": 100.0, "y": 100.0}, "ego.goal"),
    (
        "point not a pair",
        "objects.0.predicted_trajectory.points",
        [[1.0, 2.0, 3.0]],
        "objects[0].predicted_trajectory.points[0]",
    ),
    (
        "point not numbers",
        "objects.0.predicted_trajectory.points",
        [[1.0, "a"]],
        "objects[0].predicted_trajectory.points[0]",
    ),
    ("zero dt", "objects.0.predicted_trajectory.dt", 0.0, "objects[0].predicted_trajectory.dt"),
    ("object without id", "objects.0.id", _DELETE, "objects[0].id"),
    ("unknown field", "ego.colour", "red", "ego.colour"),
]


@pytest.mark.parametrize(("label", "path", "value", "field"), INVALID, ids=[c[0] for c in INVALID])
def test_invalid_input_exits_2_with_one_line_naming_the_field(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    label: str,
    path: str,
    value: Any,
    field: str,
) -> None:
    code, out, err = run_main(tmp_path, _set(base(), path, value), capsys)
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1 and err.startswith("error: ")
    assert field in err


@pytest.mark.parametrize("raw", ['{"map": "town01_t", "ego": ', "[1, 2]", ""])
def test_malformed_json_exits_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], raw: str
) -> None:
    code, out, err = run_main(tmp_path, None, capsys, raw=raw)
    assert code == 2 and out == "" and err.count("\n") == 1


def test_non_finite_numbers_exit_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    raw = json.dumps(base()).replace('"x": -2.0', '"x": NaN', 1)
    code, out, err = run_main(tmp_path, None, capsys, raw=raw)
    assert code == 2 and out == "" and "ego.x" in err and "finite" in err
    raw = json.dumps(base()).replace("[-31.0, -2.0]", "[Infinity, -2.0]")
    code, out, err = run_main(tmp_path, None, capsys, raw=raw)
    assert code == 2 and "points[0]" in err


def test_a_missing_file_and_a_bad_config_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exc:
        main([str(tmp_path / "nope.json")])
    assert exc.value.code == 2
    toml = tmp_path / "bad.toml"
    toml.write_text("[limits]\nmax_acel = 2.0\n")
    with pytest.raises(SystemExit) as exc:
        main([str(EXAMPLES / "free_road.json"), "--config", str(toml)])
    assert exc.value.code == 2
    assert "limits.max_acel" in capsys.readouterr().err


def test_invalid_input_from_a_real_subprocess_has_no_traceback(tmp_path: Path) -> None:
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(_set(base(), "ego.x", 30.0)))
    proc = subprocess.run(
        [sys.executable, "-m", "planner.plan", str(path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert "Traceback" not in proc.stderr and proc.stderr.count("\n") == 1


def test_a_reader_that_closes_the_pipe_early_gets_no_traceback() -> None:
    """`python -m planner.plan scene.json | head -c 1`, the reader gone before the plan is
    written: the command stops quietly with exit code 1, nothing on stderr."""
    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        done = subprocess.run(
            [sys.executable, "-m", "planner.plan", str(EXAMPLES / "free_road.json")],
            stdout=write_end,
            stderr=subprocess.PIPE,
            text=True,
            timeout=120,
        )
    finally:
        os.close(write_end)
    assert done.returncode == 1
    assert "Traceback" not in done.stderr and "BrokenPipe" not in done.stderr, done.stderr
