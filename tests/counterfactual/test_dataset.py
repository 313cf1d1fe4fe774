"""The causal dataset: schema, counts, consistency with SUMO, seeding, resumption, executors."""

from __future__ import annotations

import dataclasses
import json
import math
import os
import shutil
import signal
import subprocess
import sys
import time
from collections import defaultdict
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pytest
from cf_support import SMALL, by_definition, cli_args, exit_on_unit_one

from counterfactual import DatasetError, EgoConfig, GenerateConfig, TrafficConfig
from counterfactual.dataset import (
    WorkerError,
    WorkUnit,
    generate_dataset,
    labeller_code_sha256,
    local_executor,
    scenarios_from_table,
    work_units,
)
from counterfactual.generate import map_argument
from counterfactual.shards import SCHEMA, read_dataset, shard_path
from planner.lanemap import LaneMap

AREA_KM2 = 0.304 * 0.600  # the built-in map's bounding box


@pytest.fixture(scope="module")
def rows(small_dataset: Path) -> pa.Table:
    return read_dataset(small_dataset)


@pytest.fixture(scope="module")
def columns(rows: pa.Table) -> dict[str, list[Any]]:
    return rows.to_pydict()


def manifest(root: Path) -> dict[str, Any]:
    return dict(json.loads((root / "_manifest.json").read_text()))


def generate_cli(out: Path, *extra: str, **overrides: object) -> subprocess.Popen[bytes]:
    return subprocess.Popen(
        [sys.executable, "-m", "counterfactual.generate", *cli_args(out, **overrides), *extra],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )


def test_schema_and_manifest(small_dataset: Path, rows: pa.Table) -> None:
    assert rows.schema.equals(SCHEMA)
    doc = manifest(small_dataset)
    counts = doc["counts"]
    assert doc["status"] == "complete"
    assert doc["config"]["seed"] == SMALL["seed"] and doc["config"]["scenarios"] == 24
    assert counts["units"] == 4 and counts["scenarios"] == 24
    assert counts["labelled"] + counts["no_objects"] + counts["failed"] == 24
    assert counts["rows"] == rows.num_rows > 24
    assert counts["objects_per_labelled_scenario"] == rows.num_rows / counts["labelled"]
    assert len(doc["map_sha256"]) == 64
    assert doc["versions"]["libsumo"] and doc["versions"]["relevance"]
    assert set(doc["timing_s"]) >= {"sumo", "sampling", "planning", "planning_qp", "table"}
    assert sorted(p.name for p in (small_dataset / "shards").iterdir()) == [
        f"part-{k:05d}.parquet" for k in range(4)
    ]


def test_one_row_per_scenario_and_object(columns: dict[str, list[Any]]) -> None:
    keys = list(zip(columns["scenario_id"], columns["object_id"], strict=True))
    assert len(set(keys)) == len(keys)
    assert columns["scenario_id"] == sorted(columns["scenario_id"])
    assert set(columns["scenario_id"]) <= set(range(24))
    for sid, run, k in zip(
        columns["scenario_id"], columns["run_id"], columns["snapshot_index"], strict=True
    ):
        assert sid == run * SMALL["scenarios_per_run"] + k


def test_scenes_follow_the_papers_ranges(columns: dict[str, list[Any]]) -> None:
    c = {k: np.asarray(v) for k, v in columns.items() if not isinstance(v[0], list)}
    assert np.all((c["density_veh_per_km2"] >= 50.0) & (c["density_veh_per_km2"] <= 400.0))
    assert np.all(c["vehicles_in_network"] <= np.round(c["density_veh_per_km2"] * AREA_KM2))
    ego_distance = c["ego_distance_to_junction_m"]
    assert np.all((ego_distance >= 15.0) & (ego_distance <= 50.0))
    assert np.all((c["ego_speed"] >= 0.0) & (c["ego_speed"] <= 13.89))
    assert np.all(c["goal_distance_m"] >= 200.0 - 1e-6)
    assert np.all(c["obj_distance_m"] <= 300.0)
    assert set(c["obj_class"]) == {"vehicle"}
    assert np.all(c["obj_length"] == 5.0) and np.all(c["obj_width"] == 2.1)
    assert set(c["ego_lane_id"]) <= {"top_in_0", "bottom_in_0", "left_in_0"}
    assert set(c["junction_id"]) == {"C"}
    assert np.all(c["junction_x"] == 0.0) and np.all(c["junction_y"] == 0.0)
    lists = ("obj_traj_x", "obj_traj_y", "obj_traj_valid")
    assert {len(v) for k in lists for v in columns[k]} == {20}
    assert all(route[0] == lane for route, lane in
               zip(columns["ego_route"], columns["ego_lane_id"], strict=True))  # fmt: skip


def test_labels(columns: dict[str, list[Any]]) -> None:
    add = np.asarray(columns["relevance"])
    remove = np.asarray(columns["relevance_remove"])
    assert np.all(np.isfinite(add)) and np.all(add >= 0.0)
    assert np.all(np.isfinite(remove)) and np.all(remove >= 0.0)
    ignored = np.asarray(columns["obj_decision"]) == "ignore"
    assert np.all(add[ignored] == 0.0) and np.all(remove[ignored] == 0.0)
    assert np.any(add > 0.1)  # some objects matter
    assert np.mean(add == 0.0) > 0.5  # most do not
    for name in ("plan_status", "plan_status_remove", "reference_status",
                 "reference_status_remove"):  # fmt: skip
        assert set(columns[name]) <= {"ok", "fallback"}


def test_objects_are_where_sumo_put_them(columns: dict[str, list[Any]], town01: LaneMap) -> None:
    """A car wholly on a straight lane has its centre on the lane's centre line, heading along
    it (just out of a junction SUMO's angle is that of the line from its back to its front);
    a future point k of a snapshot is the object's position in the snapshot (k + 1) / 10 later
    of the same run (snapshots 5 s apart, points 0.5 s apart)."""
    c = columns
    on_lane = 0
    for i, lane_id in enumerate(c["obj_lane_id"]):
        lane = town01.lanes[lane_id]
        if lane.is_internal:
            continue
        start, end = lane.shape[0], lane.shape[-1]
        u = (end - start) / np.hypot(*(end - start))
        rel = np.array([c["obj_x"][i], c["obj_y"][i]]) - start
        if rel @ u < 0.5 * c["obj_length"][i]:
            continue  # its back is still in the junction
        assert abs(rel[0] * u[1] - rel[1] * u[0]) < 1e-6
        assert abs(math.remainder(c["obj_heading"][i] - math.atan2(u[1], u[0]), math.tau)) < 1e-9
        on_lane += 1
    assert on_lane > len(c["obj_lane_id"]) // 2
    position: dict[tuple[int, int, str], tuple[float, float]] = {}
    for i in range(len(c["object_id"])):
        position[(c["run_id"][i], c["snapshot_index"][i], c["object_id"][i])] = (
            c["obj_x"][i],
            c["obj_y"][i],
        )
    matched = 0
    for i in range(len(c["object_id"])):
        for later, k in ((1, 9), (2, 19)):
            key = (c["run_id"][i], c["snapshot_index"][i] + later, c["object_id"][i])
            if key in position:
                assert c["obj_traj_valid"][i][k]
                assert (c["obj_traj_x"][i][k], c["obj_traj_y"][i][k]) == position[key]
                matched += 1
        path = np.column_stack(
            [[c["obj_x"][i], *c["obj_traj_x"][i]], [c["obj_y"][i], *c["obj_traj_y"][i]]]
        )
        assert np.all(np.hypot(*np.diff(path, axis=0).T) <= 13.89 * 0.5 + 1e-6)
        valid = np.asarray(c["obj_traj_valid"][i])
        assert c["obj_leaves_network"][i] == (not valid.all())
    assert matched > 100


def test_rows_recompute_by_the_definition(rows: pa.Table) -> None:
    """The rows hold the whole scene: fresh plans of every counterfactual scene (no pruning, no
    prepared scene) give the stored labels bit for bit."""
    c = rows.to_pydict()
    active: dict[int, int] = defaultdict(int)
    count: dict[int, int] = defaultdict(int)
    for sid, decision in zip(c["scenario_id"], c["obj_decision"], strict=True):
        count[sid] += 1
        active[sid] += decision != "ignore"
    chosen = sorted((sid for sid in count if active[sid]), key=lambda s: count[s])[:3]
    assert chosen
    checked = 0
    for sid, scene in scenarios_from_table(rows):
        if sid not in chosen:
            continue
        ids = [i for i, s in enumerate(c["scenario_id"]) if s == sid]
        expected = by_definition(scene)
        assert expected["add"] == [c["relevance"][i] for i in ids]
        assert expected["remove"] == [c["relevance_remove"][i] for i in ids]
        assert expected["add_status"] == [c["plan_status"][i] for i in ids]
        assert expected["remove_status"] == [c["plan_status_remove"][i] for i in ids]
        checked += 1
    assert checked == len(chosen)


def test_a_units_rows_depend_on_the_seed_and_its_index_only(tmp_path: Path, rows: pa.Table) -> None:
    """A dataset of the first run alone is the first shard of the bigger one; another seed
    gives other rows."""
    first = GenerateConfig(**{**SMALL, "scenarios": SMALL["scenarios_per_run"]})  # type: ignore[arg-type]
    generate_dataset(first, tmp_path / "first", progress=False)
    prefix = read_dataset(tmp_path / "first")
    assert prefix.equals(rows.slice(0, prefix.num_rows))
    assert rows.column("run_id")[prefix.num_rows].as_py() == 1
    other = dataclasses.replace(first, seed=SMALL["seed"] + 1, scenarios=2)
    generate_dataset(other, tmp_path / "other", progress=False)
    assert read_dataset(tmp_path / "other").column("ego_x") != prefix.column("ego_x").slice(0, 2)


def test_two_workers_give_the_same_rows_quietly(small_dataset: Path, tmp_path: Path) -> None:
    """A local pool of two processes, through the command line; the progress bar stays off
    when stderr is not a terminal."""
    out = tmp_path / "two"
    args = [a for a in cli_args(out) if a != "--no-progress"]
    proc = subprocess.run(
        [sys.executable, "-m", "counterfactual.generate", *args, "--workers", "2"],
        capture_output=True,
        text=True,
        check=False,
        env={**os.environ, "CI": ""},
    )
    assert proc.returncode == 0, proc.stderr
    assert "generate" not in proc.stderr and "%" not in proc.stderr
    summary = json.loads(proc.stdout)
    assert (
        summary["scenarios"] == 24 and summary["rows"] == manifest(small_dataset)["counts"]["rows"]
    )
    assert read_dataset(out).equals(read_dataset(small_dataset))
    assert manifest(out)["last_invocation"]["workers"] == 2


def _wait_for_shards(out: Path, count: int, proc: subprocess.Popen[bytes]) -> None:
    deadline = time.monotonic() + 120.0
    while time.monotonic() < deadline and proc.poll() is None:
        if len(list((out / "shards").glob("part-*.parquet"))) >= count:
            return
        time.sleep(0.01)


def test_resumes_after_sigkill_with_exactly_the_same_rows(
    small_dataset: Path, tmp_path: Path
) -> None:
    """Killed twice (SIGKILL to the whole process group), the same command completes the
    dataset: no rows lost, none duplicated."""
    out = tmp_path / "killed"
    units = len(work_units(GenerateConfig(**SMALL)))  # type: ignore[arg-type]
    for shards_before_kill in (1, 2):
        proc = generate_cli(out, "--workers", "1")
        _wait_for_shards(out, shards_before_kill, proc)
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait()
        assert proc.returncode == -signal.SIGKILL, "finished before it could be killed"
        done = len(list((out / "shards").glob("part-*.parquet")))
        assert shards_before_kill <= done < units
        assert manifest(out)["status"] == "incomplete"
    # A shard write cut short leaves a temporary file behind; it is discarded.
    (out / "shards" / ".part-00003.parquet.99999.tmp").write_bytes(b"PAR1 cut short")
    proc = generate_cli(out, "--workers", "1")
    _, stderr = proc.communicate(timeout=300)
    assert proc.returncode == 0, stderr.decode()
    assert read_dataset(out).equals(read_dataset(small_dataset))
    assert not list((out / "shards").glob(".*"))
    doc = manifest(out)
    assert doc["status"] == "complete"
    assert doc["counts"] == manifest(small_dataset)["counts"]
    assert doc["last_invocation"]["units_resumed"] == done


def test_ray_gives_the_same_rows(small_dataset: Path, tmp_path: Path) -> None:
    """A local Ray instance with two CPUs, started and shut down by the generator."""
    ray = pytest.importorskip("ray")
    assert not ray.is_initialized()
    config = GenerateConfig(**SMALL)  # type: ignore[arg-type]
    result = generate_dataset(config, tmp_path / "ray", workers=2, executor="ray", progress=False)
    assert not ray.is_initialized()
    assert result["last_invocation"]["executor"] == "ray"
    assert read_dataset(tmp_path / "ray").equals(read_dataset(small_dataset))


def test_a_finished_dataset_is_not_generated_again(small_dataset: Path, tmp_path: Path) -> None:
    copy = tmp_path / "copy"
    shutil.copytree(small_dataset, copy)
    before = shard_path(copy, 0).stat().st_mtime_ns
    result = generate_dataset(GenerateConfig(**SMALL), copy, progress=False)  # type: ignore[arg-type]
    assert result["last_invocation"]["units_run"] == 0
    assert shard_path(copy, 0).stat().st_mtime_ns == before
    assert read_dataset(copy).equals(read_dataset(small_dataset))


def test_another_configuration_is_refused(small_dataset: Path, tmp_path: Path) -> None:
    copy = tmp_path / "copy"
    shutil.copytree(small_dataset, copy)
    other = GenerateConfig(**{**SMALL, "seed": 99})  # type: ignore[arg-type]
    with pytest.raises(DatasetError, match="seed differs"):
        generate_dataset(other, copy, progress=False)
    # The same egos, but now named as sampled at junction C: still another configuration.
    named = GenerateConfig(**SMALL, ego=EgoConfig(junction="C"))  # type: ignore[arg-type]
    with pytest.raises(DatasetError, match=r"ego\.junction differs"):
        generate_dataset(named, copy, progress=False)
    # The same configuration labelled by other code: its rows would mix two planners' labels.
    manifest = copy / "_manifest.json"
    recorded = json.loads(manifest.read_text())
    assert recorded["code_sha256"] == labeller_code_sha256()
    manifest.write_text(json.dumps({**recorded, "code_sha256": "0" * 64}))
    with pytest.raises(DatasetError, match="other planner or labeller code"):
        generate_dataset(GenerateConfig(**SMALL), copy, progress=False)  # type: ignore[arg-type]
    stranger = tmp_path / "stranger"
    stranger.mkdir()
    (stranger / "notes.txt").write_text("mine")
    with pytest.raises(DatasetError, match=r"holds no _manifest\.json"):
        generate_dataset(GenerateConfig(**SMALL), stranger, progress=False)  # type: ignore[arg-type]


def test_sumo_failures_are_recorded_not_fatal(tmp_path: Path) -> None:
    broken = TrafficConfig(extra_sumo_args=("--no-such-option", "1"))
    config = GenerateConfig(scenarios=3, seed=1, scenarios_per_run=2, traffic=broken)
    result = generate_dataset(config, tmp_path / "broken", progress=False)
    counts = result["counts"]
    assert (counts["scenarios"], counts["failed"], counts["rows"]) == (3, 3, 0)
    assert counts["failed_by_stage"] == {"sumo": 3}
    assert [f["scenario_id"] for f in result["failures"]] == [0, 1, 2]
    assert "SUMO did not start" in result["failures"][0]["error"]
    assert read_dataset(tmp_path / "broken").num_rows == 0


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--map", "nowhere"], "unknown map"),
        (["--junction", "Z"], "ego.junction 'Z' is not a junction of map town01_t"),
        (["--junction", "left"], "ego.junction 'left' of map town01_t has no drivable approach"),
        (["--scenarios", "0"], "scenarios must be in [1, 10000000], got 0"),
        (["--workers", "0"], "--workers must be in [1, "),
        (["--ray-address", "auto"], "--ray-address needs --executor ray"),
    ],
)
def test_invalid_command_lines_exit_2_with_one_line(
    tmp_path: Path, args: list[str], message: str
) -> None:
    base = cli_args(tmp_path / "out")
    for flag, value in zip(args[::2], args[1::2], strict=True):
        if flag in base:
            base[base.index(flag) + 1] = value
        else:
            base += [flag, value]
    proc = subprocess.run(
        [sys.executable, "-m", "counterfactual.generate", *base],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert proc.stderr.startswith("error: ") and proc.stderr.count("\n") == 1
    assert message in proc.stderr
    assert not (tmp_path / "out" / "shards").exists()


def test_a_map_path_is_recorded_absolute(
    town01: LaneMap, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    folder = tmp_path / "mine"
    folder.mkdir()
    shutil.copy(town01.path, folder / "mine.net.xml")
    monkeypatch.chdir(tmp_path)
    assert map_argument("town01_t") == "town01_t"  # a name under maps/ stays a name
    assert map_argument("mine") == str(folder)
    assert map_argument("./mine/mine.net.xml") == str(folder / "mine.net.xml")


def test_unreachable_ray_cluster_fails_fast(tmp_path: Path) -> None:
    pytest.importorskip("ray")
    proc = subprocess.run(
        [sys.executable, "-m", "counterfactual.generate", *cli_args(tmp_path / "out"),
         "--executor", "ray", "--ray-address", "127.0.0.1:1"],
        capture_output=True,
        text=True,
        check=False,
        timeout=60,
    )  # fmt: skip
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.startswith("error: cannot reach the Ray cluster at 127.0.0.1:1")
    assert proc.stderr.count("\n") == 1


def test_a_dead_worker_stops_the_pool_instead_of_hanging() -> None:
    units = [WorkUnit(k, k, 1) for k in range(4)]
    with pytest.raises(WorkerError, match="run again to resume"):
        list(local_executor(exit_on_unit_one, units, workers=2))  # type: ignore[arg-type]
