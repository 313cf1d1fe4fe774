"""`make demo`: the whole pipeline at a small size, everything under one folder.

    python -m model.demo [--out artifacts] [--scenarios 300] [--seed 0] [--workers K]
        [--map town01] [--junction 278]

1. generates a causal dataset (SUMO traffic, counterfactual labels): OUT/dataset;
2. trains the paper's and our extended features on the same split: OUT/models/{paper,extended}
   (the extended model's trees compiled for this CPU);
3. evaluates both on the held-out scenarios: OUT/evaluation.json and
   OUT/predictions/{paper,extended}.parquet;
4. plans the examples (planner.demo): OUT/plans;
5. draws the relevance heatmaps of the paper's Fig. 5 and 6 ego states at the junction
   (model.paper_scenes): OUT/heatmaps;
6. drives the ego in closed loop through SUMO traffic at the same junction, 2 episodes of
   10 s each with all objects and with those the paper-feature model or a distance keeps
   (counterfactual.closed_loop.tiny_run): OUT/closed_loop/report.md.

--map names the map (default CARLA's Town01, `maps/town01`; `--map town01_t` the built-in
T-junction) and --junction the junction every ego approaches (default: 278 on town01, the
paper's T; on another map drawn per scenario).

Re-running with the same arguments resumes the dataset (generated anew when another version
of the planner or labeller made it) and redoes the rest. Prints where everything is; a
dataset folder of other arguments is one line `error: ...` and exit code 2.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from model.config import FeatureSet
from model.inference import RelevanceModel
from model.paper_scenes import PAPER_JUNCTION, PAPER_MAP, SceneError, default_junction
from model.pipeline import draw_heatmaps, generate_step, step, train_and_evaluate

REPO_ROOT = Path(__file__).resolve().parents[2]
MAP = PAPER_MAP


def run_demo(
    out: Path,
    scenarios: int,
    seed: int,
    workers: int,
    map_name: str = MAP,
    junction: str | None = PAPER_JUNCTION,
) -> dict[str, Any]:
    """Runs the pipeline (module doc) on `map_name` (egos at `junction` when given); returns a
    summary of what was written where."""
    from planner.demo import run_examples

    out.mkdir(parents=True, exist_ok=True)
    summary: dict[str, Any] = {}

    at = f" at junction {junction}" if junction else ""
    t0 = step(f"1. causal dataset: {scenarios} scenarios on {map_name}{at}")
    dataset = out / "dataset"
    counts = generate_step(dataset, map_name, scenarios, seed, workers, junction)["counts"]
    seconds = time.perf_counter() - t0
    print(f"{counts['rows']} objects in {counts['labelled']} scenarios, {seconds:.0f} s")
    summary["dataset"] = str(dataset)

    evaluation: dict[str, Any] = {}
    models: dict[FeatureSet, RelevanceModel] = {}
    for kind in (FeatureSet.PAPER, FeatureSet.EXTENDED):
        t0 = step(f"2. train and evaluate: {kind.value} features")
        # the extended model's trees compiled for this CPU (a quick compile for the demo)
        result = train_and_evaluate(dataset, out, kind, seed, kind is FeatureSet.EXTENDED)
        evaluation[kind.value] = result.summary()
        models[kind] = result.model
        print(f"{time.perf_counter() - t0:.0f} s")
        summary[f"model_{kind.value}"] = str(result.model_dir)
    (out / "evaluation.json").write_text(json.dumps(evaluation, indent=1) + "\n")
    summary["evaluation"] = str(out / "evaluation.json")
    summary["predictions"] = str(out / "predictions")

    step("3. plan the examples")
    run_examples(REPO_ROOT / "examples", out)
    summary["plans"] = str(out / "plans")

    step("4. relevance heatmaps (the paper's Fig. 5 and 6)")
    folder = out / "heatmaps"
    try:
        draw_heatmaps(models[FeatureSet.EXTENDED], folder, map_name, junction)
        summary["heatmaps"] = str(folder)
    except SceneError as e:  # a junction the figures cannot be placed at (not a T)
        print(f"skipped: {e}")

    from counterfactual.closed_loop import tiny_run

    step("5. closed loop: 2 episodes, all objects against the filtered ones")
    folder = out / "closed_loop"
    tiny_run(folder, str(summary["model_paper"]), place=(map_name, junction))
    summary["closed_loop"] = str(folder / "report.md")
    return summary


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    from counterfactual import ConfigError, DatasetError, EgoConfig
    from counterfactual.sampling import ego_junctions
    from model.data import DataError
    from model.inference import ModelError
    from planner.cli import DefaultsHelpFormatter, fail
    from planner.lanemap import MapError, load_map

    parser = argparse.ArgumentParser(
        prog="python -m model.demo",
        description=__doc__,
        formatter_class=DefaultsHelpFormatter,
    )
    parser.add_argument("--out", default=REPO_ROOT / "artifacts", type=Path, help="folder")
    parser.add_argument("--scenarios", type=int, default=300, help="dataset size [scenarios]")
    parser.add_argument("--seed", type=int, default=0, help="seed of every random choice")
    parser.add_argument(
        "--workers", type=int, default=os.cpu_count() or 1, help="processes (default: the CPUs)"
    )
    parser.add_argument("--map", default=MAP, help="map name or .net.xml")
    parser.add_argument(
        "--junction",
        metavar="ID",
        help=f"junction every ego approaches (default: {PAPER_JUNCTION} on {MAP}, the paper's"
        " T; on another map one drawn per scenario)",
    )
    args = parser.parse_args(argv)
    args.junction = default_junction(args.map, args.junction)
    if args.scenarios < 10:
        fail(f"--scenarios must be >= 10, got {args.scenarios}")
    if args.workers < 1:
        fail(f"--workers must be >= 1, got {args.workers}")
    if args.out.exists() and not args.out.is_dir():
        fail(f"--out {args.out} is not a directory")
    try:
        ego_junctions(load_map(args.map), args.map, EgoConfig(junction=args.junction))
    except (MapError, ConfigError) as e:
        fail(str(e))
    start = time.perf_counter()
    try:
        summary = run_demo(
            args.out, args.scenarios, args.seed, args.workers, args.map, args.junction
        )
    except (DatasetError, ConfigError, DataError, ModelError) as e:
        fail(str(e))
    print(f"\n== done in {time.perf_counter() - start:.0f} s; everything is under {args.out}:")
    for key, value in summary.items():
        print(f"  {key:18s} {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
