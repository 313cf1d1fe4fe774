"""The steps `make demo` (model.demo) and `make reproduce` (model.reproduce) share: generate
(or resume) a causal dataset, train and evaluate one feature set on the held-out scenarios,
draw the paper's Fig. 5 and 6 heatmaps.

Each step prints what it did, in lines a log keeps (no terminal needed).
"""

from __future__ import annotations

import json
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from model.config import FeatureSet, LightGBMConfig, TrainConfig
from model.data import LabelledData, load_data
from model.evaluate import evaluate, test_mask, write_predictions
from model.heatmap import HeatmapBuilder, draw_paper_figures
from model.inference import ModelError, RelevanceModel, compile_model
from model.train import save_model, train_model

PROGRESS_INTERVAL_S = 15.0  # [s] between two progress lines of the dataset generation


def step(name: str) -> float:
    """Prints a step's heading; returns its start time (time.perf_counter) [s]."""
    print(f"\n== {name}", flush=True)
    return time.perf_counter()


@contextmanager
def progress_lines(
    root: Path, units: dict[int, int], interval_s: float = PROGRESS_INTERVAL_S
) -> Iterator[None]:
    """Prints `generate: k/n scenarios ...` every interval_s seconds while the block runs,
    from the shards written so far, when stderr is not a terminal (on a terminal the
    generator's own progress bar shows it).

    Args:
        root: The dataset directory.
        units: {work unit index: its number of scenarios}, all units of the dataset.
        interval_s: Seconds between two lines; a line only when something changed.
    """
    from counterfactual.shards import existing_units

    if sys.stderr.isatty():
        yield
        return
    total = sum(units.values())
    start = time.perf_counter()
    initial = sum(units.get(u, 0) for u in existing_units(root))
    stop = threading.Event()

    def report() -> None:
        last = initial
        while not stop.wait(interval_s):
            done = sum(units.get(u, 0) for u in existing_units(root))
            if done == last:
                continue
            last = done
            elapsed = time.perf_counter() - start
            rate = (done - initial) / elapsed
            eta = (total - done) / rate if rate > 0 else float("nan")
            print(
                f"generate: {done}/{total} scenarios ({100.0 * done / total:.0f}%),"
                f" {elapsed:.0f} s, {rate:.1f} scenarios/s, ETA {eta / 60.0:.1f} min",
                flush=True,
            )

    thread = threading.Thread(target=report, name="progress-lines", daemon=True)
    thread.start()
    try:
        yield
    finally:
        stop.set()
        thread.join()


def generate_step(
    out: Path,
    map_name: str,
    scenarios: int,
    seed: int,
    workers: int,
    junction: str | None = None,
) -> dict[str, Any]:
    """Generates, or resumes, the causal dataset in `out` (the dataset's default traffic,
    ego sampling and labeller: counterfactual.config; egos at `junction` when given, else at a
    junction drawn per scenario). `out` is the pipeline's own folder: a dataset there that other
    planner or labeller code labelled is deleted and generated anew (its labels are not this
    code's). Returns its manifest."""
    from counterfactual import EgoConfig, GenerateConfig
    from counterfactual.dataset import generate_dataset, work_units
    from counterfactual.shards import StaleDatasetError, remove_dataset

    config = GenerateConfig(
        map=map_name, scenarios=scenarios, seed=seed, ego=EgoConfig(junction=junction)
    )
    units = {u.index: u.scenarios for u in work_units(config)}
    try:
        with progress_lines(out, units):
            return generate_dataset(config, out, workers=workers)
    except StaleDatasetError:
        remove_dataset(out)
        print(f"{out}: labelled by other planner or labeller code; generating it anew", flush=True)
    with progress_lines(out, units):
        return generate_dataset(config, out, workers=workers)


@dataclass(frozen=True)
class Evaluated:
    """One feature set trained on a dataset and evaluated on its held-out scenarios.

    Attributes:
        kind: The feature set.
        model_dir: The model directory (model.train's files).
        model: The loaded model (compiled trees when they were made).
        test: The N held-out rows.
        predicted: (N,) predictions [m] of the test rows.
        metrics: evaluate_predictions of the test rows (with breakdowns).
        num_trees: Trees kept by early stopping.
        test_scenarios: (S,) held-out scenario ids.
        train_s: Wall time of the fit [s].
        compile_s: Wall time of compiling the trees [s] (0 when not compiled).
    """

    kind: FeatureSet
    model_dir: Path
    model: RelevanceModel
    test: LabelledData
    predicted: np.ndarray
    metrics: dict[str, Any]
    num_trees: int
    test_scenarios: np.ndarray
    train_s: float
    compile_s: float

    def summary(self) -> dict[str, Any]:
        """The headline metrics, the tree count and the breakdowns by ego side and speed."""
        keys = ("rmse", "r2", "mae", "n", "f1_relevant")
        return {k: self.metrics[k] for k in keys} | {
            "num_trees": self.num_trees,
            "by_ego_side": self.metrics.get("by_ego_side"),
            "by_ego_speed": self.metrics.get("by_ego_speed"),
        }


def train_and_evaluate(
    dataset: Path,
    out: Path,
    kind: FeatureSet,
    seed: int,
    compile_trees: bool,
    threads: int = LightGBMConfig.num_threads,
) -> Evaluated:
    """Trains one feature set with the paper's protocol (model.train), evaluates it on the
    held-out scenarios and writes OUT/models/KIND and OUT/predictions/KIND.parquet.

    Args:
        dataset: The causal dataset directory.
        out: The output folder.
        kind: The feature set.
        seed: Seed of the split and of LightGBM: the same seed splits every feature set of one
            dataset the same way.
        compile_trees: Compile the trees for this CPU (lleaves, without inlining: a quick
            compile); a failure leaves LightGBM's predictor and prints a warning.
        threads: LightGBM threads of the fit (LightGBMConfig's default: one).
    """
    config = TrainConfig(feature_set=kind, seed=seed, lightgbm=LightGBMConfig(num_threads=threads))
    data = load_data(dataset, kind, config.features)
    result = train_model(data, config)
    model_dir = out / "models" / kind.value
    save_model(model_dir, data, config, result, dataset)
    compile_s = 0.0
    if compile_trees:
        t0 = time.perf_counter()
        try:
            compile_model(model_dir, inline=False)
        except ModelError as e:
            print(f"warning: not compiled: {e}")
        compile_s = time.perf_counter() - t0
    model = RelevanceModel.load(model_dir)
    test = data.subset(test_mask(model_dir, data))
    metrics, predicted = evaluate(model, test)
    write_predictions(out / "predictions" / f"{kind.value}.parquet", test, predicted)
    evaluated = Evaluated(
        kind=kind,
        model_dir=model_dir,
        model=model,
        test=test,
        predicted=predicted,
        metrics=metrics,
        num_trees=result.best_iteration,
        test_scenarios=result.test_scenarios,
        train_s=result.seconds,
        compile_s=compile_s,
    )
    keys = ("rmse", "r2", "mae", "n", "f1_relevant")
    print(json.dumps({k: metrics[k] for k in keys}), f"{result.best_iteration} trees", flush=True)
    return evaluated


def draw_heatmaps(
    model: RelevanceModel, folder: Path, map_name: str, junction: str | None = None
) -> dict[str, Any]:
    """The paper's Fig. 5 and 6 heatmaps at the junction (model.heatmap.draw_paper_figures) in
    `folder`; prints and returns {name: {"max_m", "cold_ms", "warm_ms"}}."""
    report = draw_paper_figures(HeatmapBuilder(model), folder, map_name, junction)
    for name, r in report.items():
        print(
            f"{name:34s} max {r['max_m']:5.2f} m  cold {r['cold_ms']:6.1f} ms"
            f"  warm {r['warm_ms']:5.1f} ms"
        )
    return report
