"""Dataset I/O: the Parquet schema, atomic shard and manifest writes, reading a dataset back.

Layout of a dataset directory::

    DIR/_manifest.json            configuration, seed, counts, package versions, timings
    DIR/shards/part-00000.parquet one shard per work unit (simulation run), rows in order

The folder is one Parquet dataset: Parquet readers skip files whose names start with ``_`` or
``.`` (the manifest, temporary files), so ``pandas.read_parquet(DIR)`` and
``pyarrow.dataset.dataset(DIR)`` read the rows with no options. Datasets written before the
manifest's rename hold ``manifest.json``; they are still read, and resuming one renames it.

A shard is written to a temporary file in the same directory, flushed to disk and renamed over
its final name (``os.replace``, atomic on POSIX), so a shard either exists complete or not at
all, whenever the writer is killed. Each shard's Parquet metadata (key ``counterfactual``) holds
the unit's scenario records (failures included) and timings.
"""

from __future__ import annotations

import contextlib
import json
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

SHARD_DIR = "shards"
MANIFEST = "_manifest.json"
LEGACY_MANIFEST = "manifest.json"  # the manifest's name before it was hidden from Parquet readers
METADATA_KEY = b"counterfactual"
_TMP_SUFFIX = ".tmp"

_F64 = pa.float64()
_STR = pa.string()


def _field(name: str, dtype: pa.DataType, doc: str) -> pa.Field:
    return pa.field(name, dtype, nullable=False, metadata={b"doc": doc.encode()})


# One row per (scenario, object). Positions are box centres [m] in the map's frame, headings
# [rad] with 0 = +x and counter-clockwise positive, speeds [m/s].
SCHEMA = pa.schema(
    [
        _field("scenario_id", pa.int64(), "run_id * scenarios_per_run + snapshot_index"),
        _field("run_id", pa.int32(), "the simulation run (work unit, shard)"),
        _field("snapshot_index", pa.int32(), "the snapshot within its run"),
        _field("sim_time_s", _F64, "simulation time of the snapshot [s]"),
        _field("sumo_seed", pa.int64(), "SUMO's --seed of the run"),
        _field("map", _STR, "map name or path"),
        _field("density_veh_per_km2", _F64, "the run's drawn density [veh/km^2]"),
        _field("vehicles_in_network", pa.int32(), "vehicles in the network at the snapshot"),
        _field("junction_id", _STR, "the junction the ego approaches"),
        _field("junction_x", _F64, "its centre x [m]"),
        _field("junction_y", _F64, "its centre y [m]"),
        _field("ego_lane_id", _STR, "the ego's lane"),
        _field("ego_route", pa.list_(_STR), "the planner's route, lane ids"),
        _field("ego_distance_to_junction_m", _F64, "driving distance to the junction centre [m]"),
        _field("ego_x", _F64, "[m]"),
        _field("ego_y", _F64, "[m]"),
        _field("ego_heading", _F64, "[rad]"),
        _field("ego_speed", _F64, "[m/s]"),
        _field("ego_length", _F64, "[m]"),
        _field("ego_width", _F64, "[m]"),
        _field("goal_x", _F64, "[m]"),
        _field("goal_y", _F64, "[m]"),
        _field("goal_lane_id", _STR, "the goal's lane"),
        _field("goal_distance_m", _F64, "the planner's route length to the goal [m]"),
        _field("object_id", _STR, "SUMO vehicle id, unique within a run"),
        _field("obj_class", _STR, "object class"),
        _field("obj_length", _F64, "[m]"),
        _field("obj_width", _F64, "[m]"),
        _field("obj_x", _F64, "[m]"),
        _field("obj_y", _F64, "[m]"),
        _field("obj_heading", _F64, "[rad]"),
        _field("obj_speed", _F64, "[m/s]"),
        _field("obj_lane_id", _STR, "SUMO lane of the object"),
        _field("obj_distance_m", _F64, "road distance from the ego [m]"),
        _field("obj_traj_dt_s", _F64, "step of the predicted trajectory [s]"),
        _field("obj_traj_x", pa.list_(_F64), "centre x at t + (k + 1) dt, k < 20 [m]"),
        _field("obj_traj_y", pa.list_(_F64), "centre y at t + (k + 1) dt [m]"),
        _field("obj_traj_valid", pa.list_(pa.bool_()), "false once the object has left"),
        _field("obj_leaves_network", pa.bool_(), "the object leaves within the horizon"),
        _field("obj_decision", _STR, "the planner's decision about it in the full scene"),
        _field("relevance", _F64, "add-one ADE [m] (the paper's eq. 2)"),
        _field("relevance_remove", _F64, "removal ADE [m] (the baseline)"),
        _field("plan_status", _STR, "status of the plan with only this object"),
        _field("plan_status_remove", _STR, "status of the plan with all but this object"),
        _field("reference_status", _STR, "status of the empty-scene plan"),
        _field("reference_status_remove", _STR, "status of the full-scene plan"),
    ]
)


class DatasetError(ValueError):
    """A dataset directory cannot be used (another configuration, not a dataset, unreadable).
    The message is one line."""


class StaleDatasetError(DatasetError):
    """A dataset directory holds this configuration's dataset, labelled by other planner or
    labeller code (its manifest's code_sha256 differs)."""


def manifest_path(root: str | Path) -> Path:
    """The manifest of a dataset directory: DIR/_manifest.json, or DIR/manifest.json when only
    that exists (a dataset written before the rename)."""
    root = Path(root)
    legacy = root / LEGACY_MANIFEST
    return legacy if legacy.is_file() and not (root / MANIFEST).exists() else root / MANIFEST


def shard_path(root: Path, unit: int) -> Path:
    """Path of a work unit's shard."""
    return root / SHARD_DIR / f"part-{unit:05d}.parquet"


def shard_unit(path: Path) -> int | None:
    """The work unit of a shard path, or None for other files."""
    name = path.name
    if not (name.startswith("part-") and name.endswith(".parquet")):
        return None
    digits = name[len("part-") : -len(".parquet")]
    return int(digits) if digits.isdigit() else None


def _fsync_dir(folder: Path) -> None:
    with contextlib.suppress(OSError):
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


def _replace_atomically(tmp: Path, final: Path) -> None:
    with open(tmp, "rb+") as f:
        os.fsync(f.fileno())
    os.replace(tmp, final)
    _fsync_dir(final.parent)


def _temporary(final: Path) -> Path:
    return final.with_name(f".{final.name}.{os.getpid()}{_TMP_SUFFIX}")


def write_shard(path: Path, table: pa.Table, metadata: Mapping[str, Any]) -> None:
    """Writes a shard atomically (temporary file, fsync, rename)."""
    table = table.cast(SCHEMA).replace_schema_metadata({METADATA_KEY: json.dumps(metadata)})
    write_parquet(path, table)


def write_parquet(path: Path, table: pa.Table) -> None:
    """Writes any table to a Parquet file atomically (temporary file, fsync, rename)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = _temporary(path)
    try:
        pq.write_table(table, tmp, compression="zstd")
        _replace_atomically(tmp, path)
    finally:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()


def read_shard_metadata(path: Path) -> dict[str, Any]:
    """The unit's records and timings stored with a shard."""
    meta = pq.read_schema(path).metadata or {}
    if METADATA_KEY not in meta:
        raise DatasetError(f"{path} is not a shard of this generator (no metadata)")
    return dict(json.loads(meta[METADATA_KEY]))


def remove_temporaries(root: Path) -> int:
    """Deletes temporary files a killed writer left behind; returns how many."""
    count = 0
    for folder in (root, root / SHARD_DIR):
        if folder.is_dir():
            for tmp in folder.glob(f".*{_TMP_SUFFIX}"):
                with contextlib.suppress(FileNotFoundError):
                    tmp.unlink()
                    count += 1
    return count


def remove_dataset(root: Path) -> None:
    """Deletes a dataset folder: its manifest and its shards (and temporary files).

    Raises:
        DatasetError: the folder holds anything else (nothing is deleted then).
    """
    folder = root / SHARD_DIR

    def temporary(p: Path) -> bool:
        return p.name.startswith(".") and p.name.endswith(_TMP_SUFFIX)

    others = [
        p.name
        for p in root.iterdir()
        if p.name not in (MANIFEST, LEGACY_MANIFEST, SHARD_DIR) and not temporary(p)
    ]
    if folder.is_dir():
        others += [
            f"{SHARD_DIR}/{p.name}"
            for p in folder.iterdir()
            if shard_unit(p) is None and not temporary(p)
        ]
    if others:
        raise DatasetError(
            f"{root} holds files that are not the dataset's ({', '.join(sorted(others))}):"
            " not deleted"
        )
    remove_temporaries(root)
    if folder.is_dir():
        for shard in folder.iterdir():
            shard.unlink()
        folder.rmdir()
    (root / MANIFEST).unlink(missing_ok=True)
    (root / LEGACY_MANIFEST).unlink(missing_ok=True)
    root.rmdir()


def existing_units(root: Path) -> set[int]:
    """Work units whose shard exists."""
    folder = root / SHARD_DIR
    if not folder.is_dir():
        return set()
    units = (shard_unit(p) for p in folder.iterdir())
    return {u for u in units if u is not None}


def write_json(path: Path, data: Mapping[str, Any]) -> None:
    """Writes a JSON file atomically."""
    tmp = _temporary(path)
    try:
        tmp.write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")
        _replace_atomically(tmp, path)
    finally:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()


def read_json(path: Path) -> dict[str, Any]:
    """Reads a JSON file (DatasetError when it is not valid JSON)."""
    try:
        return dict(json.loads(path.read_text()))
    except (OSError, ValueError) as e:
        raise DatasetError(f"cannot read {path}: {e}") from None


def read_dataset(root: str | Path) -> pa.Table:
    """All rows of a dataset, shards in unit order (the rows of an uninterrupted run).

    Args:
        root: The dataset directory (with shards/) or its shards/ folder.

    Returns:
        One table with SCHEMA (no shard metadata).

    Raises:
        DatasetError: a shard is unreadable or not of SCHEMA (one line).
    """
    root = Path(root)
    folder = root / SHARD_DIR if (root / SHARD_DIR).is_dir() else root
    paths = sorted(
        (p for p in folder.glob("part-*.parquet") if shard_unit(p) is not None),
        key=lambda p: shard_unit(p) or 0,
    )
    tables = [read_shard(p) for p in paths]
    if not tables:
        return SCHEMA.empty_table()
    return pa.concat_tables(tables)


def read_shard(path: Path) -> pa.Table:
    """A shard's rows (no metadata).

    Raises:
        DatasetError: it is unreadable (truncated, not Parquet) or its columns are not
            SCHEMA's (one line naming the missing or other columns).
    """
    from counterfactual.files import one_line, schema_problem

    try:
        table = pq.read_table(path)
    except (OSError, pa.ArrowException) as e:
        raise DatasetError(f"{path}: unreadable shard: {one_line(e)}") from None
    problem = schema_problem(table.schema)
    if problem:
        raise DatasetError(f"{path}: not a shard of this dataset ({problem})")
    return table.replace_schema_metadata(None)
