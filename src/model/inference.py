"""The trained relevance model: loading, checking, and fast prediction.

A model directory holds:

    model.txt       the LightGBM model (text format)
    metadata.json   feature set and names, feature settings, the relevant threshold, the
                    model file's SHA-256, the dataset's manifest, package versions
    probe.npz       a few feature rows and LightGBM's own predictions for them
    metrics.json    test metrics (written by model.train)
    compiled-*.so   optional: the trees compiled to machine code by lleaves, for this CPU
                    (inlined, or plain: a quicker compile, slower predictions)

Predictions use the compiled trees when their file matches the model and the CPU (checked
against the probe rows at load; the inlined file when both exist), else LightGBM's own
predictor. Predictions below the relevant
threshold are reported as exactly 0 (irrelevant), and none is negative.
"""

from __future__ import annotations

import hashlib
import json
import platform
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from model.config import FeatureConfig, FeatureSet
from model.features import FeatureError, ObjectRows, compute_features, feature_names
from planner import Scenario

MODEL_FILE = "model.txt"
METADATA_FILE = "metadata.json"
PROBE_FILE = "probe.npz"
METRICS_FILE = "metrics.json"
FORMAT_VERSION = 1
_PROBE_TOLERANCE = 1e-9  # [m] compiled vs LightGBM predictions
_PARALLEL_ROWS = 4096  # batches at least this large use both cores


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
    try:
        import lleaves
    except ImportError:
        raise ModelError("compiling the trees needs lleaves: pip install lleaves") from None
    target = folder / compiled_name(meta["model_sha256"], inline)
    tmp = target.with_name(f".{target.name}.tmp")
    compiled = lleaves.Model(model_file=str(folder / MODEL_FILE))
    compiled.compile(cache=str(tmp), finline=inline)
    tmp.replace(target)
    predictor = CompiledPredictor(_load_compiled(folder, target))
    _check_probe(folder, predictor, target.name)
    return target


def _load_compiled(folder: Path, path: Path) -> Any:
    import lleaves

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
        meta = json.loads(path.read_text())
    except OSError:
        raise ModelError(f"{folder}: no {METADATA_FILE} (not a model of model.train)") from None
    except ValueError as e:
        raise ModelError(f"{path}: corrupt metadata: {e}") from None
    needed = ("format", "feature_set", "feature_names", "model_sha256", "relevant_threshold")
    if not isinstance(meta, dict) or any(k not in meta for k in needed):
        raise ModelError(f"{path}: metadata lacks one of {', '.join(needed)}")
    if meta["format"] != FORMAT_VERSION:
        raise ModelError(f"{path}: model format {meta['format']}, expected {FORMAT_VERSION}")
    return meta


def _check_probe(folder: Path, predictor: Predictor, what: str) -> None:
    path = folder / PROBE_FILE
    if not path.is_file():
        return
    try:
        with np.load(path) as probe:
            features, expected = probe["features"], probe["predictions"]
    except (OSError, ValueError, KeyError) as e:
        raise ModelError(f"{path}: corrupt probe rows: {e}") from None
    got = predictor.predict(features)
    if got.shape != expected.shape or not np.allclose(got, expected, rtol=0, atol=1e-6):
        raise ModelError(f"{folder}: {what} does not reproduce the model's predictions")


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
        model_path = folder / MODEL_FILE
        if not model_path.is_file():
            raise ModelError(f"{folder}: no {MODEL_FILE}")
        if sha256_of(model_path) != meta["model_sha256"]:
            raise ModelError(
                f"{model_path}: the model file does not match its metadata (SHA-256 differs)"
            )
        try:
            booster = lgb.Booster(model_file=str(model_path))
        except lgb.basic.LightGBMError as e:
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
        _check_probe(folder, predictor, MODEL_FILE)
        compiled = False
        # The inlined file first (faster), else the plain one.
        files = [folder / compiled_name(meta["model_sha256"], inline) for inline in (True, False)]
        present = [path for path in files if path.is_file()]
        if use_compiled and present:
            compiled_path = present[0]
            try:
                fast = CompiledPredictor(_load_compiled(folder, compiled_path))
            except ImportError:
                fast = None
            if fast is not None:
                _check_probe(folder, fast, compiled_path.name)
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
        raw = self._predictor.predict(x)
        return np.where(raw < self.relevant_threshold, 0.0, raw)

    def features_of(self, rows: ObjectRows) -> np.ndarray:
        """(N, F) feature matrix of rows in this model's feature set."""
        return compute_features(rows, self.feature_set, self.feature_config)

    def predict_rows(self, rows: ObjectRows) -> np.ndarray:
        """(N,) predicted relevance [m] of (ego, object) rows."""
        return self.predict_features(self.features_of(rows))

    def predict(self, scenario: Scenario, junction: str | None = None) -> dict[str, float]:
        """{object id: predicted relevance [m]} of every object of a scenario.

        Args:
            scenario: The scene.
            junction: Id of the junction the features are centred on; None: the one the ego
                approaches (as in the dataset, whose egos approach the junction they were
                sampled at).
        """
        if not len(scenario.objects):
            return {}
        rows = ObjectRows.from_scenario(scenario, junction=junction)
        values = self.predict_rows(rows)
        return {str(oid): float(v) for oid, v in zip(rows.object_id, values, strict=True)}
