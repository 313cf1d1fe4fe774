"""`python -m planner.maps import-opendrive` on CARLA's real Town01 (maps/town01), and the
committed import as the map "town01"."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from carla_support import PAPER_JUNCTION_ID, PAPER_JUNCTION_XY
from planner import PlanStatus, Scenario, plan
from planner.lanemap import load_map, nearest_junction, resolve_map_path
from planner.maps import import_opendrive, main


def test_town01_imports_and_plans_at_the_papers_junction(
    carla_town01_xodr: Path, tmp_path: Path
) -> None:
    assert (
        main(["import-opendrive", str(carla_town01_xodr), "--out", str(tmp_path / "town01")]) == 0
    )
    net = tmp_path / "town01" / "town01.net.xml"
    lane_map = load_map(net)
    junction = nearest_junction(lane_map, PAPER_JUNCTION_XY)
    assert junction.id == PAPER_JUNCTION_ID
    assert np.hypot(*(junction.center - PAPER_JUNCTION_XY)) < 6.0
    assert junction.type == "priority" and len(junction.incoming_lanes) == 3  # a T
    assert all(lane_map.lanes[lid].width == pytest.approx(4.0) for lid in junction.incoming_lanes)
    # The ego 20 m before the end of the northern arm's southbound lane, going straight on.
    north = max(junction.incoming_lanes, key=lambda lid: lane_map.lanes[lid].shape[-1][1])
    shape = lane_map.lanes[north].shape
    cum = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(shape, axis=0).T))])
    s = cum[-1] - 20.0
    x, y = np.interp(s, cum, shape[:, 0]), np.interp(s, cum, shape[:, 1])
    heading = math.atan2(shape[-1][1] - shape[-2][1], shape[-1][0] - shape[-2][0])
    assert heading == pytest.approx(-math.pi / 2, abs=0.1)
    scenario = Scenario.from_dict(
        {
            "map": str(net),
            "ego": {
                "x": x,
                "y": y,
                "heading": heading,
                "speed": 10.0,
                "goal": {"x": x, "y": y - 120.0},
            },
        }
    )
    result = plan(scenario)
    assert result.status is PlanStatus.OK
    assert np.all(np.diff(result.trajectory.y) < 0)  # southwards
    assert np.abs(result.trajectory.x - x).max() < 0.5  # straight through the T


def test_a_missing_opendrive_file_exits_2(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["import-opendrive", str(tmp_path / "nope.xodr"), "--out", str(tmp_path / "m")])
    assert exc.value.code == 2
    assert "no such OpenDRIVE file" in capsys.readouterr().err


def test_a_reimport_writes_the_same_bytes(
    carla_town01: Path, carla_town01_xodr: Path, tmp_path: Path
) -> None:
    """netconvert's own header (time, paths) is replaced by a stable one, so the map's SHA-256,
    which a dataset's manifest keeps to resume on, survives a re-import into any folder."""
    again = import_opendrive(carla_town01_xodr, tmp_path / "elsewhere")
    assert again.read_bytes() == carla_town01.read_bytes()
    header = again.read_text(encoding="utf-8")[:500]
    assert "Town01.xodr (SHA-256 " in header and "netconvert 1." in header
    assert str(tmp_path) not in header and "generated on" not in header


def test_the_map_town01_is_the_committed_import(carla_town01: Path) -> None:
    """ "town01" names maps/town01/town01.net.xml: CARLA's Town01, its paper's T at 278."""
    assert resolve_map_path("town01") == carla_town01.resolve()
    lane_map = load_map("town01")
    assert nearest_junction(lane_map, PAPER_JUNCTION_XY).id == PAPER_JUNCTION_ID
    assert len(lane_map.lanes) == 152
    licence = (carla_town01.parent / "LICENSE").read_text()
    assert "Computer Vision Center" in licence and "MIT" in licence
