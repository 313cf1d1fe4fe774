"""The trained relevance model: loading, checking, and fast prediction.

A model directory holds:

    model.txt       the LightGBM model (text format)
    metadata.json   feature set and names, feature settings, the relevant threshold, the
                    model file's SHA-256, the dataset's manifest, package versions
    probe.npz       a few feature rows and LightGBM's own predictions for them
    metrics.json    test metrics (written by model.train)
    compiled-*.so   optional: the trees compiled to machine code by lleaves, for this CPU
                    (inlined, or plain: a quicker compile, slower predictions), each with
                    its record compiled-*.so.json (size, SHA-256, model) written at compile
                    time

Every file is trusted by its content, not its name (model/files.py): model.txt's SHA-256 and
structure are checked before LightGBM parses it, the metadata's fields by type and range, the
probe's array headers before they are read, and a compiled file is loaded only when it is the
one its record describes; one that is not is deleted and compiled again.

Predictions use the compiled trees when their file matches the model and the CPU (checked
against the probe rows at load; the inlined file when both exist), else LightGBM's own
predictor. Predictions below the relevant
threshold are reported as exactly 0 (irrelevant), and none is negative.
"""

from __future__ import annotations

import hashlib
import json
import platform
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from counterfactual.files import one_line
from model.config import FeatureConfig, FeatureSet
from model.ego_cache import EgoCache
from model.features import (
    FeatureError,
    ObjectRows,
    compute_features,
    feature_matrix,
    feature_names,
    following_ego,
    junction_arms,
    route_features,
    scene_paper_features,
)
from model.files import (
    ModelFileError,
    check_metadata,
    compiled_is_trusted,
    read_model_text,
    read_probe,
    record_compiled,
    remove_compiled,
)
from planner import Scenario
from planner.lanemap import load_map

MODEL_FILE = "model.txt"
METADATA_FILE = "metadata.json"
PROBE_FILE = "probe.npz"
METRICS_FILE = "metrics.json"
FORMAT_VERSION = 1
_PROBE_TOLERANCE = 1e-9  # [m] compiled vs LightGBM predictions
_PARALLEL_ROWS = 4096  # batches at least this large use both cores
_MAX_METADATA_BYTES = 64 << 20  # [bytes]


class ModelError(ValueError):
    """A model directory that cannot be used (missing, corrupt, or not matching its
    metadata). The message is one line."""


class Predictor(Protocol):
    """Raw tree-ensemble predictions."""

    def predict(self, features: np.ndarray) -> np.ndarray:
        """(N,) raw predictions [m] of an (N, F) float64 matrix."""
        ...


class LightGBMPredictor:
    """LightGBM's own predictor."""

    def __init__(self, booster: Any, threads: int = 2) -> None:
        self.booster = booster
        self.threads = threads

    def predict(self, features: np.ndarray) -> np.ndarray:
        threads = self.threads if len(features) >= _PARALLEL_ROWS else 1
        return np.asarray(self.booster.predict(features, num_threads=threads), dtype=float)


class CompiledPredictor:
    """The trees compiled to machine code (lleaves, LLVM)."""

    def __init__(self, compiled: Any, threads: int = 2) -> None:
        self.compiled = compiled
        self.threads = threads

    def predict(self, features: np.ndarray) -> np.ndarray:
        threads = self.threads if len(features) >= _PARALLEL_ROWS else 1
        return np.asarray(self.compiled.predict(features, n_jobs=threads), dtype=float)


def reported_relevance(
    raw: np.ndarray, features: np.ndarray, names: Sequence[str], threshold: float
) -> np.ndarray:
    """(N,) the relevance a model reports [m] from its raw predictions (N,) of an (N, F)
    feature matrix: 0 below `threshold` [m], and exactly 0 for the objects the planner ignores
    by rule, whose labels are exactly 0 (features.following_ego: traffic behind the ego; the
    trees only approach 0 there, and hypothetical cars just behind a slow ego, which the
    dataset hardly has, got up to 3.4 m in the heatmaps)."""
    out = np.where(raw < threshold, 0.0, raw)
    behind = following_ego(features, names)
    if behind is not None:
        out[behind] = 0.0
    return out


def sha256_of(path: Path) -> str:
    """SHA-256 (hex) of a file."""
    return hashlib.sha256(path.read_bytes()).hexdigest()


def compiled_name(model_sha256: str, inline: bool = True) -> str:
    """File name of the compiled trees of a model on this machine's CPU, inlined or not (each
    has its own: a plain compile never replaces the ~5x faster inlined one)."""
    try:
        import llvmlite.binding as llvm

        cpu = llvm.get_host_cpu_name()
    except ImportError:
        cpu = "unknown"
    kind = "inlined" if inline else "plain"
    return f"compiled-{model_sha256[:16]}-{platform.machine()}-{cpu}-{kind}.so"


def compile_model(model_dir: str | Path, inline: bool = True) -> Path:
    """Compiles a model directory's trees with lleaves for this CPU and checks them against
    LightGBM's predictions of the probe rows.

    Args:
        model_dir: A model directory of model.train.
        inline: Let LLVM inline the trees: ~5x faster predictions (1.5 against 8 us per object
            at 594 trees here) for a much longer compile (~170 s against ~20 s).

    Returns:
        The compiled file's path.

    Raises:
        ModelError: lleaves is not installed, or the compiled trees disagree with LightGBM.
    """
    folder = Path(model_dir)
    meta = _read_metadata(folder)
    _check_model_file(folder, meta)
    try:
        import lleaves
    except ImportError:
        raise ModelError("compiling the trees needs lleaves: pip install lleaves") from None
    target = folder / compiled_name(meta["model_sha256"], inline)
    tmp = target.with_name(f".{target.name}.tmp")
    tmp.unlink(missing_ok=True)
    remove_compiled(target)
    compiled = lleaves.Model(model_file=str(folder / MODEL_FILE))
    compiled.compile(cache=str(tmp), finline=inline)
    tmp.replace(target)
    record_compiled(target, meta["model_sha256"])
    predictor = CompiledPredictor(_load_compiled(folder, target, meta["model_sha256"]))
    _check_probe(folder, predictor, target.name, len(meta["feature_names"]))
    return target


def _load_compiled(folder: Path, path: Path, model_sha256: str) -> Any:
    """The compiled trees of `path`, loaded into this process only when the file is the one
    recorded when it was compiled (files.compiled_is_trusted)."""
    import lleaves

    if not compiled_is_trusted(path, model_sha256):
        raise ModelError(f"{path}: not the compiled trees recorded for this model")
    compiled = lleaves.Model(model_file=str(folder / MODEL_FILE))
    compiled.compile(cache=str(path))
    return compiled


def feature_config_from(values: dict[str, Any]) -> FeatureConfig:
    """The FeatureConfig of a metadata dict (JSON lists back to tuples)."""
    fields: dict[str, Any] = {k: tuple(v) if isinstance(v, list) else v for k, v in values.items()}
    return FeatureConfig(**fields)


def _read_metadata(folder: Path) -> dict[str, Any]:
    if not folder.is_dir():
        raise ModelError(f"{folder}: no such model directory")
    path = folder / METADATA_FILE
    try:
        if path.stat().st_size > _MAX_METADATA_BYTES:
            raise ModelError(f"{path}: corrupt metadata: larger than {_MAX_METADATA_BYTES} bytes")
        meta = json.loads(path.read_bytes().decode("utf-8"))
    except OSError:
        raise ModelError(f"{folder}: no {METADATA_FILE} (not a model of model.train)") from None
    except (ValueError, RecursionError) as e:  # UnicodeDecodeError is a ValueError
        raise ModelError(f"{path}: corrupt metadata: {one_line(e)}") from None
    try:
        check_metadata(meta, FORMAT_VERSION)
    except ModelFileError as e:
        raise ModelError(f"{path}: {e}") from None
    return dict(meta)


def _check_model_file(folder: Path, meta: dict[str, Any]) -> Path:
    """model.txt checked by content before any parser reads it (files.read_model_text)."""
    model_path = folder / MODEL_FILE
    if not model_path.is_file():
        raise ModelError(f"{folder}: no {MODEL_FILE}")
    try:
        read_model_text(model_path, meta["model_sha256"], len(meta["feature_names"]))
    except ModelFileError as e:
        raise ModelError(str(e)) from None
    return model_path


def _check_probe(folder: Path, predictor: Predictor, what: str, features: int) -> None:
    path = folder / PROBE_FILE
    if not path.is_file():
        return
    try:
        features_x, expected = read_probe(path, features)
    except ModelFileError as e:
        raise ModelError(str(e)) from None
    got = predictor.predict(features_x)
    if got.shape != expected.shape or not np.allclose(got, expected, rtol=0, atol=1e-6):
        raise ModelError(f"{folder}: {what} does not reproduce the model's predictions")


def _compiled_predictor(folder: Path, meta: dict[str, Any]) -> CompiledPredictor | None:
    """The compiled trees of a model directory (the inlined file first, faster, else the
    plain one), or None without any or without lleaves. A file that is not the one recorded
    at compile time (truncated, overwritten, another model's) is never loaded: it is deleted
    and compiled again (compile_model, which checks the new file against the probe rows)."""
    import importlib.util

    if importlib.util.find_spec("lleaves") is None:
        return None
    sha = meta["model_sha256"]
    for inline in (True, False):
        path = folder / compiled_name(sha, inline)
        if not path.is_file():
            continue
        if not compiled_is_trusted(path, sha):
            remove_compiled(path)
            compile_model(folder, inline)
        fast = CompiledPredictor(_load_compiled(folder, path, sha))
        _check_probe(folder, fast, path.name, len(meta["feature_names"]))
        return fast
    return None


class RelevanceModel:
    """A trained relevance regressor: object relevance [m] from (ego, object) features.

    Build it with :meth:`load`. `predict(scenario)` computes the features (one empty-scene plan
    for the extended set) and predicts every object; `predict_features` is the batch form
    over a feature matrix.

    Attributes:
        feature_set: The model's feature set.
        feature_names: Its F feature names, in matrix order.
        feature_config: The feature settings it was trained with.
        relevant_threshold: Predictions below this [m] are reported as 0.
        metadata: The model directory's metadata.
        compiled: Whether predictions use the compiled trees.
        ego_cache: The egos' junctions and reference plans `predict` reuses from earlier
            calls (model.ego_cache: bounded, and it never changes a prediction).
    """

    def __init__(
        self,
        predictor: Predictor,
        metadata: dict[str, Any],
        compiled: bool,
    ) -> None:
        self._predictor = predictor
        self.metadata = metadata
        self.feature_set = FeatureSet(metadata["feature_set"])
        self.feature_config = feature_config_from(metadata.get("feature_config", {}))
        self.feature_names = tuple(metadata["feature_names"])
        self.relevant_threshold = float(metadata["relevant_threshold"])
        self.compiled = compiled
        self.ego_cache = EgoCache()

    @classmethod
    def load(cls, model_dir: str | Path, use_compiled: bool = True) -> RelevanceModel:
        """Loads and checks a model directory.

        Args:
            model_dir: A directory written by model.train.
            use_compiled: Use the compiled trees when their file matches (see the module doc).

        Raises:
            ModelError: missing or corrupt files, a model file that is not the one the metadata
                describes, feature names that do not match the feature set, compiled trees that
                do not reproduce the model.
        """
        import lightgbm as lgb

        folder = Path(model_dir)
        meta = _read_metadata(folder)
        model_path = _check_model_file(folder, meta)
        try:
            booster = lgb.Booster(model_file=str(model_path))
        except (lgb.basic.LightGBMError, ValueError) as e:  # ValueError: its parameters' JSON
            message = " ".join(str(e).split())
            raise ModelError(f"{model_path}: corrupt LightGBM model: {message}") from None
        names = tuple(meta["feature_names"])
        try:
            kind = FeatureSet(meta["feature_set"])
        except ValueError:
            raise ModelError(f"{folder}: unknown feature set {meta['feature_set']!r}") from None
        cfg_dict = meta.get("feature_config", {})
        try:
            cfg = feature_config_from(cfg_dict)
        except TypeError as e:
            raise ModelError(f"{folder}: bad feature_config: {e}") from None
        if names != feature_names(kind, cfg):
            raise ModelError(f"{folder}: feature names do not match the {kind.value} feature set")
        if booster.num_feature() != len(names):
            raise ModelError(
                f"{model_path}: the model takes {booster.num_feature()} features, "
                f"the metadata names {len(names)}"
            )
        predictor: Predictor = LightGBMPredictor(booster)
        _check_probe(folder, predictor, MODEL_FILE, len(names))
        compiled = False
        fast = _compiled_predictor(folder, meta) if use_compiled else None
        if fast is not None:
            predictor, compiled = fast, True
        return cls(predictor, meta, compiled)

    def predict_features(self, features: np.ndarray) -> np.ndarray:
        """Predicted relevance [m] of N objects from their feature matrix (the batch form).

        Args:
            features: (N, F) float64, columns `feature_names`.

        Returns:
            (N,) relevance [m] >= 0; 0 below the relevant threshold.
        """
        x = np.ascontiguousarray(features, dtype=np.float64)
        if x.ndim != 2 or x.shape[1] != len(self.feature_names):
            raise FeatureError(
                f"expected an (N, {len(self.feature_names)}) feature matrix, got {x.shape}"
            )
        if len(x) == 0:
            return np.zeros(0)
        return reported_relevance(
            self._predictor.predict(x), x, self.feature_names, self.relevant_threshold
        )

    def features_of(self, rows: ObjectRows) -> np.ndarray:
        """(N, F) feature matrix of rows in this model's feature set."""
        return compute_features(rows, self.feature_set, self.feature_config)

    def predict_rows(self, rows: ObjectRows) -> np.ndarray:
        """(N,) predicted relevance [m] of (ego, object) rows."""
        return self.predict_features(self.features_of(rows))

    def predict(self, scenario: Scenario, junction: str | None = None) -> dict[str, float]:
        """{object id: predicted relevance [m]} of every object of a scenario.

        The per-frame call: the ego's route (its junction) and, for the extended features, its
        reference plan come from `ego_cache` when an earlier call had the same ego and goal.

        Args:
            scenario: The scene.
            junction: Id of the junction the features are centred on; None: the one the ego
                approaches (as in the dataset, whose egos approach the junction they were
                sampled at).
        """
        if not len(scenario.objects):
            return {}
        found, centre = self.ego_cache.junction(scenario.map, scenario.ego, junction)
        arms = junction_arms(load_map(scenario.map), found, self.feature_config.arm_probe_distance)
        features = scene_paper_features(scenario, centre, arms)
        if self.feature_set is not FeatureSet.PAPER:
            rows = ObjectRows.from_scenario(scenario, junction=found)
            motion = self.ego_cache.motion(scenario.map, scenario.ego, found)
            ours = route_features(rows, self.feature_config, motion)
            features = feature_matrix(ours, self.feature_names, first=features)
        values = self.predict_features(features)
        return dict(zip(scenario.objects.ids, values.tolist(), strict=True))
