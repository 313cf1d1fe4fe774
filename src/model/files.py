"""A model directory's files trusted by content, not by name.

- model.txt: its SHA-256 must be the metadata's, and its structure is checked before LightGBM
  (or lleaves) parses it (:func:`check_model_text`): LightGBM's C++ parser trusts the counts
  and indices a file declares (tree sizes, leaf counts, children, split features) and reads
  out of bounds, or crashes, on a file that lies about them.
- metadata.json: every field the loader uses has its type and range checked
  (:func:`check_metadata`).
- probe.npz: the array headers are read and bounded before numpy allocates anything
  (:func:`read_probe`).
- compiled-*.so: the trees compiled by lleaves are machine code loaded into this process; a
  damaged or foreign file would crash it (SIGSEGV, SIGABRT) when loaded. compile time records
  the file's size and SHA-256 beside it (``<name>.json``, :func:`record_compiled`); a file is
  loaded only when it matches that record (:func:`compiled_is_trusted`), else rebuilt.
"""

from __future__ import annotations

import collections
import hashlib
import itertools
import json
import math
import re
import zipfile
from collections.abc import Mapping
from dataclasses import fields
from pathlib import Path
from typing import Any

import numpy as np

from counterfactual.files import file_sha256, one_line
from model.config import FeatureConfig, FeatureSet

MAX_FEATURES = 1_000  # feature columns a model may declare
MAX_TREES = 100_000
MAX_LEAVES = 131_072  # LightGBM's own cap on num_leaves
MAX_PROBE_ROWS = 10_000
MAX_MODEL_BYTES = 2 << 30  # [bytes] a model.txt larger than 2 GiB is refused unread
_SHA256 = re.compile(r"[0-9a-f]{64}")
# The numbers LightGBM writes: integers; decimals (their characters, and each a number
# Python reads: LightGBM aborts on a token it cannot convert); and, in thresholds, gains and
# weights, also inf and nan.
_TREE_FIELDS = frozenset(
    (
        "num_leaves num_cat split_feature split_gain threshold decision_type left_child "
        "right_child leaf_value leaf_weight leaf_count internal_value internal_weight "
        "internal_count is_linear shrinkage cat_boundaries cat_threshold"
    ).split()
)
_INTS = re.compile(r"-?[0-9]+(?: -?[0-9]+)*")
_FINITE_CHARS = re.compile(r"[-+0-9.eE ]+")
_NUMBER_CHARS = re.compile(r"[-+0-9.eEinfa ]+")
_FEATURE_INFO = re.compile(r"\[([-+0-9.eE]+):([-+0-9.eE]+)\]|none")
_PARAMETER = re.compile(r"\[[A-Za-z0-9_]+: [^\[\]\n]*\]")
_CATEGORICAL = 1  # decision_type bit of a categorical split (LightGBM's kCategoricalMask)


class ModelFileError(ValueError):
    """A model directory's file that fails its check. The message is one line."""


# ---------------------------------------------------------------------------------------------
# metadata.json


def _number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def check_feature_config(values: Any) -> None:
    """A metadata's feature_config: known fields only, each a finite number in its range
    (horizons: 1 to 50 times in [0, 10] s, increasing).

    Raises:
        ModelFileError: the first field that is not (one line).
    """
    if not isinstance(values, Mapping):
        raise ModelFileError("feature_config must be an object")
    known = {f.name for f in fields(FeatureConfig)}
    unknown = sorted(set(values) - known)
    if unknown:
        raise ModelFileError(f"feature_config has unknown fields {', '.join(unknown)}")
    horizons = values.get("horizons", list(FeatureConfig.horizons))
    if (
        not isinstance(horizons, list | tuple)
        or not 1 <= len(horizons) <= 50
        or not all(_number(t) and 0.0 <= t <= 10.0 for t in horizons)
        or any(b <= a for a, b in itertools.pairwise(horizons))
    ):
        raise ModelFileError(
            "feature_config.horizons must be 1 to 50 increasing times in [0, 10] s"
        )
    bounds = {
        "lateral_margin": (0.0, 10.0),
        "never_time": (1e-3, 1e4),
        "far_distance": (1e-3, 1e6),
        "arm_probe_distance": (1e-3, 1e4),
    }
    for name, (low, high) in bounds.items():
        if name in values and not (_number(values[name]) and low <= values[name] <= high):
            raise ModelFileError(
                f"feature_config.{name} must be a number in [{low:g}, {high:g}], "
                f"got {values[name]!r}"
            )


def check_metadata(meta: Any, format_version: int) -> None:
    """The fields of a model's metadata.json the loader uses, by type and range.

    Raises:
        ModelFileError: the first field that is missing or out of range (one line).
    """
    if not isinstance(meta, dict):
        raise ModelFileError("metadata must be a JSON object")
    needed = ("format", "feature_set", "feature_names", "model_sha256", "relevant_threshold")
    missing = [k for k in needed if k not in meta]
    if missing:
        raise ModelFileError(f"metadata lacks {', '.join(missing)}")
    if meta["format"] != format_version or isinstance(meta["format"], bool):
        raise ModelFileError(f"model format {meta['format']!r}, expected {format_version}")
    if not isinstance(meta["feature_set"], str) or meta["feature_set"] not in set(FeatureSet):
        raise ModelFileError(
            f"feature_set must be one of {', '.join(f.value for f in FeatureSet)}, "
            f"got {one_line(repr(meta['feature_set']))}"
        )
    names = meta["feature_names"]
    if (
        not isinstance(names, list)
        or not 1 <= len(names) <= MAX_FEATURES
        or not all(isinstance(n, str) and n for n in names)
    ):
        raise ModelFileError(f"feature_names must be a list of 1 to {MAX_FEATURES} names")
    if not isinstance(meta["model_sha256"], str) or not _SHA256.fullmatch(meta["model_sha256"]):
        raise ModelFileError("model_sha256 must be 64 lowercase hexadecimal digits")
    threshold = meta["relevant_threshold"]
    if not (_number(threshold) and 0.0 <= threshold <= 1e3):
        raise ModelFileError(
            f"relevant_threshold must be a number in [0, 1000] m, got {threshold!r}"
        )
    if "feature_config" in meta:
        check_feature_config(meta["feature_config"])


# ---------------------------------------------------------------------------------------------
# model.txt


def _header(lines: list[str]) -> tuple[dict[str, str], int]:
    """The key=value lines before the first tree, and the index of the first 'Tree=' line."""
    values: dict[str, str] = {}
    for k, line in enumerate(lines):
        if line.startswith("Tree="):
            return values, k
        key, sep, value = line.partition("=")
        if sep:
            values[key] = value
    raise ModelFileError("no trees (no 'Tree=' line)")


def _field(block: Mapping[str, str], key: str, count: int, tree: int) -> str:
    """A tree's field: present, exactly `count` tokens separated by single spaces."""
    text = block.get(key)
    if text is None:
        raise ModelFileError(f"tree {tree} lacks {key}")
    found = text.count(" ") + 1 if text else 0
    if found != count or (count and "  " in text):
        raise ModelFileError(f"tree {tree}: {key} has {found} values, expected {count}")
    return text


def _ints(block: Mapping[str, str], key: str, count: int, tree: int) -> np.ndarray:
    """`count` integers, parsed (their values are indices to check)."""
    text = _field(block, key, count, tree)
    if not count:
        return np.zeros(0, np.int64)
    if not _INTS.fullmatch(text):
        raise ModelFileError(f"tree {tree}: {key} holds a value that is not an integer")
    return np.fromstring(text, dtype=np.int64, sep=" ")


def _floats(block: Mapping[str, str], key: str, count: int, tree: int, finite: bool) -> str:
    """`count` decimal numbers (finite: no inf or nan): only the characters of numbers, and
    each token a number Python reads."""
    text = _field(block, key, count, tree)
    if count and not _numbers(text, finite):
        raise ModelFileError(f"tree {tree}: {key} holds a value that is not a number")
    return text


def _numbers(text: str, finite: bool) -> bool:
    if not (_FINITE_CHARS if finite else _NUMBER_CHARS).fullmatch(text):
        return False
    try:
        collections.deque(map(float, text.split(" ")), maxlen=0)  # converts each, at C speed
    except ValueError:
        return False
    return True


def _check_tree(block: Mapping[str, str], tree: int, features: int) -> None:
    """One tree's counts, array lengths, children (a tree reached from the root: every node
    and leaf exactly once) and split features."""
    # LightGBM parses the trees on several threads, where a missing field aborts the process.
    for key in ("num_leaves", "num_cat", "leaf_value"):
        if key not in block:
            raise ModelFileError(f"tree {tree} lacks {key}")
    unknown = sorted(set(block) - _TREE_FIELDS)
    if unknown:
        raise ModelFileError(f"tree {tree}: unknown field {unknown[0][:40]!r}")
    if block.get("is_linear", "0") != "0":
        raise ModelFileError(f"tree {tree}: linear trees are not supported")
    if "shrinkage" in block:
        _floats(block, "shrinkage", 1, tree, finite=True)
    try:
        leaves = int(block["num_leaves"])
        cats = int(block["num_cat"])
    except ValueError:
        raise ModelFileError(f"tree {tree}: num_leaves or num_cat is not an integer") from None
    if not 1 <= leaves <= MAX_LEAVES or not 0 <= cats < leaves:
        raise ModelFileError(f"tree {tree}: num_leaves {leaves} or num_cat {cats} out of range")
    _floats(block, "leaf_value", leaves, tree, finite=True)
    if leaves == 1:
        return
    nodes = leaves - 1
    split = _ints(block, "split_feature", nodes, tree)
    threshold = _floats(block, "threshold", nodes, tree, finite=False)
    decision = _ints(block, "decision_type", nodes, tree)
    left = _ints(block, "left_child", nodes, tree)
    right = _ints(block, "right_child", nodes, tree)
    for key in ("split_gain", "internal_value", "internal_weight", "internal_count"):
        if key in block:
            _floats(block, key, nodes, tree, finite=False)
    for key in ("leaf_weight", "leaf_count"):
        if key in block:
            _floats(block, key, leaves, tree, finite=False)
    if ((split < 0) | (split >= features)).any():
        raise ModelFileError(f"tree {tree}: a split feature is outside [0, {features})")
    if ((decision < 0) | (decision > 255)).any():
        raise ModelFileError(f"tree {tree}: a decision_type is outside [0, 255]")
    children = np.concatenate([left, right])
    if ((children < -leaves) | (children >= nodes)).any():
        raise ModelFileError(f"tree {tree}: a child index is out of range")
    # One tree from the root: every node but the root and every leaf is the child of exactly
    # one node, and a node's children come after it (as LightGBM numbers them), so that no
    # loop (LightGBM's predictor would never return) nor detached part can exist.
    parents = np.tile(np.arange(nodes), 2)
    inner = children >= 0
    if (children[inner] <= parents[inner]).any():
        raise ModelFileError(f"tree {tree}: a node's child comes before it (not a tree)")
    node_uses = np.bincount(children[inner], minlength=nodes)
    leaf_uses = np.bincount(~children[~inner], minlength=leaves)
    if node_uses[0] or (node_uses[1:] != 1).any() or (leaf_uses != 1).any():
        raise ModelFileError(f"tree {tree}: a node or leaf is not reached exactly once")
    categorical = (decision & _CATEGORICAL) != 0
    if cats or categorical.any():
        bounds = _ints(block, "cat_boundaries", cats + 1, tree)
        values = block.get("cat_threshold", "").split()
        if bounds[0] != 0 or (np.diff(bounds) < 0).any() or bounds[-1] != len(values):
            raise ModelFileError(f"tree {tree}: cat_boundaries do not match cat_threshold")
        try:
            index = np.array(threshold.split(), dtype=np.float64)[categorical]
        except ValueError:
            raise ModelFileError(f"tree {tree}: a threshold is not a number") from None
        if ((index < 0) | (index >= cats) | (index != np.round(index))).any():
            raise ModelFileError(f"tree {tree}: a categorical split names no category set")


def check_model_text(text: str, features: int) -> None:
    """The structure of a LightGBM text model, before LightGBM parses it: a single-output
    regression of `features` features whose tree sizes, counts, array lengths, children and
    split features are consistent.

    Args:
        text: The file's content.
        features: The feature count the metadata names.

    Raises:
        ModelFileError: the first inconsistency (one line).
    """
    lines = text.split("\n")
    if not lines or lines[0].strip() != "tree":
        raise ModelFileError("not a LightGBM text model (the first line is not 'tree')")
    header, first = _header(lines)
    for key, expected in (("num_class", "1"), ("num_tree_per_iteration", "1")):
        if header.get(key, "1").strip() != expected:
            raise ModelFileError(f"{key} must be {expected}, got {header.get(key)!r}")
    try:
        max_feature = int(header.get("max_feature_idx", ""))
    except ValueError:
        raise ModelFileError("max_feature_idx is missing or not an integer") from None
    if max_feature + 1 != features:
        raise ModelFileError(
            f"the model takes {max_feature + 1} features, the metadata names {features}"
        )
    if len(header.get("feature_names", "").split()) != features:
        raise ModelFileError(f"feature_names does not name {features} features")
    infos = header.get("feature_infos", "").split(" ")
    if len(infos) != features:
        raise ModelFileError(f"feature_infos does not describe {features} features")
    for info in infos:
        match = _FEATURE_INFO.fullmatch(info)
        if match is None or (info != "none" and not _numbers(" ".join(match.groups()), True)):
            raise ModelFileError(f"feature_infos holds {info[:40]!r}, not [min:max] or none")
    _check_parameters(text)
    blocks = _tree_blocks(lines[first:])
    if not 1 <= len(blocks) <= MAX_TREES:
        raise ModelFileError(f"{len(blocks)} trees, expected 1 to {MAX_TREES}")
    _check_tree_sizes(text, header, len(blocks))
    for tree, block in enumerate(blocks):
        _check_tree(block, tree, features)


def _check_parameters(text: str) -> None:
    """The 'parameters:' section, when there is one, must end and hold '[name: value]' lines
    only (LightGBM's parser crashes on a truncated or broken one)."""
    start = text.find("\nparameters:\n")
    if start < 0:
        return
    end = text.find("\nend of parameters", start)
    if end < 0 or text.find("\nend of parameters\n", start) != end:
        raise ModelFileError("a 'parameters:' section without its end line (truncated?)")
    body = text[start + len("\nparameters:\n") : end]
    for line in body.split("\n"):
        if line and not _PARAMETER.fullmatch(line):
            raise ModelFileError(f"a parameter line is not '[name: value]': {line[:40]!r}")


def _tree_blocks(lines: list[str]) -> list[dict[str, str]]:
    """The key=value maps of the trees, in order, up to 'end of trees'."""
    blocks: list[dict[str, str]] = []
    current: dict[str, str] | None = None
    for line in lines:
        if line.startswith("end of trees"):
            if line != "end of trees":
                raise ModelFileError(f"a broken 'end of trees' line: {line[:40]!r}")
            if current is not None:
                blocks.append(current)
            return blocks
        if line.startswith("Tree="):
            if current is not None:
                blocks.append(current)
            if line[len("Tree=") :].strip() != str(len(blocks)):
                raise ModelFileError(f"tree {len(blocks)} is numbered {line[5:].strip()!r}")
            current = {}
            continue
        key, sep, value = line.partition("=")
        if current is not None and line and not sep:
            raise ModelFileError(f"tree {len(blocks)}: a line is not key=value: {line[:40]!r}")
        if sep and current is not None:
            if key in current:
                raise ModelFileError(f"tree {len(blocks)} repeats {key}")
            current[key] = value
    raise ModelFileError("no 'end of trees' line (truncated?)")


def _check_tree_sizes(text: str, header: Mapping[str, str], trees: int) -> None:
    """LightGBM jumps to each tree by the header's tree_sizes [bytes]: each must land on
    'Tree=i', and the last one on 'end of trees'."""
    if "tree_sizes" not in header:
        return
    try:
        sizes = [int(s) for s in header["tree_sizes"].split()]
    except ValueError:
        raise ModelFileError("tree_sizes holds a value that is not an integer") from None
    if len(sizes) != trees or any(s <= 0 for s in sizes):
        raise ModelFileError(f"tree_sizes lists {len(sizes)} sizes for {trees} trees")
    data = text.encode()
    offset = data.find(b"\nTree=0") + 1
    for tree, size in enumerate(sizes):
        if not data.startswith(f"Tree={tree}".encode(), offset):
            raise ModelFileError(f"tree_sizes does not lead to tree {tree}")
        offset += size
    if not data.startswith(b"end of trees", offset):
        raise ModelFileError("tree_sizes does not lead to 'end of trees'")


def read_model_text(path: Path, sha256: str, features: int) -> None:
    """Checks a model.txt by content before any parser sees it: its size, its SHA-256 against
    the metadata's, then its structure (check_model_text).

    Raises:
        ModelFileError: one line naming the file and what is wrong.
    """
    try:
        size = path.stat().st_size
        if size > MAX_MODEL_BYTES:
            raise ModelFileError(f"{path}: {size} bytes, larger than {MAX_MODEL_BYTES}")
        data = path.read_bytes()
    except OSError as e:
        raise ModelFileError(f"{path}: unreadable ({e.strerror or e})") from None
    if hashlib.sha256(data).hexdigest() != sha256:
        raise ModelFileError(
            f"{path}: the model file does not match its metadata (SHA-256 differs)"
        )
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError:
        raise ModelFileError(f"{path}: corrupt LightGBM model: not UTF-8 text") from None
    try:
        check_model_text(text, features)
    except ModelFileError as e:
        raise ModelFileError(f"{path}: corrupt LightGBM model: {e}") from None


# ---------------------------------------------------------------------------------------------
# probe.npz


def read_probe(path: Path, features: int) -> tuple[np.ndarray, np.ndarray]:
    """The probe rows and LightGBM's predictions of them, checked before they are read:
    a zip of two float64 arrays, features (P, F) and predictions (P,), P <= MAX_PROBE_ROWS,
    whose headers' sizes fit in the members.

    Raises:
        ModelFileError: one line naming the file and what is wrong.
    """
    try:
        with zipfile.ZipFile(path) as archive:
            names = set(archive.namelist())
            if names != {"features.npy", "predictions.npy"}:
                raise ModelFileError("expected the arrays features and predictions")
            arrays = {}
            for name in ("features", "predictions"):
                info = archive.getinfo(f"{name}.npy")
                with archive.open(info) as f:
                    version = np.lib.format.read_magic(f)
                    if version == (1, 0):
                        shape, fortran, dtype = np.lib.format.read_array_header_1_0(f)
                    elif version == (2, 0):
                        shape, fortran, dtype = np.lib.format.read_array_header_2_0(f)
                    else:
                        raise ModelFileError(f"{name}: unknown .npy version {version}")
                    ndim = 2 if name == "features" else 1
                    if dtype != np.float64 or len(shape) != ndim or fortran:
                        raise ModelFileError(f"{name}: expected {ndim}-d float64 (C order)")
                    if shape[0] > MAX_PROBE_ROWS or math.prod(shape) * 8 > info.file_size:
                        raise ModelFileError(f"{name}: shape {shape} is too large for the file")
                with archive.open(info) as f:  # read_array reads the header again
                    arrays[name] = np.lib.format.read_array(f, allow_pickle=False)
    except ModelFileError as e:
        raise ModelFileError(f"{path}: corrupt probe rows: {e}") from None
    except (OSError, ValueError, EOFError, zipfile.BadZipFile, KeyError) as e:
        raise ModelFileError(f"{path}: corrupt probe rows: {one_line(e)}") from None
    x, y = arrays["features"], arrays["predictions"]
    if x.shape[1] != features or len(x) != len(y) or not np.isfinite(y).all():
        raise ModelFileError(
            f"{path}: corrupt probe rows: expected ({len(y)}, {features}) features and finite "
            "predictions"
        )
    return x, y


# ---------------------------------------------------------------------------------------------
# compiled trees


def record_path(compiled: Path) -> Path:
    """Where the record of a compiled file is kept: beside it, `<name>.json`."""
    return compiled.with_name(compiled.name + ".json")


def record_compiled(compiled: Path, model_sha256: str) -> None:
    """Records a compiled file's size, SHA-256 and model (right after compiling it)."""
    record = {
        "bytes": compiled.stat().st_size,
        "sha256": file_sha256(compiled),
        "model_sha256": model_sha256,
    }
    target = record_path(compiled)
    tmp = target.with_name(f".{target.name}.tmp")
    tmp.write_text(json.dumps(record) + "\n")
    tmp.replace(target)


def compiled_is_trusted(compiled: Path, model_sha256: str) -> bool:
    """Whether a compiled file is the one compiled for this model (its record matches: size,
    SHA-256, model): only then may it be loaded into the process."""
    try:
        record = json.loads(record_path(compiled).read_text())
        if not isinstance(record, dict) or record.get("model_sha256") != model_sha256:
            return False
        if compiled.stat().st_size != record.get("bytes"):
            return False
        return file_sha256(compiled) == record.get("sha256")
    except (OSError, ValueError):
        return False


def remove_compiled(compiled: Path) -> None:
    """Deletes a compiled file and its record (a damaged one, before rebuilding it)."""
    for path in (compiled, record_path(compiled)):
        path.unlink(missing_ok=True)


# ---------------------------------------------------------------------------------------------
# JSON output


def json_safe(value: Any) -> Any:
    """A value with every non-finite float (undefined metric) replaced by None (JSON null),
    numpy scalars as Python numbers."""
    if isinstance(value, Mapping):
        return {str(k): json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_safe(v) for v in value]
    if isinstance(value, np.generic):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value
