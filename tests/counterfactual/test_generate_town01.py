"""Generation on CARLA's real Town01 at the paper's junction (maps/town01).

The dataset (tests/conftest.py: 40 scenarios at junction '278', generated through the command
line) lives in a temporary folder only.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pytest

from carla_support import PAPER_JUNCTION_ID, PAPER_JUNCTION_XY
from counterfactual.config import ConfigError, EgoConfig
from counterfactual.generate import main
from counterfactual.sampling import approach_lanes, ego_junctions, sample_ego
from counterfactual.snapshot import Snapshot
from planner.lanemap import LaneMap, nearest_junction


@pytest.fixture(scope="module")
def columns(carla_rows: pa.Table) -> dict[str, np.ndarray]:
    """The scalar columns as arrays."""
    scalar = [f.name for f in carla_rows.schema if not pa.types.is_list(f.type)]
    return {name: carla_rows[name].to_numpy(zero_copy_only=False) for name in scalar}


def empty_snapshot() -> Snapshot:
    return Snapshot(
        time=0.0,
        ids=(),
        classes=(),
        lane_ids=(),
        lane_s=np.zeros(0),
        x=np.zeros(0),
        y=np.zeros(0),
        heading=np.zeros(0),
        speed=np.zeros(0),
        length=np.zeros(0),
        width=np.zeros(0),
        future_dt=0.5,
        future_xy=np.zeros((0, 20, 2)),
        future_valid=np.zeros((0, 20), dtype=bool),
    )


def test_the_papers_junction_is_278(carla_map: LaneMap) -> None:
    junction = nearest_junction(carla_map, PAPER_JUNCTION_XY)
    assert junction.id == PAPER_JUNCTION_ID
    np.testing.assert_allclose(junction.center, [331.3, 196.5], atol=0.1)
    assert set(approach_lanes(carla_map, "278")) == {"-17_0", "18_0", "-4_0"}  # top, bottom, stem


def test_egos_approach_the_chosen_junction_only(carla_map: LaneMap) -> None:
    snap = empty_snapshot()
    chosen = EgoConfig(junction="278")
    for seed in range(12):
        ego = sample_ego(carla_map, "town01", snap, chosen, np.random.default_rng(seed))
        assert ego.junction_id == "278"
        assert ego.start.lane_id in approach_lanes(carla_map, "278")
    # Without one, the junctions are drawn: Town01 has twenty an ego can approach.
    drawn = {
        sample_ego(carla_map, "town01", snap, EgoConfig(), np.random.default_rng(seed)).junction_id
        for seed in range(12)
    }
    assert len(ego_junctions(carla_map, "town01", EgoConfig())) == 20
    assert len(drawn) > 3


def test_an_unknown_junction_is_a_config_error(carla_map: LaneMap) -> None:
    with pytest.raises(ConfigError, match=r"'999' is not a junction of map town01 \(junctions"):
        ego_junctions(carla_map, "town01", EgoConfig(junction="999"))


def test_rows_are_at_the_papers_junction(
    carla_town01_dataset: Path,
    carla_rows: pa.Table,
    columns: dict[str, np.ndarray],
    carla_map: LaneMap,
) -> None:
    manifest = json.loads((carla_town01_dataset / "_manifest.json").read_text())
    assert manifest["config"]["ego"]["junction"] == "278"
    assert manifest["counts"]["labelled"] >= 38
    # The map folder as given on the command line, recorded as an absolute path.
    assert set(columns["map"]) == {str(Path(carla_map.path).parent)}
    assert set(columns["junction_id"]) == {"278"}
    centre = carla_map.junctions["278"].center
    np.testing.assert_array_equal(columns["junction_x"], centre[0])
    np.testing.assert_array_equal(columns["junction_y"], centre[1])
    # Egos 15-50 m of driving before the centre, on its three approaches.
    driving = columns["ego_distance_to_junction_m"]
    assert driving.min() >= 15.0 and driving.max() <= 50.0
    ego_xy = np.stack([columns["ego_x"], columns["ego_y"]], axis=-1)
    straight = np.hypot(*(ego_xy - centre).T)
    assert np.all(straight <= driving + 1e-6) and straight.min() > 10.0
    assert set(columns["ego_lane_id"]) == {"-17_0", "18_0", "-4_0"}
    # Every ego's route crosses the junction.
    internal = set(carla_map.junctions["278"].internal_lanes)
    assert all(internal.intersection(route) for route in carla_rows["ego_route"].to_pylist())


def test_labels_on_town01(columns: dict[str, np.ndarray]) -> None:
    relevance = columns["relevance"]
    assert len(relevance) > 500
    assert np.mean(relevance == 0.0) > 0.85  # most objects are ignored: exactly 0
    assert np.sum(relevance > 0.1) >= 5
    assert relevance.max() < 10.5  # the paper's range, [0, 10.4] m
    ignored = columns["obj_decision"] == "ignore"
    assert np.all(relevance[ignored] == 0.0)


def test_resuming_with_another_junction_is_refused(
    carla_town01_dataset: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    manifest: dict[str, Any] = json.loads((carla_town01_dataset / "_manifest.json").read_text())
    config = manifest["config"]
    args = ["--map", config["map"], "--scenarios", str(config["scenarios"])]
    args += ["--seed", str(config["seed"]), "--scenarios-per-run", str(config["scenarios_per_run"])]
    args += ["--out", str(carla_town01_dataset), "--workers", "1", "--no-progress"]
    with pytest.raises(SystemExit) as exc:
        main([*args, "--junction", "194"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1
    assert "ego.junction differs" in err
    assert main([*args, "--junction", "278"]) == 0  # the same arguments: nothing to do
    assert json.loads(capsys.readouterr().out)["scenarios"] == 40


@pytest.mark.parametrize(
    ("junction", "message"),
    [("999", "is not a junction of map"), ("", "must be a non-empty id")],
)
def test_a_bad_junction_exits_2_before_writing(
    carla_town01: Path,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    junction: str,
    message: str,
) -> None:
    out = tmp_path / "out"
    args = ["--map", str(carla_town01), "--scenarios", "2", "--seed", "0", "--out", str(out)]
    with pytest.raises(SystemExit) as exc:
        main([*args, "--junction", junction, "--no-progress"])
    assert exc.value.code == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1 and message in err
    assert not out.exists()
