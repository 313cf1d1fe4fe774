"""Damaged model directories and hostile output paths: real models (a tiny LightGBM training
run on a learnable relation, compiled by lleaves) damaged on disk, and the CLIs run as
subprocesses (a damaged file must never kill a process with a signal)."""

from __future__ import annotations

import contextlib
import hashlib
import importlib
import io
import json
import random
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from model import DataError, LabelledData, LightGBMConfig, ModelError, RelevanceModel, TrainConfig
from model.features import PAPER_FEATURES
from model.files import check_model_text, compiled_is_trusted, json_safe
from model.inference import compile_model
from model.train import save_model, train_model

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "fig1_confounding_two_cars.json"


def run(module: str, *args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", module, *args], capture_output=True, text=True, timeout=300
    )


def call(module: str, *args: str) -> subprocess.CompletedProcess[str]:
    """A CLI run in this process (exit code, stdout, stderr), where no crash is at stake."""
    main = importlib.import_module(module).main
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        try:
            code = main(list(args))
        except SystemExit as e:
            code = e.code
    return subprocess.CompletedProcess([module, *args], code, out.getvalue(), err.getvalue())


def assert_one_line_error(done: subprocess.CompletedProcess[str], *words: str) -> None:
    assert done.returncode == 2, (done.returncode, done.stderr)
    assert done.stdout == ""
    assert done.stderr.startswith("error: ") and done.stderr.count("\n") == 1, done.stderr
    for word in words:
        assert word in done.stderr, done.stderr


def learnable(n_scenarios: int, seed: int, constant: float | None = None) -> LabelledData:
    """The paper's columns with relevance 3 m on side 1 within 30 m, else 0 (or a constant)."""
    rng = np.random.default_rng(seed)
    n = n_scenarios * 4
    col = {name: k for k, name in enumerate(PAPER_FEATURES)}
    x = np.zeros((n, len(PAPER_FEATURES)))
    x[:, col["obj_initial_distance"]] = rng.uniform(0, 80, n)
    x[:, col["obj_initial_angle"]] = rng.integers(0, 3, n)
    x[:, col["ego_speed"]] = np.repeat(rng.uniform(0, 14, n_scenarios), 4)
    x[:, col["ego_distance"]] = np.repeat(15.0 + 0.01 * np.arange(n_scenarios), 4)
    hit = (x[:, col["obj_initial_angle"]] == 1) & (x[:, col["obj_initial_distance"]] < 30)
    y = np.where(hit, 3.0, 0.0) if constant is None else np.full(n, constant)
    return LabelledData(
        features=x,
        names=PAPER_FEATURES,
        relevance=y,
        scenario_id=np.repeat(np.arange(n_scenarios), 4),
        object_id=np.arange(n).astype(str),
        ego_side=np.zeros(n),
        obj_side=x[:, col["obj_initial_angle"]],
        ego_speed=x[:, col["ego_speed"]],
        source="dataset",
        manifest=None,
    )


def write_csv(path: Path, data: LabelledData) -> Path:
    rows = np.column_stack([data.features, data.relevance])
    header = ",".join([*PAPER_FEATURES, "relevance"])
    np.savetxt(path, rows, delimiter=",", header=header, comments="", fmt="%.6f")
    return path


def train_tiny(out: Path, seed: int, trees: int) -> Path:
    data = learnable(150, seed)
    config = TrainConfig(lightgbm=LightGBMConfig(max_rounds=trees), seed=seed)
    save_model(out, data, config, train_model(data, config), out)
    return out


@pytest.fixture(scope="module")
def compiled_model(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A tiny real model (paper features, <= 40 trees) with its trees compiled (plain)."""
    out = train_tiny(tmp_path_factory.mktemp("tiny") / "model", seed=0, trees=40)
    compile_model(out, inline=False)
    return out


@pytest.fixture(scope="module")
def other_compiled(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The compiled trees of another tiny model (another seed and tree count)."""
    out = train_tiny(tmp_path_factory.mktemp("other") / "model", seed=5, trees=15)
    return compile_model(out, inline=False)


@pytest.fixture(scope="module")
def csv_data(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return write_csv(tmp_path_factory.mktemp("csv") / "data.csv", learnable(40, seed=9))


def copy(model_dir: Path, tmp_path: Path) -> Path:
    target = tmp_path / "model"
    shutil.copytree(model_dir, target)
    return target


def so_file(folder: Path) -> Path:
    (path,) = folder.glob("compiled-*.so")
    return path


def update_hash(folder: Path) -> None:
    """Re-records model.txt's SHA-256 in the metadata (an edit that also fixed the hash)."""
    meta = json.loads((folder / "metadata.json").read_text())
    meta["model_sha256"] = hashlib.sha256((folder / "model.txt").read_bytes()).hexdigest()
    (folder / "metadata.json").write_text(json.dumps(meta))


# ---------------------------------------------------------------------------------------------
# Compiled trees


@pytest.mark.parametrize("damage", ["truncated", "random_bytes", "foreign_so", "other_model"])
def test_damaged_compiled_trees_are_rebuilt_never_loaded(
    damage: str,
    compiled_model: Path,
    other_compiled: Path,
    csv_data: Path,
    tmp_path: Path,
) -> None:
    folder = copy(compiled_model, tmp_path)
    path = so_file(folder)
    good = path.read_bytes()
    sha = json.loads((folder / "metadata.json").read_text())["model_sha256"]
    assert compiled_is_trusted(path, sha)
    if damage == "truncated":
        path.write_bytes(good[: len(good) // 3])
    elif damage == "random_bytes":
        path.write_bytes(random.Random(0).randbytes(len(good)))
    elif damage == "foreign_so":  # a real shared object: the planner's C extension
        import planner._kernels

        shutil.copyfile(planner._kernels.__file__, path)
    else:
        shutil.copyfile(other_compiled, path)
    assert not compiled_is_trusted(path, sha)
    reference = RelevanceModel.load(compiled_model, use_compiled=False)
    x = np.load(folder / "probe.npz")["features"]
    if damage in ("truncated", "foreign_so"):  # in a subprocess: no signal, the same numbers
        done = run("model.evaluate", "--model", str(folder), "--data", str(csv_data))
        assert done.returncode == 0, done.stderr
        assert done.stderr == ""
        expected = call("model.evaluate", "--model", str(compiled_model), "--data", str(csv_data))
        assert json.loads(done.stdout) == json.loads(expected.stdout)
    model = RelevanceModel.load(folder)
    assert model.compiled
    assert compiled_is_trusted(path, sha)  # rebuilt and recorded
    np.testing.assert_allclose(model.predict_features(x), reference.predict_features(x), atol=1e-9)


# ---------------------------------------------------------------------------------------------
# model.txt


def test_an_edited_model_file_is_refused_by_its_hash(compiled_model: Path, tmp_path: Path) -> None:
    folder = copy(compiled_model, tmp_path)
    text = (folder / "model.txt").read_text()
    (folder / "model.txt").write_text(text.replace("leaf_value=", "leaf_value=1", 1))
    with pytest.raises(ModelError, match="does not match its metadata"):
        RelevanceModel.load(folder)


def _edits(text: str) -> dict[str, str]:
    """Edits of a LightGBM text model each of which crashes (SIGSEGV, SIGABRT) or hangs
    LightGBM 4's own parser or predictor when the metadata's hash is updated to match."""
    sizes = next(line for line in text.split("\n") if line.startswith("tree_sizes="))
    first = sizes.split("=")[1].split()[0]
    params = text.index("\nparameters:\n")
    tree0 = text.index("Tree=0")
    left = text.index("left_child=", tree0)
    left_end = text.index("\n", left)
    return {
        "truncated_in_parameters": text[: params + 60],
        "truncated_in_trees": text[: tree0 + 120],
        "tree_sizes": text.replace(sizes, sizes.replace(first, str(int(first) // 2), 1), 1),
        "num_leaves": text.replace("num_leaves=", "num_leaves=9", 1),
        "child_loop": text[:left] + "left_child=0" + text[left + len("left_child=") + 1 :],
        "child_out_of_range": text[:left] + "left_child=" + " 999" * 3 + text[left_end:],
        "broken_parameter_line": text[: params + 20] + "\n" + text[params + 21 :],
    }


@pytest.mark.parametrize(
    "edit",
    [
        "truncated_in_parameters",
        "truncated_in_trees",
        "tree_sizes",
        "num_leaves",
        "child_loop",
        "child_out_of_range",
        "broken_parameter_line",
    ],
)
def test_an_edited_model_file_with_its_hash_updated_is_refused_before_lightgbm(
    edit: str, compiled_model: Path, tmp_path: Path
) -> None:
    folder = copy(compiled_model, tmp_path)
    (folder / "model.txt").write_text(_edits((folder / "model.txt").read_text())[edit])
    update_hash(folder)
    with pytest.raises(ModelError, match="corrupt LightGBM model") as info:
        RelevanceModel.load(folder)
    assert "\n" not in str(info.value)
    with pytest.raises(ModelError, match="corrupt LightGBM model"):
        compile_model(folder, inline=False)


def test_the_cli_refuses_an_edited_model_with_one_line(
    compiled_model: Path, csv_data: Path, tmp_path: Path
) -> None:
    folder = copy(compiled_model, tmp_path)
    text = (folder / "model.txt").read_text()
    (folder / "model.txt").write_text(_edits(text)["truncated_in_parameters"])
    update_hash(folder)
    done = run("model.evaluate", "--model", str(folder), "--data", str(csv_data))
    assert_one_line_error(done, "corrupt LightGBM model", "truncated")


def test_seeded_mutants_are_refused_or_parse_safely(compiled_model: Path, tmp_path: Path) -> None:
    """300 seeded mutants of a real model (truncations, byte changes, deleted and repeated
    lines): each is refused by the check or is a file LightGBM loads and predicts with, in one
    subprocess that must end normally (no signal, no hang)."""
    text = (compiled_model / "model.txt").read_text()
    features = len(PAPER_FEATURES)
    rng = random.Random(21)
    lines = text.split("\n")
    accepted = []
    for k in range(300):
        kind = k % 4
        if kind == 0:
            mutant = text[: rng.randrange(len(text))]
        elif kind == 1:
            i = rng.randrange(len(text))
            mutant = text[:i] + rng.choice("0123456789-=. \n[]:") + text[i + 1 :]
        elif kind == 2:
            i = rng.randrange(len(lines))
            mutant = "\n".join(lines[:i] + lines[i + 1 :])
        else:
            i = rng.randrange(len(lines))
            mutant = "\n".join(lines[: i + 1] + lines[i:])
        try:
            check_model_text(mutant, features)
        except ValueError:
            continue
        path = tmp_path / f"mutant-{k}.txt"
        path.write_text(mutant)
        accepted.append(str(path))
    assert 10 < len(accepted) < 250  # many refused, and harmless changes accepted
    script = (
        "import sys, numpy as np, lightgbm as lgb\n"
        f"x = np.random.default_rng(0).normal(size=(50, {features}))\n"
        "for path in sys.argv[1:]:\n"
        "    try:\n"
        "        lgb.Booster(model_file=path).predict(x)\n"
        "    except (lgb.basic.LightGBMError, ValueError):\n"
        "        pass\n"
        "    print(path, flush=True)\n"
        "print('done')\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", script, *accepted], capture_output=True, text=True, timeout=120
    )
    last = done.stdout.split()[-1:]  # the mutant that killed it, when one did
    assert done.returncode == 0 and last == ["done"], (done.returncode, last)


# ---------------------------------------------------------------------------------------------
# metadata.json and probe.npz


@pytest.mark.parametrize(
    ("field", "value", "words"),
    [
        ("feature_names", "abc", "feature_names"),
        ("feature_names", [1, 2], "feature_names"),
        ("relevant_threshold", "x", "relevant_threshold"),
        ("relevant_threshold", float("nan"), "relevant_threshold"),
        ("relevant_threshold", -1.0, "relevant_threshold"),
        ("relevant_threshold", True, "relevant_threshold"),
        ("format", "1", "format"),
        ("model_sha256", 5, "model_sha256"),
        ("feature_set", ["paper"], "feature_set"),
        ("feature_config", {"horizons": [1e9]}, "horizons"),
        ("feature_config", {"bogus": 1}, "bogus"),
        ("feature_config", {"lateral_margin": "x"}, "lateral_margin"),
        ("feature_config", [], "feature_config"),
    ],
)
def test_bad_metadata_fields_get_one_line(
    field: str, value: object, words: str, compiled_model: Path, tmp_path: Path
) -> None:
    folder = copy(compiled_model, tmp_path)
    meta = json.loads((folder / "metadata.json").read_text())
    meta[field] = value
    (folder / "metadata.json").write_text(json.dumps(meta))
    with pytest.raises(ModelError, match=words) as info:
        RelevanceModel.load(folder)
    assert "\n" not in str(info.value)


def test_metadata_that_is_not_json_text_gets_one_line(compiled_model: Path, tmp_path: Path) -> None:
    folder = copy(compiled_model, tmp_path)
    (folder / "metadata.json").write_bytes(b"\xff\xfe{" + b"[" * 100_000)
    with pytest.raises(ModelError, match="corrupt metadata"):
        RelevanceModel.load(folder)
    (folder / "metadata.json").write_text("[" * 100_000)
    with pytest.raises(ModelError, match="corrupt metadata"):
        RelevanceModel.load(folder)


@pytest.mark.parametrize("damage", ["truncated", "random_bytes", "huge_header", "columns"])
def test_a_damaged_probe_gets_one_line(
    damage: str, compiled_model: Path, csv_data: Path, tmp_path: Path
) -> None:
    folder = copy(compiled_model, tmp_path)
    probe = folder / "probe.npz"
    data = probe.read_bytes()
    if damage == "truncated":
        probe.write_bytes(data[: len(data) // 2])
    elif damage == "random_bytes":
        probe.write_bytes(random.Random(1).randbytes(len(data)))
    elif damage == "huge_header":  # a header claiming 10^12 rows: nothing may be allocated
        raw = json.dumps({"descr": "<f8", "fortran_order": False, "shape": (10**12, 12)})
        header = raw.replace('"', "'").replace("[", "(").replace("]", ")").encode()
        header += b" " * (-(len(header) + 11) % 64) + b"\n"
        member = b"\x93NUMPY\x01\x00" + len(header).to_bytes(2, "little") + header + b"\0" * 64
        import zipfile

        with zipfile.ZipFile(probe, "w") as z:
            z.writestr("features.npy", member)
            z.writestr("predictions.npy", member)
    else:
        np.savez(probe, features=np.zeros((3, 5)), predictions=np.zeros(3))
    with pytest.raises(ModelError, match="corrupt probe rows") as info:
        RelevanceModel.load(folder)
    assert "\n" not in str(info.value)
    if damage == "truncated":
        done = call("model.evaluate", "--model", str(folder), "--data", str(csv_data))
        assert_one_line_error(done, "probe")


# ---------------------------------------------------------------------------------------------
# Labels and JSON


def test_training_refuses_nan_or_constant_labels(tmp_path: Path) -> None:
    for constant, words in ((float("nan"), "NaN or infinite"), (0.0, "nothing to learn")):
        with pytest.raises(DataError, match=words):
            train_model(learnable(30, 0, constant=constant), TrainConfig())
    csv = write_csv(tmp_path / "constant.csv", learnable(30, 0, constant=0.5))
    done = call("model.train", "--data", str(csv), "--out", str(tmp_path / "m"), "--no-compile")
    assert_one_line_error(done, "nothing to learn")
    assert not (tmp_path / "m").exists()


def test_evaluate_prints_null_for_undefined_metrics(compiled_model: Path, tmp_path: Path) -> None:
    csv = write_csv(tmp_path / "constant.csv", learnable(10, 3, constant=0.0))
    done = call("model.evaluate", "--model", str(compiled_model), "--data", str(csv))
    assert done.returncode == 0, done.stderr

    def refuse(name: str) -> None:
        raise AssertionError(f"not JSON: {name}")

    out = json.loads(done.stdout, parse_constant=refuse)
    assert out["r2"] is None  # constant labels: R^2 undefined
    assert out["n"] == 40 and out["rmse"] >= 0.0
    assert json_safe({"a": [np.float64("nan"), np.inf, 1.5]}) == {"a": [None, None, 1.5]}


# ---------------------------------------------------------------------------------------------
# Output paths


def _sys_folder() -> Path:
    """A folder nobody may write in, even root (/sys is mounted read-only)."""
    folder = Path("/sys")
    try:
        (folder / "relevance-write-test").mkdir()
    except OSError:
        return folder
    pytest.skip("/sys is writable here")


def test_train_checks_its_output_before_any_work(csv_data: Path, tmp_path: Path) -> None:
    a_file = tmp_path / "file.txt"
    a_file.write_text("x")
    for out, words in (
        (a_file, "not a directory"),
        (a_file / "sub", "is a file"),
        (_sys_folder() / "model", "cannot write"),
    ):
        done = call("model.train", "--data", str(csv_data), "--out", str(out), "--no-compile")
        assert_one_line_error(done, str(out), words)


def test_evaluate_checks_predictions_before_any_work(
    compiled_model: Path, csv_data: Path, tmp_path: Path
) -> None:
    args = ["--model", str(compiled_model), "--data", str(csv_data), "--predictions"]
    done = call("model.evaluate", *args, str(tmp_path))
    assert_one_line_error(done, "--predictions", "is a directory")
    done = call("model.evaluate", *args, str(_sys_folder() / "p.parquet"))
    assert_one_line_error(done, "cannot write")


def test_heatmap_paths_and_grid_size_are_checked(compiled_model: Path, tmp_path: Path) -> None:
    base = [str(EXAMPLE), "--model", str(compiled_model)]
    assert_one_line_error(call("model.heatmap", *base, "--out", str(tmp_path)), "is a directory")
    done = call("model.heatmap", *base, "--out", str(tmp_path / "a.png"), "--extent", "1e9")
    assert_one_line_error(done, "cells, at most 4,000,000")
    done = call("model.heatmap", *base, "--out", "x.png", "--cell", "0.01", "--extent", "2000")
    assert_one_line_error(done, "cells, at most 4,000,000")
    done = call("model.heatmap", *base, "--out", str(tmp_path / "a.xyz"))
    assert_one_line_error(done, "cannot write .xyz")
    done = call("model.heatmap", *base, "--out", str(tmp_path / "a.png"), "--cell", "abc")
    assert_one_line_error(done, "--cell")
    # A name without a suffix: matplotlib writes NAME.png, and that is the path reported.
    grid = ["--grid", str(tmp_path / "g")]
    done = call("model.heatmap", *base, "--out", str(tmp_path / "plain"), *grid)
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    assert out["png"] == str(tmp_path / "plain.png") and Path(out["png"]).is_file()
    assert out["grid"] == str(tmp_path / "g.npz") and Path(out["grid"]).is_file()
