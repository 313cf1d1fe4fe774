"""Every command's --help shows its options' defaults (and units where numbers have them)."""

from __future__ import annotations

import importlib

import pytest

COMMANDS = {
    "planner.plan": [],
    "planner.demo": ["(default: "],
    "counterfactual.relevance": ["(default: add)"],
    "counterfactual.generate": ["(default: town01_t)", "(default: 25)"],
    "counterfactual.compare": ["[veh/km^2]"],
    "counterfactual.ablate": ["(default: paper)", "[scenarios]"],
    "model.train": ["(default: paper)", "(default: 0)", "(default: 600)"],
    "model.evaluate": ["(default: all)"],
    "model.heatmap": ["cell size [m] (default: ", "window half-size [m] (default: "],
    "model.demo": ["[scenarios] (default: 300)", "(default: 0)", "(default: town01)"],
    "model.reproduce": ["[scenarios] (default: 10000)", "(default: town01)", "278 on town01"],
}


@pytest.mark.parametrize("module", sorted(COMMANDS))
def test_help_shows_defaults(module: str, capsys: pytest.CaptureFixture[str]) -> None:
    main = importlib.import_module(module).main
    with pytest.raises(SystemExit) as exc:
        main(["--help"])
    assert exc.value.code == 0
    out = " ".join(capsys.readouterr().out.split())  # argparse wraps lines
    assert "(default: None)" not in out and "(default: False)" not in out
    for text in COMMANDS[module]:
        assert text in out, f"{module} --help lacks {text!r}"


def test_planner_maps_subcommand_help(capsys: pytest.CaptureFixture[str]) -> None:
    from planner.maps import main

    with pytest.raises(SystemExit) as exc:
        main(["import-opendrive", "--help"])
    assert exc.value.code == 0
    assert "--out OUT" in capsys.readouterr().out
