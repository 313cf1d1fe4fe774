"""`python -m planner.maps import-opendrive` on CARLA's real Town01 (skipped without shared/)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from planner import PlanStatus, Scenario, plan
from planner.lanemap import load_map
from planner.maps import main

TOWN01 = Path(__file__).resolve().parents[3] / "shared" / "maps" / "carla-town01" / "Town01.xodr"
needs_town01 = pytest.mark.skipif(not TOWN01.is_file(), reason="../shared/maps is absent")
# The paper's junction, in the authors' SUMO coordinates (../shared/maps/carla-town01/README.md).
PAPER_JUNCTION = np.array([336.7, 197.0])


@needs_town01
def test_town01_imports_and_plans_at_the_papers_junction(tmp_path: Path) -> None:
    assert main(["import-opendrive", str(TOWN01), "--out", str(tmp_path / "town01")]) == 0
    net = tmp_path / "town01" / "town01.net.xml"
    lane_map = load_map(net)
    junction = min(
        lane_map.junctions.values(),
        key=lambda j: np.hypot(*(np.asarray(j.center) - PAPER_JUNCTION)),
    )
    assert np.hypot(*(np.asarray(junction.center) - PAPER_JUNCTION)) < 6.0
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
