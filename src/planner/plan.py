"""Command line: plan one scenario.

    python -m planner.plan SCENARIO.json [--config planner.toml] [--plot out.png]

Prints {"status": ..., "trajectory": [{"t", "x", "y", "heading", "speed"}, ...],
"solve_time_ms": ..., "iterations": ..., "relaxed": [...], "decisions": {id: ...},
"collisions": [...]} on stdout. Invalid input: a one-line
message on stderr, nothing on stdout, exit code 2.
"""

from __future__ import annotations

import sys
import types
from collections.abc import Sequence
from typing import Any

from planner.cli import (
    ArgumentParser,
    DefaultsHelpFormatter,
    check_output_path,
    fail,
    load_config,
    load_scenario,
    print_json,
)
from planner.config import PlannerConfig
from planner.planner import PlanResult, plan
from planner.scenario import Scenario


def result_to_dict(result: PlanResult) -> dict[str, Any]:
    """The JSON document printed by the CLI."""
    tr = result.trajectory
    points = [
        {
            "t": round(float(tr.t[k]), 6),
            "x": float(tr.x[k]),
            "y": float(tr.y[k]),
            "heading": float(tr.heading[k]),
            "speed": float(tr.speed[k]),
        }
        for k in range(tr.t.size)
    ]
    return {
        "status": result.status.value,
        "trajectory": points,
        "solve_time_ms": result.solve_time_s * 1e3,
        "iterations": result.iterations,
        "relaxed": list(result.relaxed),
        "decisions": {d.object_id: d.decision.value for d in result.decisions},
        "collisions": list(result.collisions),
    }


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    parser = ArgumentParser(
        prog="python -m planner.plan",
        description="Plan the ego's 5 s trajectory for a scenario (JSON) and print it as JSON.",
        formatter_class=DefaultsHelpFormatter,
    )
    parser.add_argument("scenario", help="scenario JSON file")
    parser.add_argument("--config", help="planner TOML overriding the defaults")
    parser.add_argument("--plot", metavar="PNG", help="also draw the plan to this PNG")
    args = parser.parse_args(argv)
    if args.plot:
        check_output_path(args.plot, "--plot", plot_formats())
    scenario = load_scenario(args.scenario)
    config = load_config(args.config)
    result = plan(scenario, config)
    if args.plot:
        from planner.plot import plot_plan

        try:
            plot_plan(scenario, result, args.plot)
        except OSError as e:
            fail(f"--plot: cannot write {args.plot}: {e.strerror}")
    return print_json(result_to_dict(result))


def plot_formats() -> frozenset[str]:
    """The file suffixes --plot accepts: matplotlib's image formats (".png", ".pdf", ...)."""
    from matplotlib.backend_bases import FigureCanvasBase

    return frozenset("." + name for name in FigureCanvasBase.get_supported_filetypes())


class _CallableModule(types.ModuleType):
    """`planner.plan` names both the planner function and this command-line module: importing
    the module rebinds the package attribute to it. Calling the module calls the function, so
    `from planner import plan; plan(scenario)` works whichever was bound last."""

    def __call__(self, scenario: Scenario, config: PlannerConfig | None = None) -> PlanResult:
        return plan(scenario, config)


sys.modules[__name__].__class__ = _CallableModule

if __name__ == "__main__":
    sys.exit(main())
