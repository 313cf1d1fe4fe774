"""`make demo`: plan every scenario in examples/ and write JSON results and plots.

python -m planner.demo [--examples examples] [--out artifacts]
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path

from planner.cli import DefaultsHelpFormatter, fail
from planner.plan import result_to_dict
from planner.planner import plan
from planner.plot import plot_plan
from planner.scenario import Scenario, ScenarioError

REPO_ROOT = Path(__file__).resolve().parents[2]


def run_examples(examples: Path, out: Path) -> list[Path]:
    """Plans each examples/*.json; writes out/plans/NAME.json and NAME.png; returns the PNGs."""
    files = sorted(examples.glob("*.json"))
    if not files:
        fail(f"no scenarios in {examples}")
    target = out / "plans"
    target.mkdir(parents=True, exist_ok=True)
    pngs = []
    for f in files:
        try:
            scenario = Scenario.load(f)
        except ScenarioError as e:
            fail(f"{f}: {e}")
        result = plan(scenario)
        (target / f"{f.stem}.json").write_text(json.dumps(result_to_dict(result), indent=1))
        png = target / f"{f.stem}.png"
        plot_plan(scenario, result, png, title=f"{f.stem}: {result.status.value}")
        tr = result.trajectory
        print(
            f"{f.stem:28s} {result.status.value:8s} v {tr.speed[0]:5.2f} -> {tr.speed[-1]:5.2f} m/s"
            f"  travelled {tr.s[-1] - tr.s[0] + tr.speed[0] * 0.1:6.1f} m"
            f"  {result.plan_time_s * 1e3:6.2f} ms"
        )
        pngs.append(png)
    return pngs


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point."""
    parser = argparse.ArgumentParser(
        prog="python -m planner.demo", description=__doc__, formatter_class=DefaultsHelpFormatter
    )
    parser.add_argument(
        "--examples", default=REPO_ROOT / "examples", type=Path, help="scenario JSON folder"
    )
    parser.add_argument("--out", default=REPO_ROOT / "artifacts", type=Path, help="folder")
    args = parser.parse_args(argv)
    pngs = run_examples(args.examples, args.out)
    print(f"\nwrote {len(pngs)} plans and plots under {args.out / 'plans'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
