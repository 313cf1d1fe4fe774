"""`make demo`: the whole pipeline at a small size, everything under one folder.

    python -m model.demo [--out artifacts] [--scenarios 300] [--seed 0] [--workers K]

1. generates a causal dataset (SUMO traffic, counterfactual labels): OUT/dataset;
2. trains the paper's and our extended features on the same split: OUT/models/{paper,extended}
   (the extended model's trees compiled for this CPU);
3. evaluates both on the held-out scenarios: OUT/evaluation.json and
   OUT/predictions/{paper,extended}.parquet;
4. plans the examples (planner.demo): OUT/plans;
5. draws the relevance heatmaps of the paper's Fig. 5 and 6 ego states: OUT/heatmaps.

Re-running with the same arguments resumes the dataset and redoes the rest. Prints where
everything is.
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

from model.config import FeatureSet, TrainConfig
from model.data import load_data
from model.evaluate import evaluate, test_mask, write_predictions
from model.heatmap import HeatmapBuilder, draw_paper_figures
from model.inference import ModelError, RelevanceModel, compile_model
from model.train import save_model, train_model

REPO_ROOT = Path(__file__).resolve().parents[2]
MAP = "town01_t"


def _step(name: str) -> float:
    print(f"\n== {name}", flush=True)
    return time.perf_counter()


def run_demo(out: Path, scenarios: int, seed: int, workers: int) -> dict[str, Any]:
    """Runs the pipeline (module doc); returns a summary of what was written where."""
    from counterfactual import GenerateConfig
    from counterfactual.dataset import generate_dataset
    from planner.demo import run_examples

    out.mkdir(parents=True, exist_ok=True)
    summary: dict[str, Any] = {}

    t0 = _step(f"1. causal dataset: {scenarios} scenarios on {MAP}")
    dataset = out / "dataset"
    manifest = generate_dataset(
        GenerateConfig(map=MAP, scenarios=scenarios, seed=seed), dataset, workers=workers
    )
    counts = manifest["counts"]
    seconds = time.perf_counter() - t0
    print(f"{counts['rows']} objects in {counts['labelled']} scenarios, {seconds:.0f} s")
    summary["dataset"] = str(dataset)

    evaluation: dict[str, Any] = {}
    for kind in (FeatureSet.PAPER, FeatureSet.EXTENDED):
        t0 = _step(f"2. train and evaluate: {kind.value} features")
        config = TrainConfig(feature_set=kind, seed=seed)
        data = load_data(dataset, kind, config.features)
        result = train_model(data, config)
        model_dir = out / "models" / kind.value
        save_model(model_dir, data, config, result, dataset)
        if kind is FeatureSet.EXTENDED:
            try:
                compile_model(model_dir, inline=False)  # a quick compile for the demo
            except ModelError as e:
                print(f"warning: not compiled: {e}")
        model = RelevanceModel.load(model_dir)
        test = data.subset(test_mask(model_dir, data))
        metrics, predicted = evaluate(model, test)
        write_predictions(out / "predictions" / f"{kind.value}.parquet", test, predicted)
        keys = ("rmse", "r2", "mae", "n", "f1_relevant")
        evaluation[kind.value] = {k: metrics[k] for k in keys} | {
            "num_trees": result.best_iteration,
            "by_ego_side": metrics.get("by_ego_side"),
            "by_ego_speed": metrics.get("by_ego_speed"),
        }
        print(
            json.dumps({k: metrics[k] for k in keys}),
            f"{result.best_iteration} trees, {time.perf_counter() - t0:.0f} s",
        )
        summary[f"model_{kind.value}"] = str(model_dir)
    (out / "evaluation.json").write_text(json.dumps(evaluation, indent=1) + "\n")
    summary["evaluation"] = str(out / "evaluation.json")
    summary["predictions"] = str(out / "predictions")

    _step("3. plan the examples")
    run_examples(REPO_ROOT / "examples", out)
    summary["plans"] = str(out / "plans")

    _step("4. relevance heatmaps (the paper's Fig. 5 and 6)")
    model = RelevanceModel.load(out / "models" / FeatureSet.EXTENDED.value)
    folder = out / "heatmaps"
    for name, r in draw_paper_figures(HeatmapBuilder(model), folder, MAP).items():
        print(
            f"{name:34s} max {r['max_m']:5.2f} m  cold {r['cold_ms']:6.1f} ms"
            f"  warm {r['warm_ms']:5.1f} ms"
        )
    summary["heatmaps"] = str(folder)
    return summary


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    from planner.cli import fail

    parser = argparse.ArgumentParser(prog="python -m model.demo", description=__doc__)
    parser.add_argument("--out", default=str(REPO_ROOT / "artifacts"), type=Path)
    parser.add_argument("--scenarios", type=int, default=300, help="dataset size")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    args = parser.parse_args(argv)
    if args.scenarios < 10:
        fail(f"--scenarios must be >= 10, got {args.scenarios}")
    if args.workers < 1:
        fail(f"--workers must be >= 1, got {args.workers}")
    start = time.perf_counter()
    summary = run_demo(args.out, args.scenarios, args.seed, args.workers)
    print(f"\n== done in {time.perf_counter() - start:.0f} s; everything is under {args.out}:")
    for key, value in summary.items():
        print(f"  {key:18s} {value}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
