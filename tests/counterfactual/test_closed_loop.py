"""The closed loop on the built-in map: real SUMO (libsumo), the real planner, real Parquet."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
from loop_support import crossing_scene

from counterfactual.closed_loop import (
    TIMING_COLUMNS,
    ClosedLoopConfig,
    RunOptions,
    episode_path,
    main,
    read_episodes,
    run_closed_loop,
    run_episode,
)
from counterfactual.config import ConfigError, ExecutorKind
from counterfactual.filters import FilterContext, parse_filter
from counterfactual.loop_report import clopper_pearson
from counterfactual.shards import DatasetError

SHORT = ClosedLoopConfig(map="town01_t", seed=5, time_limit=6.0)


def _same(a: dict, b: dict) -> list[str]:
    """Columns in which two episode rows differ (timings and the filter's name aside)."""
    skip = {*TIMING_COLUMNS, "filter"}
    out = []
    for key in a:
        if key in skip:
            continue
        x, y = a[key], b[key]
        if isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y):
            continue
        if x != y:
            out.append(key)
    return out


def test_dropping_the_only_crossing_car_causes_the_collision_all_avoids() -> None:
    config = crossing_scene()
    context = FilterContext()
    full = run_episode(config, parse_filter("all"), 0, context)
    blind = run_episode(config, parse_filter("distance:0"), 0, context)
    oracle = run_episode(config, parse_filter("oracle:0.1"), 0, context)
    assert full["outcome"] == "time_limit" and not full["collision"]
    assert full["min_gap_m"] > 2.0
    assert full["perceived_total"] == full["planned_total"] > 0
    assert blind["outcome"] == "collision" and blind["collision_object"] == "crossing"
    assert blind["planned_total"] == 0 and blind["perceived_total"] > 0
    assert not blind["collision_from_behind"]
    assert 3.0 < blind["collision_time_s"] < 6.0
    # The exact labels keep the crossing car while it matters: the oracle drives as `all`
    # does (it drops the car once the car no longer changes the plan).
    assert set(_same(full, oracle)) <= {"planned_mean", "planned_total", "planned_per_plan"}
    assert oracle["planned_per_plan"][0] == 1


def test_a_filter_keeping_every_object_reproduces_all_exactly() -> None:
    context = FilterContext()
    for episode in (0, 1):
        full = run_episode(SHORT, parse_filter("all"), episode, context)
        keep = run_episode(SHORT, parse_filter("distance:100000"), episode, context)
        assert full["outcome"] != "failed", full["error"]
        assert full["perceived_total"] > 0
        assert keep["planned_total"] == keep["perceived_total"]
        assert _same(full, keep) == []


def test_episodes_are_deterministic_resume_and_two_workers_give_the_same_rows(
    tmp_path: Path,
) -> None:
    filters = [parse_filter("all"), parse_filter("distance:25")]
    config = dataclasses.replace(SHORT, time_limit=4.0)
    one = run_closed_loop(config, filters, 1, tmp_path / "one", RunOptions(progress=False))
    rows = one.to_pylist()
    assert [(r["filter"], r["episode"]) for r in rows] == [("all", 0), ("distance:25", 0)]
    assert rows[0]["outcome"] != "failed" and rows[0]["perceived_total"] > 0
    # A killed run: one episode's row gone, a temporary file left; the same command resumes.
    episode_path(tmp_path / "one", filters[1], 0).unlink()
    (tmp_path / "one" / "episodes" / ".episode-00000.parquet.123.tmp").write_bytes(b"x")
    again = run_closed_loop(config, filters, 1, tmp_path / "one", RunOptions(progress=False))
    two = run_closed_loop(
        config, filters, 1, tmp_path / "two", RunOptions(workers=2, progress=False, report=False)
    )
    for other in (again.to_pylist(), two.to_pylist()):
        assert len(other) == len(rows)
        for a, b in zip(rows, other, strict=True):
            assert a["filter"] == b["filter"] and _same(a, b) == []
    assert (tmp_path / "one" / "report.md").read_text().count("| distance:25 |") == 1
    assert (tmp_path / "one" / "report.png").stat().st_size > 0
    assert pq.read_table(tmp_path / "one" / "results.parquet").num_rows == 2
    assert read_episodes(tmp_path / "two").num_rows == 2
    # Another configuration in the same directory is refused.
    other = dataclasses.replace(config, seed=4)
    with pytest.raises(DatasetError, match="another configuration"):
        run_closed_loop(other, filters, 1, tmp_path / "one", RunOptions(progress=False))


def test_ray_gives_the_rows_local_workers_give(tmp_path: Path) -> None:
    """A local Ray instance with two CPUs, started and shut down by the run (as generate's)."""
    ray = pytest.importorskip("ray")
    filters = [parse_filter("all"), parse_filter("distance:25")]
    config = dataclasses.replace(SHORT, time_limit=4.0)
    local = run_closed_loop(
        config, filters, 1, tmp_path / "local", RunOptions(progress=False, report=False)
    )
    on_ray = run_closed_loop(
        config,
        filters,
        1,
        tmp_path / "ray",
        RunOptions(workers=2, executor=ExecutorKind.RAY, progress=False, report=False),
    )
    assert not ray.is_initialized()
    rows, others = local.to_pylist(), on_ray.to_pylist()
    assert len(others) == len(rows) == 2
    for a, b in zip(rows, others, strict=True):
        assert a["filter"] == b["filter"] and _same(a, b) == []


def test_clopper_pearson_known_values() -> None:
    low, high = clopper_pearson(0, 20)
    assert low == 0.0
    assert high == pytest.approx(1.0 - 0.025 ** (1.0 / 20.0), rel=1e-9)
    low, high = clopper_pearson(20, 20)
    assert high == 1.0 and low == pytest.approx(0.025 ** (1.0 / 20.0), rel=1e-9)
    # 1 in 10 (scipy.stats.binomtest(1, 10).proportion_ci(method="exact")).
    low, high = clopper_pearson(1, 10)
    assert low == pytest.approx(0.0025285785, rel=1e-6)
    assert high == pytest.approx(0.4450161170, rel=1e-6)


@pytest.mark.parametrize(
    "args, message",
    [
        (["--filter", "nearest:3"], "unknown filter"),
        (["--filter", "topk:2.5"], "K must be an integer"),
        (["--filter", "model:0.1"], "needs --model"),
        (["--filter", "distance:match"], "distance:match needs --model"),
        (["--filter", "all", "--replan-interval", "0.15"], "multiple of"),
        (["--filter", "all", "--junction", "nowhere"], "not a junction"),
        (["--filter", "all", "--start-headway", "-1"], "ego.headway must be >= 0 s"),
    ],
)
def test_bad_input_is_one_line_and_exit_code_2(
    args: list[str], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exit_info:
        main(["--episodes", "1", "--seed", "0", "--out", str(tmp_path / "x"), *args])
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and message in err and err.count("\n") == 1


def test_filter_parsing() -> None:
    assert parse_filter("model:0.10").name == "model:0.1"
    assert parse_filter("topk:3").value == 3
    assert parse_filter(" all ").name == "all"
    for bad in ("all:1", "distance:-1", "oracle:", "oracle:nan", "model:x"):
        with pytest.raises(ConfigError):
            parse_filter(bad)


def test_distance_filter_keeps_objects_within_r() -> None:
    from counterfactual.filters import select
    from planner import EgoState, ObjectTracks, Scenario

    n = 3
    objects = ObjectTracks(
        ids=("a", "b", "c"),
        classes=("vehicle",) * n,
        length=np.full(n, 5.0),
        width=np.full(n, 2.1),
        x=np.array([10.0, -2.0, 40.0]),
        y=np.array([0.0, 29.0, 0.0]),
        heading=np.zeros(n),
        speed=np.zeros(n),
        traj_dt=np.full(n, 0.5),
        traj=np.zeros((n, 1, 2)),
        valid=np.zeros((n, 1), dtype=bool),
    )
    scene = Scenario("town01_t", EgoState(0.0, 0.0, 0.0, 0.0, 100.0, 0.0), objects)
    kept = select(parse_filter("distance:30"), scene, FilterContext())
    assert kept.keep.tolist() == [0, 1]
    assert kept.scores[1] == pytest.approx(math.hypot(2.0, 29.0))


def test_the_matching_radius_keeps_as_many_objects_on_average() -> None:
    from counterfactual.filters import matching_radius

    # Two scenes; the filter to match keeps 1 and 2 objects (1.5 on average): three objects
    # in all must lie within R, the third nearest at 12.2 m, so R = 13 m on a 1 m grid.
    distances = [np.array([5.0, 30.0]), np.array([12.2, 8.0, 50.0])]
    radius = matching_radius(np.array([1, 2]), distances)
    assert radius == 13.0
    within = np.mean([(d <= radius).sum() for d in distances])
    assert within >= 1.5 and np.mean([(d <= radius - 1.0).sum() for d in distances]) < 1.5
    assert matching_radius(np.array([0, 0]), distances) == 0.0
    with pytest.raises(ConfigError, match="no radius"):
        matching_radius(np.array([5, 5]), distances)
