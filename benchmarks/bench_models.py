"""The models the model benchmarks time: a full-size one when there is one (the environment
variable's, else `make reproduce`'s), else the benchmark's stand-in."""

from __future__ import annotations

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
REPRODUCE_MODELS = ROOT / "artifacts" / "reproduce" / "models"
# Training rows from which the per-object batch targets apply (10,000 scenarios give about
# 380,000); a stand-in trained on 100 scenarios has much deeper trees (test_bench_model).
FULL_SIZE_ROWS = 100_000


def full_size_model(env: str, kind: str) -> Path | None:
    """The model directory a benchmark times instead of its stand-in: the one the environment
    variable `env` names, else `make reproduce`'s model of this feature set (`kind`: paper or
    extended, in artifacts/reproduce/models/), else None. `make reproduce` compiles its trees
    without inlining (quicker); the inlined compile, ~5x faster predictions, is made here
    once when it is missing (1-2 min per model) and kept beside the model."""
    given = os.environ.get(env)
    if given:
        return Path(given)
    folder = REPRODUCE_MODELS / kind
    if not (folder / "metadata.json").is_file():
        return None
    from model.inference import compile_model, compiled_name, sha256_of

    if not (folder / compiled_name(sha256_of(folder / "model.txt"), inline=True)).is_file():
        sys.stderr.write(f"\nbenchmarks: compiling {folder} with inlining (once, 1-2 min)\n")
        compile_model(folder, inline=True)
    return folder


def training_rows(model) -> int:  # type: ignore[no-untyped-def]
    """Rows the model was trained on (its metadata's dataset)."""
    return int(model.metadata.get("dataset", {}).get("rows", 0))


def model_junction(model) -> tuple[str, str | None]:  # type: ignore[no-untyped-def]
    """(map, junction of every ego or None) of the dataset the model was trained on; the
    built-in map when the metadata does not say."""
    config = model.metadata.get("dataset", {}).get("manifest", {}).get("config", {})
    return str(config.get("map", "town01_t")), config.get("ego", {}).get("junction")


def dataset_of(model, fallback: Path) -> Path:  # type: ignore[no-untyped-def]
    """The dataset folder the model was trained on when it is still there (its scenes are on
    the model's map), else `fallback`."""
    recorded = model.metadata.get("dataset", {}).get("path")
    if recorded and (Path(recorded) / "shards").is_dir():
        return Path(recorded)
    return fallback
