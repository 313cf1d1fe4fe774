"""Command line and API: train the relevance regressor.

    python -m model.train --data DIR|FILE.csv --out MODEL_DIR [--features paper|extended]
        [--search N] [--seed S] [--no-compile]

LightGBM regression on `relevance` (add-one ADE [m]). Protocol: the scenarios are split 80/20
(grouped: no scenario on both sides); 10% of the training scenarios are held apart for the
early stopping (RMSE, 50 rounds) and, with --search N, for the N trials of Bayesian search
(optuna's TPE, a progress bar on stderr with the best validation RMSE so far when stderr is a
terminal); the test scenarios are only used for the final metrics. The paper's configuration
is the default (75 leaves, learning rate 0.05, max depth 19, lambda_l2 1.7).

Writes MODEL_DIR/model.txt (LightGBM text), metadata.json, probe.npz, split.json (the test
scenario ids), metrics.json (test metrics, by side and by ego speed) and, unless --no-compile,
the trees compiled for this CPU. Prints metrics.json's headline numbers as one JSON line
(null for a metric that is undefined, e.g. R^2 of constant test labels). Invalid input (labels
NaN, infinite or all equal; --out a file, or in a folder that cannot be written: checked before
any work): one line `error: ...` on stderr, nothing on stdout, exit code 2.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import importlib.metadata
import json
import os
import platform
import sys
import time
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from counterfactual.arguments import OneLineParser
from counterfactual.files import PathError, check_output_dir, one_line
from model.config import FeatureSet, LightGBMConfig, TrainConfig
from model.data import DataError, LabelledData, check_labels, grouped_split, load_data
from model.files import json_safe
from model.inference import (
    FORMAT_VERSION,
    METADATA_FILE,
    METRICS_FILE,
    MODEL_FILE,
    PROBE_FILE,
    ModelError,
    compile_model,
    reported_relevance,
    sha256_of,
)
from model.metrics import evaluate_predictions

SPLIT_FILE = "split.json"
_PROBE_ROWS = 64


@dataclass(frozen=True)
class TrainResult:
    """A trained model.

    Attributes:
        booster: The LightGBM booster (best iteration).
        lightgbm: The configuration it was trained with (after any search).
        best_iteration: Trees kept.
        train_scenarios: (S_train,) scenario ids used for fitting and early stopping.
        test_scenarios: (S_test,) held-out scenario ids.
        metrics: Test metrics (evaluate_predictions).
        search: The search's trials (params and validation RMSE), empty without search.
        seconds: Wall time of the fit (search included) [s].
    """

    booster: Any
    lightgbm: LightGBMConfig
    best_iteration: int
    train_scenarios: np.ndarray
    test_scenarios: np.ndarray
    metrics: dict[str, Any]
    search: tuple[dict[str, Any], ...]
    seconds: float


def fit_booster(
    data: LabelledData,
    fit: np.ndarray,
    valid: np.ndarray,
    cfg: LightGBMConfig,
    seed: int,
) -> tuple[Any, float]:
    """Fits LightGBM on the `fit` rows with early stopping on the `valid` rows.

    Returns:
        (booster at its best iteration, validation RMSE [m]).
    """
    import lightgbm as lgb

    params = cfg.params(seed)
    train_set = lgb.Dataset(
        data.features[fit], data.relevance[fit], feature_name=list(data.names), free_raw_data=True
    )
    valid_set = lgb.Dataset(data.features[valid], data.relevance[valid], reference=train_set)
    booster = lgb.train(
        params,
        train_set,
        num_boost_round=cfg.max_rounds,
        valid_sets=[valid_set],
        valid_names=["valid"],
        callbacks=[lgb.early_stopping(cfg.early_stopping_rounds, verbose=False)],
    )
    rmse = float(booster.best_score["valid"]["rmse"])
    return booster, rmse


def search_config(
    data: LabelledData,
    fit: np.ndarray,
    valid: np.ndarray,
    base: LightGBMConfig,
    trials: int,
    seed: int,
    progress: bool | None = False,
) -> tuple[LightGBMConfig, tuple[dict[str, Any], ...]]:
    """Bayesian search (optuna TPE, seeded) over the tree shape and regularisation; each trial
    is scored by its early-stopped validation RMSE. The paper's configuration is trial 0.

    Args:
        progress: A tqdm bar on stderr (trials done, the best validation RMSE [m] so far);
            None: only when stderr is a terminal outside CI.

    Returns:
        (the best configuration, every trial's params and RMSE).
    """
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)

    def objective(trial: optuna.Trial) -> float:
        cfg = replace(
            base,
            num_leaves=trial.suggest_int("num_leaves", 15, 255, log=True),
            learning_rate=trial.suggest_float("learning_rate", 0.02, 0.2, log=True),
            max_depth=trial.suggest_int("max_depth", 4, 20),
            lambda_l2=trial.suggest_float("lambda_l2", 1e-3, 10.0, log=True),
            min_data_in_leaf=trial.suggest_int("min_data_in_leaf", 5, 200, log=True),
            feature_fraction=trial.suggest_float("feature_fraction", 0.5, 1.0),
        )
        _, rmse = fit_booster(data, fit, valid, cfg, seed)
        return rmse

    sampler = optuna.samplers.TPESampler(seed=seed)
    study = optuna.create_study(direction="minimize", sampler=sampler)
    study.enqueue_trial(
        {
            "num_leaves": base.num_leaves,
            "learning_rate": base.learning_rate,
            "max_depth": base.max_depth,
            "lambda_l2": base.lambda_l2,
            "min_data_in_leaf": base.min_data_in_leaf,
            "feature_fraction": base.feature_fraction,
        }
    )
    with _search_bar(trials, progress) as update:
        study.optimize(objective, n_trials=trials, callbacks=[update])
    best = replace(base, **study.best_params)
    history = tuple({"params": t.params, "valid_rmse": t.value} for t in study.trials)
    return best, history


@contextlib.contextmanager
def _search_bar(trials: int, enabled: bool | None) -> Iterator[Callable[[Any, Any], None]]:
    """An optuna callback that advances a tqdm bar and shows the best RMSE so far."""
    if enabled is None:
        enabled = sys.stderr.isatty() and not os.environ.get("CI")
    if not enabled:
        yield lambda study, trial: None
        return
    from tqdm import tqdm

    with tqdm(total=trials, desc="search", unit="trial", file=sys.stderr) as bar:

        def update(study: Any, trial: Any) -> None:
            bar.update(1)
            bar.set_postfix_str(f"best valid RMSE {study.best_value:.4f} m")

        yield update


def train_model(
    data: LabelledData, config: TrainConfig, progress: bool | None = False
) -> TrainResult:
    """The whole protocol (module doc) on labelled data.

    Args:
        data: The labelled rows.
        config: The protocol's settings.
        progress: The search's progress bar (search_config).

    Raises:
        DataError: fewer than 3 scenarios (the split needs test, validation and fit parts),
            labels that are NaN or infinite, or all equal.
    """
    start = time.perf_counter()
    if len(np.unique(data.scenario_id)) < 3:
        raise DataError("training needs rows of at least 3 scenarios")
    check_labels(data.relevance, "the training data", learnable=True)
    train, test = grouped_split(data.scenario_id, config.test_fraction, config.seed)
    inner_fit, inner_valid = grouped_split(
        data.scenario_id[train], config.validation_fraction, config.seed + 1
    )
    fit = np.zeros(len(data), dtype=bool)
    valid = np.zeros(len(data), dtype=bool)
    fit[np.flatnonzero(train)[inner_fit]] = True
    valid[np.flatnonzero(train)[inner_valid]] = True
    lgb_cfg = config.lightgbm
    history: tuple[dict[str, Any], ...] = ()
    if config.search_trials > 0:
        lgb_cfg, history = search_config(
            data, fit, valid, lgb_cfg, config.search_trials, config.seed, progress
        )
    booster, _ = fit_booster(data, fit, valid, lgb_cfg, config.seed)
    best = int(booster.best_iteration) or booster.current_iteration()
    raw = booster.predict(data.features[test], num_iteration=best)
    predicted = reported_relevance(raw, data.features[test], data.names, config.relevant_threshold)
    metrics = evaluate_predictions(
        data.relevance[test],
        predicted,
        config.relevant_threshold,
        ego_side=data.ego_side[test],
        obj_side=data.obj_side[test],
        ego_speed=data.ego_speed[test],
    )
    return TrainResult(
        booster=booster,
        lightgbm=lgb_cfg,
        best_iteration=best,
        train_scenarios=np.unique(data.scenario_id[train]),
        test_scenarios=np.unique(data.scenario_id[test]),
        metrics=metrics,
        search=history,
        seconds=time.perf_counter() - start,
    )


def package_versions() -> dict[str, str | None]:
    """Versions of the packages a model depends on (None: not installed)."""
    out: dict[str, str | None] = {"python": platform.python_version()}
    for name in ("relevance", "numpy", "lightgbm", "pyarrow", "optuna", "lleaves", "llvmlite"):
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = None
    return out


def save_model(
    out: str | Path,
    data: LabelledData,
    config: TrainConfig,
    result: TrainResult,
    data_path: str | Path,
) -> dict[str, Any]:
    """Writes a model directory (module doc); returns the metrics written."""
    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    model_path = folder / MODEL_FILE
    result.booster.save_model(str(model_path), num_iteration=result.best_iteration)
    test_rows = np.isin(data.scenario_id, result.test_scenarios)
    probe = data.features[test_rows][:_PROBE_ROWS]
    if not len(probe):
        probe = data.features[:_PROBE_ROWS]
    probe_pred = result.booster.predict(probe, num_iteration=result.best_iteration)
    np.savez(folder / PROBE_FILE, features=probe, predictions=probe_pred)
    metadata = {
        "format": FORMAT_VERSION,
        "feature_set": config.feature_set.value,
        "feature_names": list(data.names),
        "feature_config": dataclasses.asdict(config.features),
        "relevant_threshold": config.relevant_threshold,
        "model_sha256": sha256_of(model_path),
        "num_trees": result.best_iteration,
        "lightgbm": dataclasses.asdict(result.lightgbm),
        "train": {
            "seed": config.seed,
            "test_fraction": config.test_fraction,
            "validation_fraction": config.validation_fraction,
            "search_trials": config.search_trials,
            "seconds": result.seconds,
        },
        "dataset": {
            "path": str(Path(data_path).resolve()),
            "source": data.source,
            "rows": len(data),
            "scenarios": len(np.unique(data.scenario_id)),
            "manifest": data.manifest,
        },
        "versions": package_versions(),
    }
    (folder / METADATA_FILE).write_text(json.dumps(metadata, indent=1) + "\n")
    split = {
        "test_scenarios": result.test_scenarios.tolist(),
        "train_scenarios": result.train_scenarios.tolist(),
    }
    (folder / SPLIT_FILE).write_text(json.dumps(split) + "\n")
    metrics = {
        "split": "test",
        "feature_set": config.feature_set.value,
        "num_trees": result.best_iteration,
        "train_rows": int((~test_rows).sum()),
        "train_seconds": result.seconds,
        **result.metrics,
    }
    if result.search:
        metrics["search"] = list(result.search)
    (folder / METRICS_FILE).write_text(json.dumps(metrics, indent=1) + "\n")
    return metrics


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    from planner.cli import DefaultsHelpFormatter, fail

    parser = OneLineParser(
        prog="python -m model.train",
        description="Train the LightGBM relevance regressor.",
        formatter_class=DefaultsHelpFormatter,
    )
    parser.add_argument("--data", required=True, help="dataset directory or authors' CSV")
    parser.add_argument("--out", required=True, help="model directory to write")
    parser.add_argument(
        "--features",
        choices=[f.value for f in FeatureSet],
        default=FeatureSet.PAPER.value,
        help="paper: the paper's 12 columns; extended: ours added (docs/model.md)",
    )
    parser.add_argument(
        "--search",
        type=int,
        default=0,
        help="trials of Bayesian search (0: the paper's configuration)",
    )
    parser.add_argument("--seed", type=int, default=0, help="seed of split, LightGBM, search")
    parser.add_argument(
        "--max-trees",
        type=int,
        default=LightGBMConfig.max_rounds,
        help="tree count cap (early stopping may keep fewer)",
    )
    parser.add_argument(
        "--compile",
        action=argparse.BooleanOptionalAction,
        default=True,
        help="compile the trees for this CPU with lleaves (fast inference)",
    )
    args = parser.parse_args(argv)
    if args.search < 0:
        fail(f"--search must be >= 0, got {args.search}")
    if args.seed < 0:
        fail(f"--seed must be >= 0, got {args.seed}")
    if args.max_trees < 1:
        fail(f"--max-trees must be >= 1, got {args.max_trees}")
    config = TrainConfig(
        feature_set=FeatureSet(args.features),
        lightgbm=LightGBMConfig(max_rounds=args.max_trees),
        seed=args.seed,
        search_trials=args.search,
    )
    try:
        check_output_dir(args.out)
        data = load_data(args.data, config.feature_set, config.features)
        result = train_model(data, config, progress=None)
        metrics = save_model(args.out, data, config, result, args.data)
    except (DataError, PathError) as e:
        fail(one_line(e))
    except OSError as e:
        fail(f"{args.out}: cannot write the model: {e.strerror or one_line(e)}")
    if args.compile:
        try:
            compile_model(args.out)
        except ModelError as e:
            sys.stderr.write(f"warning: not compiled: {one_line(e)}\n")
    headline = {k: metrics[k] for k in ("rmse", "r2", "mae", "n", "f1_relevant", "num_trees")}
    json.dump(json_safe({"out": str(args.out), **headline}), sys.stdout, allow_nan=False)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
