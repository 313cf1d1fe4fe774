"""A model trained at one junction, evaluated at the map's other T-junctions (issue 23: does
what the model learnt at the paper's junction carry over?).

For each other junction with three arms (`model.features.junction_arms`), a small causal
dataset with every ego approaching it (`model.pipeline.generate_step`, the dataset's traffic
and labeller), the features centred on that junction, and the trained models' reported
relevance against the labels there: R^2, RMSE, F1 and AP of the relevant (> 0.1 m).
`make reproduce` runs it at Town01 (`model.reproduce`: OUT/generalisation/JUNCTION/).
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from model.config import FeatureSet
from model.data import load_data
from model.features import junction_arms
from model.inference import RelevanceModel
from model.metrics import evaluate_predictions, f1_relevant
from model.pipeline import generate_step
from model.ranking import RELEVANT_M, average_precision
from planner.lanemap import load_map


def t_junctions(map_name: str, probe: float = 20.0) -> list[str]:
    """Ids of the map's junctions an ego can approach that have three arms (numeric ids in
    numeric order)."""
    from counterfactual.sampling import approach_junctions

    lane_map = load_map(map_name)
    found = [j for j in approach_junctions(lane_map) if len(junction_arms(lane_map, j, probe)) == 3]
    return sorted(found, key=lambda j: (len(j), j))


def junction_scores(truth: np.ndarray, predicted: np.ndarray, threshold: float) -> dict[str, Any]:
    """R^2, RMSE [m], F1 of the relevant (label and prediction > 0.1 m), AP of the relevant,
    the number of objects and the share relevant, of predictions (N,) against labels (N,)."""
    metrics = evaluate_predictions(truth, predicted, threshold)
    return {
        "objects": len(truth),
        "relevant_share": float(np.mean(truth > RELEVANT_M)) if len(truth) else float("nan"),
        "rmse_m": metrics["rmse"],
        "r2": metrics["r2"],
        "f1_relevant_0_1m": f1_relevant(truth, predicted, RELEVANT_M, RELEVANT_M),
        "ap_relevant": average_precision(truth, predicted),
    }


def evaluate_junctions(
    models: Mapping[FeatureSet, Path],
    out: Path,
    place: tuple[str, str | None],
    size: tuple[int, int],
    workers: int,
) -> list[dict[str, Any]]:
    """One row per other T-junction of place = (map, the junction the models were trained at):
    its dataset of size = (scenarios, seed) in out/JUNCTION (resumed when there), and each
    model's scores there (junction_scores, keyed by feature set)."""
    map_name, trained_at = place
    scenarios, seed = size
    loaded = {kind: RelevanceModel.load(model_dir) for kind, model_dir in models.items()}
    rows = []
    for junction in t_junctions(map_name):
        if junction == trained_at:
            continue
        dataset = out / junction
        generate_step(dataset, map_name, scenarios, seed, workers, junction)
        row: dict[str, Any] = {"junction": junction}
        for kind, model in loaded.items():
            data = load_data(dataset, kind, model.feature_config)
            predicted = model.predict_features(data.features)
            row[kind.value] = junction_scores(data.relevance, predicted, model.relevant_threshold)
        rows.append(row)
    return rows
