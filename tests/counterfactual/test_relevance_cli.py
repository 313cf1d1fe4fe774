"""`python -m counterfactual.relevance`: JSON out; invalid input gets exit code 2, one line."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
from cf_support import fig1, fig4

from counterfactual.relevance import main


def write(tmp_path: Path, doc: Any, name: str = "scenario.json") -> Path:
    path = tmp_path / name
    path.write_text(json.dumps(doc))
    return path


def run_main(argv: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    try:
        code = main(argv)
    except SystemExit as exc:
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    return code, out, err


def test_fig1_through_the_command_line(tmp_path: Path) -> None:
    """The issue's check, end to end: add gives both cars well above 0, remove about 0."""
    path = write(tmp_path, fig1().to_dict())
    docs = {}
    for mode in ("add", "remove"):
        proc = subprocess.run(
            [sys.executable, "-m", "counterfactual.relevance", str(path), "--mode", mode],
            capture_output=True,
            text=True,
            check=False,
        )
        assert proc.returncode == 0, proc.stderr
        assert proc.stderr == ""
        docs[mode] = json.loads(proc.stdout)
    assert docs["add"]["mode"] == "add"
    assert docs["add"]["reference_status"] == "ok"
    assert min(docs["add"]["relevance"].values()) > 1.0
    assert max(docs["remove"]["relevance"].values()) < 0.05


def test_output_format(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run_main([str(write(tmp_path, fig4().to_dict()))], capsys)
    assert code == 0 and err == ""
    assert json.loads(out) == {"mode": "add", "relevance": {"S": 0.0}, "reference_status": "ok"}


def test_remove_mode_without_objects(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    doc = fig4().to_dict()
    doc["objects"] = []
    code, out, _ = run_main([str(write(tmp_path, doc)), "--mode", "remove"], capsys)
    assert code == 0
    assert json.loads(out) == {"mode": "remove", "relevance": {}, "reference_status": "ok"}


@pytest.mark.parametrize(
    ("raw", "message"),
    [
        ("{not json", "malformed JSON"),
        ('{"map": "town01_t"}', "ego"),
        ('{"map": "nowhere", "ego": {"x": 0, "y": 0, "heading": 0, "speed": 1,'
         ' "goal": {"x": 1, "y": 1}}}', "unknown map"),
    ],
)  # fmt: skip
def test_invalid_input_is_one_line_and_exit_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], raw: str, message: str
) -> None:
    path = tmp_path / "bad.json"
    path.write_text(raw)
    code, out, err = run_main([str(path)], capsys)
    assert code == 2
    assert out == ""
    assert err.startswith("error: ") and err.endswith("\n") and err.count("\n") == 1
    assert message in err


def test_missing_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    code, out, err = run_main([str(tmp_path / "absent.json")], capsys)
    assert (code, out) == (2, "")
    assert err.startswith("error: ") and err.count("\n") == 1


def test_invalid_planner_config(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    toml = tmp_path / "planner.toml"
    toml.write_text("[limits]\nno_such_key = 1\n")
    code, out, err = run_main(
        [str(write(tmp_path, fig4().to_dict())), "--config", str(toml)], capsys
    )
    assert (code, out) == (2, "")
    assert "no_such_key" in err and err.count("\n") == 1
