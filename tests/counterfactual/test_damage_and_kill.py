"""Damaged shards and killed runs: real datasets of the built-in map (libsumo, the planner),
damaged on disk or killed with SIGKILL and SIGINT as a user would, then resumed."""

from __future__ import annotations

import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from counterfactual import DatasetError, GenerateConfig, read_dataset
from counterfactual.dataset import generate_dataset
from counterfactual.files import SHARDS_KEY
from counterfactual.shards import MANIFEST, METADATA_KEY, shard_path

# 24 scenarios in runs of 2: twelve units, a few seconds a run, enough that every interrupted
# run of the kill test leaves units for the next on a fast machine too.
SCENARIOS, PER_RUN, SEED = 24, 2, 3
ARGS = ["--scenarios", str(SCENARIOS), "--scenarios-per-run", str(PER_RUN), "--seed", str(SEED)]


def generate(*args: str, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "counterfactual.generate", *args, "--no-progress"],
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def assert_one_line_error(done: subprocess.CompletedProcess[str], code: int, *words: str) -> None:
    assert done.returncode == code, (done.returncode, done.stderr)
    assert done.stdout == ""
    assert done.stderr.startswith("error: ") and done.stderr.count("\n") == 1, done.stderr
    for word in words:
        assert word in done.stderr, done.stderr


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The dataset of an uninterrupted run (two workers)."""
    out = tmp_path_factory.mktemp("reference") / "dataset"
    config = GenerateConfig(scenarios=SCENARIOS, seed=SEED, scenarios_per_run=PER_RUN)
    generate_dataset(config, out, workers=2, progress=False)
    return out


def test_the_manifest_records_every_shard(reference: Path) -> None:
    manifest = json.loads((reference / MANIFEST).read_text())
    records = manifest[SHARDS_KEY]
    assert sorted(records) == [f"part-{u:05d}.parquet" for u in range(SCENARIOS // PER_RUN)]
    for name, record in records.items():
        path = reference / "shards" / name
        assert record["rows"] == pq.read_metadata(path).num_rows
        assert record["bytes"] == path.stat().st_size and len(record["sha256"]) == 64
    assert sum(r["rows"] for r in records.values()) == manifest["counts"]["rows"]


def test_damaged_shards_are_regenerated_on_resume(reference: Path, tmp_path: Path) -> None:
    out = tmp_path / "dataset"
    shutil.copytree(reference, out)
    truncated, scrambled, missing_label, unrecorded = (shard_path(out, u) for u in (1, 3, 0, 4))
    data = truncated.read_bytes()
    truncated.write_bytes(data[: len(data) // 2])
    scrambled.write_bytes(random.Random(0).randbytes(scrambled.stat().st_size))
    table = pq.read_table(missing_label)
    pq.write_table(table.drop(["relevance"]), missing_label)  # keeps the shard's metadata
    manifest = json.loads((out / MANIFEST).read_text())
    del manifest[SHARDS_KEY][unrecorded.name]  # killed between its rename and the manifest
    (out / MANIFEST).write_text(json.dumps(manifest))

    # Reading it: one line, naming the shard (never a schema dump or a traceback).
    from model import DataError, load_data

    with pytest.raises(DataError, match="damaged") as info:
        load_data(out, "paper")
    assert "\n" not in str(info.value)
    for shard in (truncated, scrambled):
        shard.rename(shard.with_suffix(".aside"))
    with pytest.raises(DatasetError, match="missing column relevance") as raised:
        read_dataset(out)
    assert "\n" not in str(raised.value) and len(str(raised.value)) < 300
    for shard in (truncated, scrambled):
        shard.with_suffix(".aside").rename(shard)

    config = GenerateConfig(scenarios=SCENARIOS, seed=SEED, scenarios_per_run=PER_RUN)
    resumed = generate_dataset(config, out, workers=1, progress=False)
    regenerated = resumed["last_invocation"]["damaged_shards_regenerated"]
    assert sorted(line.split(":")[0] for line in regenerated) == sorted(
        p.name for p in (truncated, scrambled, missing_label)
    )
    assert resumed["last_invocation"]["units_run"] == 3  # the unrecorded valid shard is kept
    assert read_dataset(out).equals(read_dataset(reference))
    # Every shard recorded again (the files differ from the reference's in their timings).
    rows = {n: r["rows"] for n, r in resumed[SHARDS_KEY].items()}
    ref = json.loads((reference / MANIFEST).read_text())[SHARDS_KEY]
    assert rows == {n: r["rows"] for n, r in ref.items()}


def test_an_unrecorded_shard_that_lies_about_its_rows_is_regenerated(
    reference: Path, tmp_path: Path
) -> None:
    out = tmp_path / "dataset"
    shutil.copytree(reference, out)
    path = shard_path(out, 2)
    table = pq.read_table(path)
    metadata = table.schema.metadata[METADATA_KEY]
    pq.write_table(table.slice(0, 5).replace_schema_metadata({METADATA_KEY: metadata}), path)
    manifest = json.loads((out / MANIFEST).read_text())
    del manifest[SHARDS_KEY][path.name]
    (out / MANIFEST).write_text(json.dumps(manifest))
    config = GenerateConfig(scenarios=SCENARIOS, seed=SEED, scenarios_per_run=PER_RUN)
    resumed = generate_dataset(config, out, workers=1, progress=False)
    (line,) = resumed["last_invocation"]["damaged_shards_regenerated"]
    assert line.startswith(path.name) and "5 rows" in line
    assert read_dataset(out).equals(read_dataset(reference))


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--scenarios", str(10**12)], "scenarios must be in [1, 10000000]"),
        (["--scenarios", "1e12"], "--scenarios"),
        (["--scenarios", "4", "--scenarios-per-run", str(10**6)], "scenarios_per_run"),
        (["--scenarios", "4", "--workers", str(10**6)], "--workers"),
        (["--scenarios", "4", "--bogus"], "unrecognized arguments"),
    ],
)
def test_bad_numbers_get_one_line(args: list[str], words: str, tmp_path: Path) -> None:
    done = generate(*args, "--seed", "0", "--out", str(tmp_path / "d"))
    assert_one_line_error(done, 2, words)
    assert not (tmp_path / "d").exists()


def test_an_output_that_cannot_be_a_directory_gets_one_line(tmp_path: Path) -> None:
    a_file = tmp_path / "file"
    a_file.write_text("x")
    for out, words in ((a_file, "not a directory"), (a_file / "d", "is a file")):
        done = generate("--scenarios", "2", "--seed", "0", "--out", str(out))
        assert_one_line_error(done, 2, str(out), words)


# ---------------------------------------------------------------------------------------------
# Killed runs


def _parents() -> dict[int, int]:
    """{pid: parent pid} of every live (not zombie) process, from /proc."""
    out = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
        except OSError:
            continue
        fields = stat[stat.rindex(")") + 2 :].split()
        if fields[0] != "Z":
            out[int(entry.name)] = int(fields[1])
    return out


def _descendants(pid: int) -> set[int]:
    parents = _parents()
    found: set[int] = set()
    frontier = {pid}
    while frontier:
        children = {p for p, parent in parents.items() if parent in frontier} - found
        found |= children
        frontier = children
    return found


def _shards(out: Path) -> int:
    folder = out / "shards"
    return len(list(folder.glob("part-*.parquet"))) if folder.is_dir() else 0


def _foreground_signals() -> None:
    """In the child before exec: Ctrl-C as a terminal's foreground job gets it. (A job a
    non-interactive shell starts in the background inherits SIGINT ignored, and so would
    generate, when the test suite runs that way.)"""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _interrupt(out: Path, sig: int, new: int) -> tuple[int, set[int], int]:
    """Starts (or resumes) generate, waits until it runs two workers and has written `new`
    shards of its own, sends `sig`.

    Returns:
        (its exit code, the processes it had started, shards when the signal was sent).
    """
    when = _shards(out) + new
    cmd = [sys.executable, "-m", "counterfactual.generate", *ARGS, "--workers", "2"]
    proc = subprocess.Popen(
        [*cmd, "--out", str(out), "--no-progress"],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
        preexec_fn=_foreground_signals,
    )
    deadline = time.monotonic() + 240
    children: set[int] = set()
    while time.monotonic() < deadline and proc.poll() is None:
        children |= _descendants(proc.pid)
        if len(children) >= 2 and _shards(out) >= when:
            break
        time.sleep(0.05)
    assert proc.poll() is None, f"generate ended before the signal: {proc.stderr.read()}"
    shards = _shards(out)
    if sig == signal.SIGINT:  # Ctrl-C: the terminal signals the whole foreground group
        os.killpg(proc.pid, signal.SIGINT)
    else:
        proc.kill()
    _, stderr = proc.communicate(timeout=60)
    if sig == signal.SIGINT:
        assert proc.returncode == 130 and stderr.count("\n") == 1, stderr
        assert "interrupted" in stderr and "resume" in stderr
    return proc.returncode, children, shards


def _wait_gone(pids: set[int], seconds: float) -> set[int]:
    deadline = time.monotonic() + seconds
    alive = pids & set(_parents())
    while alive and time.monotonic() < deadline:
        time.sleep(0.1)
        alive = pids & set(_parents())
    return alive


@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs Linux's /proc")
def test_kill_9_at_three_moments_and_ctrl_c_lose_nothing_and_leave_nothing(
    reference: Path, tmp_path: Path
) -> None:
    out = tmp_path / "dataset"
    # Each moment counts the shards the run itself writes, and each run leaves units for the
    # next (a signal after the last unit would find the run finished on a busy machine).
    moments = [
        (signal.SIGKILL, 0),  # workers running, no shard yet
        (signal.SIGINT, 1),  # Ctrl-C after the first shard
        (signal.SIGKILL, 1),  # after the first shard of a resumed run
        (signal.SIGKILL, 1),  # again, half-way or more
    ]
    kept = 0
    for sig, when in moments:
        code, children, shards = _interrupt(out, sig, when)
        assert code != 0
        assert shards >= kept  # finished shards are never lost
        kept = _shards(out)
        assert len(children) >= 2  # the workers (and the resource tracker)
        left = _wait_gone(children, 5.0)
        assert not left, f"alive 5 s after {signal.Signals(sig).name}: {sorted(left)}"
    done = generate(*ARGS, "--workers", "2", "--out", str(out))
    assert done.returncode == 0, done.stderr
    assert read_dataset(out).equals(read_dataset(reference))  # 0 rows lost, duplicated or other
    manifest = json.loads((out / MANIFEST).read_text())
    assert manifest["status"] == "complete"
    ref = json.loads((reference / MANIFEST).read_text())
    assert sorted(manifest[SHARDS_KEY]) == sorted(ref[SHARDS_KEY])


def test_every_scenario_failing_exits_1_with_one_line(tmp_path: Path) -> None:
    """A T whose arms are 8 m long: no ego can be placed 10-50 m before its centre."""
    netconvert = shutil.which("netconvert", path=str(Path(sys.executable).parent))
    if netconvert is None:
        pytest.skip("netconvert is not installed")
    nodes = [("C", 0, 0, "priority"), ("W", -8, 0, "dead_end"), ("E", 8, 0, "dead_end")]
    nodes.append(("N", 0, 8, "dead_end"))
    (tmp_path / "t.nod.xml").write_text(
        "<nodes>"
        + "".join(f'<node id="{n}" x="{x}" y="{y}" type="{t}"/>' for n, x, y, t in nodes)
        + "</nodes>"
    )
    edges = [f"{a}{b}" for arm in "WEN" for a, b in ((arm, "C"), ("C", arm))]
    (tmp_path / "t.edg.xml").write_text(
        "<edges>"
        + "".join(f'<edge id="{e}" from="{e[0]}" to="{e[1]}" speed="13.89"/>' for e in edges)
        + "</edges>"
    )
    args = ["--node-files", "t.nod.xml", "--edge-files", "t.edg.xml", "-o", "t.net.xml"]
    subprocess.run([netconvert, *args], cwd=tmp_path, check=True, capture_output=True)
    out = tmp_path / "d"
    done = generate(
        "--map",
        str(tmp_path / "t.net.xml"),
        "--scenarios",
        "2",
        "--seed",
        "0",
        "--workers",
        "1",
        "--out",
        str(out),
    )
    assert_one_line_error(done, 1, "all 2 scenarios failed", "stage ego")
    assert json.loads((out / MANIFEST).read_text())["counts"]["failed"] == 2
