"""Command line: the counterfactual relevance of every object in one scenario.

    python -m counterfactual.relevance SCENARIO.json [--mode add|remove] [--config planner.toml]

Prints {"mode": "add", "relevance": {"o1": 6.1, "o2": 0.0}, "reference_status": "ok"} on stdout
(relevance in metres; reference_status is the status of the mode's reference plan: the empty
scene for add, the full scene for remove). Invalid input: one line `error: ...` on stderr,
nothing on stdout, exit code 2 (as `python -m planner.plan`).
"""

from __future__ import annotations

import sys
import types
from collections.abc import Sequence

from counterfactual.config import LabelConfig, Mode
from counterfactual.labels import Planner, label
from counterfactual.labels import relevance as _relevance
from planner.cli import (
    ArgumentParser,
    DefaultsHelpFormatter,
    load_config,
    load_scenario,
    print_json,
)
from planner.scenario import Scenario


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    parser = ArgumentParser(
        prog="python -m counterfactual.relevance",
        description="Counterfactual relevance (ADE [m]) of each object of a scenario (JSON).",
        formatter_class=DefaultsHelpFormatter,
    )
    parser.add_argument("scenario", help="scenario JSON file")
    parser.add_argument(
        "--mode",
        choices=[m.value for m in Mode],
        default=Mode.ADD.value,
        help="add: empty scene vs only this object (the paper); remove: all vs all but it",
    )
    parser.add_argument("--config", help="planner TOML overriding the defaults")
    args = parser.parse_args(argv)
    scenario = load_scenario(args.scenario)
    config = LabelConfig(planner=load_config(args.config))
    mode = Mode(args.mode)
    labels = label(scenario, modes=(mode,), config=config)
    reference = labels.reference_status if mode is Mode.ADD else labels.full_status
    out = {
        "mode": mode.value,
        "relevance": labels.relevance(mode),
        "reference_status": reference or labels.reference_status,
    }
    return print_json(out)


class _CallableModule(types.ModuleType):
    """`counterfactual.relevance` names both the labelling function and this command-line
    module: importing the module rebinds the package attribute to it. Calling the module calls
    the function, so `from counterfactual import relevance; relevance(scenario)` works whichever
    was bound last."""

    def __call__(
        self,
        scenario: Scenario,
        mode: Mode | str = Mode.ADD,
        config: LabelConfig | None = None,
        planner: Planner | None = None,
    ) -> dict[str, float]:
        return _relevance(scenario, mode, config, planner)


sys.modules[__name__].__class__ = _CallableModule

if __name__ == "__main__":
    sys.exit(main())
