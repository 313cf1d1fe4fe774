"""Command line: evaluate a trained model on a dataset.

    python -m model.evaluate --model MODEL_DIR --data DIR|FILE.csv
        [--predictions OUT.parquet] [--split all|test] [--details]

Prints one JSON line: {"rmse", "r2", "mae", "n", "f1_relevant"} (relevant: label ADE > 0, as
in the paper; prediction above the model's relevant threshold), the ranking metrics
{"ap_relevant", "recall_at_1", "recall_at_3"} (model.ranking: label > 0.1 m) and "baselines",
the same ranking metrics of trivial predictors on the same rows (always zero, nearest to the
ego first, nearest to the junction first, the remove-one labels; those the data holds), with
the regression errors of those that predict metres. Undefined metrics are null. --split test
keeps only the model's held-out test scenarios (MODEL_DIR/split.json: use it on the training
dataset); --details adds the errors by side of the junction and by ego speed. --predictions
writes one row per object: scenario_id, object_id, relevance, predicted. A metric that is
undefined (R^2 of constant labels) is null. Invalid input (a damaged model directory, labels
that are NaN or infinite, --predictions a directory or in a folder that cannot be written:
checked before any work): one line `error: ...` on stderr, nothing on stdout, exit code 2.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from counterfactual.arguments import OneLineParser
from counterfactual.files import PathError, check_output_file, one_line
from model.data import DataError, LabelledData, check_labels, load_data
from model.files import json_safe
from model.inference import ModelError, RelevanceModel
from model.metrics import evaluate_predictions, regression_metrics
from model.ranking import baseline_scores, finite_or_none, ranking_metrics
from model.train import SPLIT_FILE

HEADLINE_RANKING = ("ap_relevant", "recall_at_1", "recall_at_3")


def evaluate(model: RelevanceModel, data: LabelledData) -> tuple[dict[str, Any], np.ndarray]:
    """Metrics (evaluate_predictions, with breakdowns) and the (N,) predictions [m]."""
    if data.names != model.feature_names:
        raise DataError("the data's features are not the model's")
    check_labels(data.relevance, "the data")
    predicted = model.predict_features(data.features)
    metrics = evaluate_predictions(
        data.relevance,
        predicted,
        model.relevant_threshold,
        ego_side=data.ego_side,
        obj_side=data.obj_side,
        ego_speed=data.ego_speed,
    )
    metrics |= ranking_metrics(data.relevance, predicted, data.scenario_id)
    metrics["baselines"] = baselines(data)
    return metrics, predicted


# Baselines whose scores are relevance in metres (their regression errors are reported too).
_METRE_BASELINES = ("always_zero", "remove_one")


def baselines(data: LabelledData) -> dict[str, dict[str, Any]]:
    """Ranking metrics (and, for those that predict metres, RMSE, R^2, MAE) of the trivial
    predictors (model.ranking.baseline_scores) on the same rows."""
    out: dict[str, dict[str, Any]] = {}
    for name, score in baseline_scores(data.baseline_columns, len(data)).items():
        metrics = ranking_metrics(data.relevance, score, data.scenario_id)
        if name in _METRE_BASELINES:
            errors = regression_metrics(data.relevance, score)
            metrics |= {k: errors[k] for k in ("rmse", "r2", "mae")}
        out[name] = metrics
    return out


def test_mask(model_dir: Path, data: LabelledData) -> np.ndarray:
    """(N,) rows of the model's held-out test scenarios."""
    try:
        split = json.loads((model_dir / SPLIT_FILE).read_text())
        test = np.asarray(split["test_scenarios"], dtype=np.int64)
    except (OSError, ValueError, KeyError) as e:
        raise ModelError(f"{model_dir}: no usable {SPLIT_FILE}: {e}") from None
    return np.isin(data.scenario_id, test)


def write_predictions(path: str | Path, data: LabelledData, predicted: np.ndarray) -> None:
    """Per-object predictions as Parquet: scenario_id, object_id, relevance, predicted [m]."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    table = pa.table(
        {
            "scenario_id": pa.array(data.scenario_id, pa.int64()),
            "object_id": pa.array(data.object_id.astype(str), pa.string()),
            "relevance": pa.array(data.relevance, pa.float64()),
            "predicted": pa.array(predicted, pa.float64()),
        }
    )
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    pq.write_table(table, path)


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    from planner.cli import DefaultsHelpFormatter, fail

    parser = OneLineParser(
        prog="python -m model.evaluate",
        description="Evaluate a relevance model on a dataset.",
        formatter_class=DefaultsHelpFormatter,
    )
    parser.add_argument("--model", required=True, help="model directory (model.train)")
    parser.add_argument("--data", required=True, help="dataset directory or authors' CSV")
    parser.add_argument("--predictions", help="write per-object predictions (Parquet)")
    parser.add_argument(
        "--split",
        choices=("all", "test"),
        default="all",
        help="test: only the model's held-out test scenarios",
    )
    parser.add_argument("--details", action="store_true", help="errors by side and speed")
    args = parser.parse_args(argv)
    try:
        if args.predictions:
            check_output_file(args.predictions, "--predictions")
        model = RelevanceModel.load(args.model)
        data = load_data(args.data, model.feature_set, model.feature_config)
        if args.split == "test":
            data = data.subset(test_mask(Path(args.model), data))
            if not len(data):
                raise DataError(f"{args.data} holds none of the model's test scenarios")
        metrics, predicted = evaluate(model, data)
        if args.predictions:
            write_predictions(args.predictions, data, predicted)
    except (ModelError, DataError, PathError) as e:
        fail(one_line(e))
    except OSError as e:
        fail(f"--predictions {args.predictions}: cannot write: {e.strerror or one_line(e)}")
    keys = ("rmse", "r2", "mae", "n", "f1_relevant", *HEADLINE_RANKING, "baselines")
    out = metrics if args.details else {k: metrics[k] for k in keys}
    json.dump(json_safe(finite_or_none(out)), sys.stdout, allow_nan=False)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
