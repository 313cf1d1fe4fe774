"""Training data: a causal dataset directory or a CSV with the authors' columns, the feature
matrix, the labels, and the 80/20 split grouped by scenario.

Two sources:

- a dataset directory written by `python -m counterfactual.generate` (_manifest.json, or
  manifest.json before the rename, and shards/): rows become ObjectRows, any feature set can
  be computed;
- a CSV with the authors' released column names (PAPER_FEATURES plus `relevance`, e.g. their
  `data/Town01_intersection.csv`): the paper's features are the columns themselves. The CSV has
  no scenario id; rows with the same ego and goal columns are one scenario.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa

from model.config import FeatureConfig, FeatureSet
from model.features import (
    LABEL,
    PAPER_FEATURES,
    FeatureError,
    ObjectRows,
    compute_features,
    feature_names,
)

_EGO_COLUMNS = ("ego_distance", "ego_angle", "ego_speed", "ego_orientation")
_GOAL_COLUMNS = ("goal_distance", "goal_angle")


class DataError(ValueError):
    """Training or evaluation data that cannot be used. The message is one line."""


@dataclass(frozen=True)
class LabelledData:
    """N labelled (ego, object) pairs as a feature matrix.

    Attributes:
        features: (N, F) feature matrix, columns `names`.
        names: The F feature names.
        relevance: (N,) label: add-one ADE [m].
        scenario_id: (N,) int64 scenario of each row (the split's groups).
        object_id: (N,) object ids (str; row numbers for a CSV).
        ego_side: (N,) side of the junction the ego comes from (arm index).
        obj_side: (N,) side the object is on now (arm index).
        ego_speed: (N,) [m/s].
        source: 'dataset' or 'authors_csv'.
        manifest: The dataset's manifest (config, counts, versions), or None for a CSV.
        baseline_columns: What the trivial predictors of model.ranking score by, those the
            source holds: "obj_junction_distance_m", "ego_object_distance_m" [m] and
            "relevance_remove" (the remove-one labels [m]), each (N,).
    """

    features: np.ndarray
    names: tuple[str, ...]
    relevance: np.ndarray
    scenario_id: np.ndarray
    object_id: np.ndarray
    ego_side: np.ndarray
    obj_side: np.ndarray
    ego_speed: np.ndarray
    source: str
    manifest: dict[str, Any] | None
    baseline_columns: dict[str, np.ndarray] = field(default_factory=dict)

    def __len__(self) -> int:
        return len(self.relevance)

    def subset(self, mask: np.ndarray) -> LabelledData:
        """The rows selected by a boolean mask (N,)."""
        return LabelledData(
            features=self.features[mask],
            names=self.names,
            relevance=self.relevance[mask],
            scenario_id=self.scenario_id[mask],
            object_id=self.object_id[mask],
            ego_side=self.ego_side[mask],
            obj_side=self.obj_side[mask],
            ego_speed=self.ego_speed[mask],
            source=self.source,
            manifest=self.manifest,
            baseline_columns={k: v[mask] for k, v in self.baseline_columns.items()},
        )


def load_data(
    path: str | Path, feature_set: FeatureSet | str, cfg: FeatureConfig | None = None
) -> LabelledData:
    """Reads a dataset directory or an authors'-columns CSV and computes the features.

    Args:
        path: Dataset directory (_manifest.json, shards/) or a .csv file.
        feature_set: paper or extended (a CSV supports only paper).
        cfg: Feature extraction settings.

    Raises:
        DataError: the path is neither, is empty, lacks columns, or asks a CSV for extended
            features.
    """
    cfg = cfg or FeatureConfig()
    kind = FeatureSet(feature_set)
    p = Path(path)
    if p.is_file() and p.suffix.lower() == ".csv":
        return _load_csv(p, kind)
    if p.is_dir():
        return _load_dataset(p, kind, cfg)
    raise DataError(f"{path}: neither a dataset directory nor a .csv file")


def read_rows(path: str | Path) -> tuple[pa.Table, dict[str, Any]]:
    """The rows and manifest of a dataset directory (DataError when it is not one)."""
    from counterfactual import DatasetError, read_dataset
    from counterfactual.files import check_recorded_shards, one_line
    from counterfactual.shards import MANIFEST
    from counterfactual.shards import manifest_path as find_manifest

    path = Path(path)
    manifest_path = find_manifest(path)
    if not manifest_path.is_file():
        raise DataError(f"{path}: no {MANIFEST} (not a dataset of counterfactual.generate)")
    try:
        manifest = json.loads(manifest_path.read_text())
        if not isinstance(manifest, dict):
            raise DatasetError(f"{manifest_path} is not a JSON object")
        check_recorded_shards(path, _shard_records(manifest))
        table = read_dataset(path)
    except (OSError, ValueError, DatasetError, pa.ArrowException) as e:
        raise DataError(f"{path}: cannot read the dataset: {one_line(e)}") from None
    if table.num_rows == 0:
        raise DataError(f"{path}: the dataset has no rows")
    return table, manifest


def _shard_records(manifest: dict[str, Any]) -> dict[str, Any]:
    from counterfactual.files import SHARDS_KEY

    records = manifest.get(SHARDS_KEY)
    return records if isinstance(records, dict) else {}


def _load_dataset(path: Path, kind: FeatureSet, cfg: FeatureConfig) -> LabelledData:
    table, manifest = read_rows(path)
    try:
        rows = ObjectRows.from_table(table)
    except FeatureError as e:
        raise DataError(f"{path}: {e}") from None
    if LABEL not in table.column_names:
        raise DataError(f"{path}: the rows have no {LABEL!r} column")
    features = compute_features(rows, kind, cfg)
    names = feature_names(kind, cfg)
    side_e = features[:, names.index("ego_angle")]
    side_o = features[:, names.index("obj_initial_angle")]
    provenance = ("config", "counts", "versions", "map_sha256", "code_sha256")
    kept = {k: manifest[k] for k in provenance if k in manifest}
    baselines = {
        "obj_junction_distance_m": features[:, names.index("obj_initial_distance")],
        "ego_object_distance_m": np.hypot(*(rows.obj_xy - rows.ego_xy).T),
    }
    if "relevance_remove" in table.column_names:
        baselines["relevance_remove"] = np.asarray(table["relevance_remove"].to_numpy(), float)
    return LabelledData(
        features=features,
        names=names,
        relevance=np.asarray(table[LABEL].to_numpy(), dtype=float),
        scenario_id=rows.scenario_id,
        object_id=rows.object_id.astype(str),
        ego_side=side_e,
        obj_side=side_o,
        ego_speed=rows.ego_speed,
        source="dataset",
        manifest={"path": str(path.resolve()), **kept},
        baseline_columns=baselines,
    )


def _load_csv(path: Path, kind: FeatureSet) -> LabelledData:
    import pyarrow.csv as pacsv

    if kind is not FeatureSet.PAPER:
        raise DataError(
            f"{path}: a CSV of the authors' columns supports only --features paper "
            "(the extended features need the positions and the map)"
        )
    try:
        table = pacsv.read_csv(path)
    except (OSError, pa.ArrowException) as e:
        raise DataError(f"{path}: cannot read the CSV: {e}") from None
    missing = [c for c in (*PAPER_FEATURES, LABEL) if c not in table.column_names]
    if missing:
        raise DataError(f"{path}: the CSV lacks the authors' columns {', '.join(missing)}")
    if table.num_rows == 0:
        raise DataError(f"{path}: the CSV has no rows")
    columns = {c: np.asarray(table[c].to_numpy(), dtype=float) for c in (*PAPER_FEATURES, LABEL)}
    features = np.stack([columns[c] for c in PAPER_FEATURES], axis=1)
    if not np.isfinite(features).all() or not np.isfinite(columns[LABEL]).all():
        raise DataError(f"{path}: the CSV holds empty or non-finite values")
    scene_key = np.stack([columns[c] for c in (*_EGO_COLUMNS, *_GOAL_COLUMNS)], axis=1)
    _, scene = np.unique(scene_key, axis=0, return_inverse=True)
    return LabelledData(
        features=features,
        names=PAPER_FEATURES,
        relevance=columns[LABEL],
        scenario_id=scene.reshape(-1).astype(np.int64),
        object_id=np.arange(len(features)).astype(str),
        ego_side=columns["ego_angle"],
        obj_side=columns["obj_initial_angle"],
        ego_speed=columns["ego_speed"],
        source="authors_csv",
        manifest=None,
        baseline_columns={"obj_junction_distance_m": columns["obj_initial_distance"]},
    )


def check_labels(relevance: np.ndarray, what: str, learnable: bool = False) -> None:
    """Labels [m] that can be scored (all finite) or learnt from (also not all equal).

    Args:
        relevance: (N,) labels.
        what: The data's name in the message.
        learnable: Also refuse constant labels (training: nothing to learn).

    Raises:
        DataError: one line saying how many labels are NaN or infinite, or that all are equal.
    """
    bad = int(np.count_nonzero(~np.isfinite(relevance)))
    if bad:
        raise DataError(f"{what}: {bad} of {len(relevance)} relevance labels are NaN or infinite")
    if learnable and len(relevance) and float(np.ptp(relevance)) == 0.0:
        raise DataError(
            f"{what}: all {len(relevance)} relevance labels are {float(relevance[0]):g} m: "
            "nothing to learn"
        )


def grouped_split(
    groups: np.ndarray, test_fraction: float, seed: int
) -> tuple[np.ndarray, np.ndarray]:
    """Splits rows by group (scenario): no group is on both sides.

    Args:
        groups: (N,) group of each row.
        test_fraction: Share of the groups in the test part, in (0, 1).
        seed: Seed of the shuffle.

    Returns:
        (train, test) boolean masks (N,); at least one group on each side when there are two.
    """
    if not 0.0 < test_fraction < 1.0:
        raise DataError(f"test fraction must be in (0, 1), got {test_fraction}")
    unique = np.unique(groups)
    rng = np.random.default_rng(seed)
    shuffled = rng.permutation(unique)
    count = round(test_fraction * len(unique))
    if len(unique) >= 2:
        count = min(max(count, 1), len(unique) - 1)
    test = np.isin(groups, shuffled[:count])
    return ~test, test
