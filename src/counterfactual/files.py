"""Files trusted by content, not by name: output paths checked before any work starts, and
dataset shards verified against the record the manifest keeps of each.

A shard's record (manifest key ``shards``, one per shard file name) holds its row count, its
size [bytes] and the SHA-256 of its bytes, taken right after the shard was written. On resume a
recorded shard whose size or hash differs is damaged: it is deleted and its unit is run again.
A shard without a record (the writer was killed between the shard's rename and the manifest's
update, or a dataset written before records existed) is read in full and kept only when its
columns are the schema's and its rows are the ones its own metadata counts.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.parquet as pq

from counterfactual import shards

SHARDS_KEY = "shards"
_CHUNK = 1 << 20  # [bytes] read at a time when hashing


class PathError(ValueError):
    """An output path that cannot be written. The message is one line."""


def one_line(error: BaseException | str) -> str:
    """An exception's message on one line (runs of whitespace, newlines included, become one
    space); long messages (a library's schema dump) are cut at 300 characters."""
    text = " ".join(str(error).split())
    return text if len(text) <= 300 else text[:297] + "..."


def file_sha256(path: Path) -> str:
    """SHA-256 (hex) of a file's bytes, read in 1 MiB chunks."""
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for chunk in iter(lambda: f.read(_CHUNK), b""):
            digest.update(chunk)
    return digest.hexdigest()


# ---------------------------------------------------------------------------------------------
# Output paths


def _nearest_existing(path: Path) -> Path:
    for candidate in (path, *path.parents):
        if candidate.exists():
            return candidate
    return Path.cwd()


def _probe_writable(folder: Path, what: str, path: Path) -> None:
    """Creates and deletes a file in `folder` (a real test: root ignores permission bits)."""
    try:
        with tempfile.TemporaryFile(dir=folder, prefix=".write-test-"):
            pass
    except OSError as e:
        raise PathError(f"{what} {path}: cannot write in {folder} ({e.strerror or e})") from None


def _check_ancestors(path: Path, what: str) -> None:
    """The nearest existing ancestor of `path` is a writable directory."""
    base = _nearest_existing(path.parent)
    if not base.is_dir():
        raise PathError(f"{what} {path}: {base} is a file, not a directory")
    _probe_writable(base, what, path)


def check_output_dir(path: str | Path, what: str = "--out") -> Path:
    """Checks, before any work, that a directory can be created (or written in) at `path`.

    Returns:
        The path.

    Raises:
        PathError: it exists and is not a directory, an ancestor is a file, or the folder it
            would be created in (or the directory itself) is not writable.
    """
    p = Path(path).expanduser()
    if p.exists():
        if not p.is_dir():
            raise PathError(f"{what} {p}: exists and is not a directory")
        _probe_writable(p, what, p)
        return p
    _check_ancestors(p, what)
    return p


def check_output_file(path: str | Path, what: str = "--out") -> Path:
    """Checks, before any work, that a file can be written at `path`.

    Returns:
        The path.

    Raises:
        PathError: it is a directory, an ancestor is a file, or its folder is not writable.
    """
    p = Path(path).expanduser()
    if p.is_dir():
        raise PathError(f"{what} {p}: is a directory, expected a file name")
    if p.exists() and not os.access(p, os.W_OK):
        raise PathError(f"{what} {p}: exists and is not writable")
    _check_ancestors(p, what)
    return p


# ---------------------------------------------------------------------------------------------
# Shards


def shard_record(path: Path) -> dict[str, Any]:
    """The manifest's record of a shard just written: rows, size [bytes], SHA-256."""
    return {
        "rows": pq.read_metadata(path).num_rows,
        "bytes": path.stat().st_size,
        "sha256": file_sha256(path),
    }


def schema_problem(schema: pa.Schema) -> str | None:
    """What keeps a shard's schema from being the dataset's (missing columns, other types),
    on one line; None when it is the dataset's."""
    missing = [name for name in shards.SCHEMA.names if name not in schema.names]
    if missing:
        return f"missing column{'s' if len(missing) > 1 else ''} {', '.join(missing)}"
    other = [
        name
        for name in shards.SCHEMA.names
        if not schema.field(name).type.equals(shards.SCHEMA.field(name).type)
    ]
    if other:
        return f"column{'s' if len(other) > 1 else ''} {', '.join(other)} of another type"
    extra = [name for name in schema.names if name not in shards.SCHEMA.names]
    if extra:
        return f"unknown column{'s' if len(extra) > 1 else ''} {', '.join(extra)}"
    return None


def recorded_problem(path: Path, record: Mapping[str, Any]) -> str | None:
    """Why a shard is not the one its record describes (one line), or None."""
    try:
        size = path.stat().st_size
        if size != record.get("bytes"):
            return f"{size} bytes, the manifest records {record.get('bytes')}"
        if file_sha256(path) != record.get("sha256"):
            return "its SHA-256 differs from the manifest's"
    except OSError as e:
        return f"unreadable ({e.strerror or e})"
    return None


def unrecorded_problem(path: Path, unit: int) -> str | None:
    """Why a shard without a record cannot be kept (one line), or None: it is read in full,
    its schema must be the dataset's and its rows the ones its metadata counts."""
    try:
        table = pq.read_table(path)
        meta = json.loads((table.schema.metadata or {})[shards.METADATA_KEY])
        expected = sum(int(r["objects"]) for r in meta["records"])
        recorded_unit = int(meta["unit"]["index"])
    except (OSError, ValueError, KeyError, TypeError, pa.ArrowException) as e:
        return f"unreadable ({one_line(e)})"
    problem = schema_problem(table.schema)
    if problem:
        return problem
    if recorded_unit != unit:
        return f"holds unit {recorded_unit}"
    if table.num_rows != expected:
        return f"{table.num_rows} rows, its metadata counts {expected}"
    return None


def verified_shards(root: Path, records: Mapping[str, Any]) -> tuple[dict[str, Any], list[str]]:
    """Verifies every shard of a dataset directory before a resume; deletes the damaged ones.

    Args:
        root: The dataset directory.
        records: The manifest's shard records ({file name: record}); may be empty.

    Returns:
        (records of the shards kept, keyed by file name; one line per deleted shard, saying
        why).
    """
    kept: dict[str, Any] = {}
    removed: list[str] = []
    folder = root / shards.SHARD_DIR
    if not folder.is_dir():
        return kept, removed
    for path in sorted(folder.iterdir()):
        unit = shards.shard_unit(path)
        if unit is None:
            continue
        record = records.get(path.name)
        if isinstance(record, Mapping):
            problem = recorded_problem(path, record)
        else:
            problem = unrecorded_problem(path, unit)
        if problem is None:
            kept[path.name] = dict(record) if isinstance(record, Mapping) else shard_record(path)
            continue
        removed.append(f"{path.name}: {problem}")
        with contextlib.suppress(FileNotFoundError):
            path.unlink()
    return kept, removed


def check_recorded_shards(root: Path, records: Mapping[str, Any]) -> None:
    """Checks every recorded shard of a dataset against its record (reading a dataset).

    Raises:
        counterfactual.shards.DatasetError: a recorded shard is missing or damaged (one
            line: run counterfactual.generate with the same arguments to regenerate it).
    """
    for name, record in sorted(records.items()):
        path = root / shards.SHARD_DIR / name
        if not path.exists():
            raise shards.DatasetError(f"{path}: missing (the manifest records it)")
        problem = recorded_problem(path, record) if isinstance(record, Mapping) else "no record"
        if problem:
            raise shards.DatasetError(
                f"{path}: damaged ({problem}); run counterfactual.generate with the same "
                "arguments to regenerate it"
            )
