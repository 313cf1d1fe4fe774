"""Ablations: the same scenarios under two planner configurations, labelled, trained, reported."""

from __future__ import annotations

from pathlib import Path

import pytest

from counterfactual.ablate import main, run_ablation
from planner.config import PlannerConfig

ABLATIONS = Path(__file__).resolve().parents[2] / "ablations"


def test_every_shipped_ablation_is_a_valid_planner_config() -> None:
    files = sorted(ABLATIONS.glob("*.toml"))
    assert {f.stem for f in files} >= {
        "no_jerk_cost",
        "high_accel_weight",
        "harder_decel_limit",
        "short_junction_margin",
        "clarabel_solver",
    }
    for f in files:
        assert PlannerConfig.from_toml(f) != PlannerConfig(), f.name


def test_an_ablation_labels_the_same_rows_and_reports_each_configuration(tmp_path: Path) -> None:
    configs = [ABLATIONS / "clarabel_solver.toml", ABLATIONS / "harder_decel_limit.toml"]
    default, clarabel, harder = run_ablation(
        configs, scenarios=8, seed=4, out=tmp_path, progress=False
    )
    assert (default.name, clarabel.name, harder.name) == (
        "default",
        "clarabel_solver",
        "harder_decel_limit",
    )
    assert default.agreement == 1.0 and default.mean_abs_difference == 0.0
    assert clarabel.objects == harder.objects == default.objects > 0
    # The same QPs solved by another solver: the same labels up to solver tolerance.
    assert clarabel.agreement >= 0.99 and clarabel.mean_abs_difference < 0.05
    text = (tmp_path / "report.md").read_text()
    for name in ("default", "clarabel_solver", "harder_decel_limit"):
        assert f"| {name} |" in text
    assert (tmp_path / "ablation.png").read_bytes()[:4] == b"\x89PNG"


def test_bad_ablation_input_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.toml"
    bad.write_text("[cost]\njerk_wieght = 0\n")
    with pytest.raises(SystemExit) as exc:
        main(["--configs", str(bad), "--scenarios", "5", "--seed", "0", "--out", str(tmp_path)])
    assert exc.value.code == 2
    assert "cost.jerk_wieght" in capsys.readouterr().err
    with pytest.raises(SystemExit) as exc:
        main(["--scenarios", "2", "--seed", "0", "--out", str(tmp_path / "x")])
    assert exc.value.code == 2
