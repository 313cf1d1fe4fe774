"""Command line: evaluate a trained model on a dataset.

    python -m model.evaluate --model MODEL_DIR --data DIR|FILE.csv
        [--predictions OUT.parquet] [--split all|test] [--details]

Prints {"rmse": .., "r2": .., "mae": .., "n": .., "f1_relevant": ..} as one JSON line (relevant:
label ADE > 0, as in the paper; prediction above the model's relevant threshold). --split test
keeps only the model's held-out test scenarios (MODEL_DIR/split.json: use it on the training
dataset); --details adds the errors by side of the junction and by ego speed. --predictions
writes one row per object: scenario_id, object_id, relevance, predicted. Invalid input: one
line `error: ...` on stderr, exit code 2.
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from model.data import DataError, LabelledData, load_data
from model.inference import ModelError, RelevanceModel
from model.metrics import evaluate_predictions
from model.train import SPLIT_FILE


def evaluate(model: RelevanceModel, data: LabelledData) -> tuple[dict[str, Any], np.ndarray]:
    """Metrics (evaluate_predictions, with breakdowns) and the (N,) predictions [m]."""
    if data.names != model.feature_names:
        raise DataError("the data's features are not the model's")
    predicted = model.predict_features(data.features)
    metrics = evaluate_predictions(
        data.relevance,
        predicted,
        model.relevant_threshold,
        ego_side=data.ego_side,
        obj_side=data.obj_side,
        ego_speed=data.ego_speed,
    )
    return metrics, predicted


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
    from planner.cli import fail

    parser = argparse.ArgumentParser(
        prog="python -m model.evaluate", description="Evaluate a relevance model on a dataset."
    )
    parser.add_argument("--model", required=True, help="model directory (model.train)")
    parser.add_argument("--data", required=True, help="dataset directory or authors' CSV")
    parser.add_argument("--predictions", help="write per-object predictions (Parquet)")
    parser.add_argument("--split", choices=("all", "test"), default="all")
    parser.add_argument("--details", action="store_true", help="errors by side and speed")
    args = parser.parse_args(argv)
    try:
        model = RelevanceModel.load(args.model)
        data = load_data(args.data, model.feature_set, model.feature_config)
        if args.split == "test":
            data = data.subset(test_mask(Path(args.model), data))
            if not len(data):
                raise DataError(f"{args.data} holds none of the model's test scenarios")
        metrics, predicted = evaluate(model, data)
    except (ModelError, DataError) as e:
        fail(str(e))
    if args.predictions:
        write_predictions(args.predictions, data, predicted)
    keys = ("rmse", "r2", "mae", "n", "f1_relevant")
    out = metrics if args.details else {k: metrics[k] for k in keys}
    json.dump(out, sys.stdout)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
