"""LaneMap on the built-in T-junction (maps/town01_t): known geometry and right of way."""

import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from planner.lanemap import LaneMap, MapError, load_map, nearest_junction, resolve_map_path

NET = Path(__file__).resolve().parents[2] / "maps" / "town01_t" / "town01_t.net.xml"
NORMAL = ["top_in_0", "top_out_0", "bottom_in_0", "bottom_out_0", "left_in_0", "left_out_0"]
INTERNAL = [":C_0_0", ":C_1_0", ":C_2_0", ":C_3_0", ":C_6_0", ":C_4_0", ":C_5_0"]


@pytest.mark.parametrize(
    ("lane_id", "axis", "value", "heading"),
    [
        ("top_in_0", 0, -2.0, -math.pi / 2),  # southbound
        ("bottom_out_0", 0, -2.0, -math.pi / 2),
        ("bottom_in_0", 0, 2.0, math.pi / 2),  # northbound
        ("top_out_0", 0, 2.0, math.pi / 2),
        ("left_in_0", 1, -2.0, 0.0),  # eastbound stem
        ("left_out_0", 1, 2.0, math.pi),  # westbound stem
    ],
)
def test_lane_centre_lines(
    town01: LaneMap, lane_id: str, axis: int, value: float, heading: float
) -> None:
    lane = town01.lane(lane_id)
    assert np.all(lane.shape[:, axis] == value)
    direction = lane.shape[-1] - lane.shape[0]
    assert math.atan2(direction[1], direction[0]) == pytest.approx(heading)
    assert lane.length == pytest.approx(292.0)
    assert lane.width == 4.0
    assert lane.speed_limit == 13.89
    assert not lane.is_internal
    assert lane.junction_id is None
    assert lane.link_state is None
    assert lane.link_index is None
    assert lane.foe_lanes == ()
    assert lane.drivable


def test_lane_sets_and_internal_attributes(town01: LaneMap) -> None:
    assert sorted(town01.lanes) == sorted(NORMAL + INTERNAL)
    for lane_id in INTERNAL:
        lane = town01.lane(lane_id)
        assert lane.is_internal
        assert lane.junction_id == "C"
        assert lane.width == 4.0
    assert town01.lane(":C_1_0").length == pytest.approx(16.0)
    assert town01.lane(":C_1_0").speed_limit == 13.89
    assert town01.lane(":C_5_0").speed_limit == 8.58  # the turn speed netconvert computed


@pytest.mark.parametrize(
    ("movement", "lane_ids", "state"),
    [
        ("top_in straight", [":C_1_0"], "M"),
        ("top_in right", [":C_0_0"], "M"),
        ("bottom_in straight", [":C_2_0"], "M"),
        ("bottom_in left (both parts)", [":C_3_0", ":C_6_0"], "m"),
        ("left_in left", [":C_5_0"], "m"),
        ("left_in right", [":C_4_0"], "m"),
    ],
)
def test_link_states(town01: LaneMap, movement: str, lane_ids: list[str], state: str) -> None:
    for lane_id in lane_ids:
        assert town01.lane(lane_id).link_state == state, movement


def test_link_indices_follow_the_junction_request_list(town01: LaneMap) -> None:
    expected = {":C_0_0": 0, ":C_1_0": 1, ":C_2_0": 2, ":C_3_0": 3, ":C_6_0": 3}
    expected |= {":C_4_0": 4, ":C_5_0": 5}
    assert {lane_id: town01.lane(lane_id).link_index for lane_id in INTERNAL} == expected


def test_foes(town01: LaneMap) -> None:
    foes = {lane_id: set(town01.lane(lane_id).foe_lanes) for lane_id in INTERNAL}
    # The stem's left turn crosses both through movements and the main road's left turn.
    assert foes[":C_5_0"] == {":C_1_0", ":C_2_0", ":C_3_0", ":C_6_0"}
    # Southbound through conflicts with everything that crosses or merges into bottom_out.
    assert foes[":C_1_0"] == {":C_3_0", ":C_6_0", ":C_4_0", ":C_5_0"}
    assert foes[":C_2_0"] == {":C_5_0"}
    assert foes[":C_0_0"] == {":C_3_0", ":C_6_0"}  # both merge into left_out
    assert foes[":C_4_0"] == {":C_1_0"}  # both merge into bottom_out
    # The main road's left turn: both parts carry the foes the internal junction :C_6_0
    # lists in its intLanes attribute.
    assert foes[":C_3_0"] == foes[":C_6_0"] == {":C_0_0", ":C_1_0", ":C_5_0"}


def test_foe_relation_is_symmetric(town01: LaneMap) -> None:
    for lane in town01.lanes.values():
        for foe in lane.foe_lanes:
            assert lane.id in town01.lane(foe).foe_lanes, (lane.id, foe)


def test_successors_and_predecessors(town01: LaneMap) -> None:
    succ = {lane_id: town01.lane(lane_id).successors for lane_id in town01.lanes}
    assert succ["top_in_0"] == (":C_0_0", ":C_1_0")
    assert succ["bottom_in_0"] == (":C_2_0", ":C_3_0")
    assert succ["left_in_0"] == (":C_4_0", ":C_5_0")
    assert succ[":C_3_0"] == (":C_6_0",)  # the first part leads to the part after the wait
    assert succ[":C_6_0"] == ("left_out_0",)
    assert succ[":C_1_0"] == ("bottom_out_0",)
    for lane_id in ["top_out_0", "bottom_out_0", "left_out_0"]:
        assert succ[lane_id] == ()  # dead ends, no U-turns
    assert set(town01.lane("left_out_0").predecessors) == {":C_0_0", ":C_6_0"}
    assert town01.lane("top_in_0").predecessors == ()
    for lane_id, nexts in succ.items():
        for nxt in nexts:
            assert lane_id in town01.lane(nxt).predecessors
            # Consecutive lanes join end to start.
            np.testing.assert_allclose(town01.lane(lane_id).shape[-1], town01.lane(nxt).shape[0])


def test_junctions(town01: LaneMap) -> None:
    assert set(town01.junctions) == {"C", "top", "bottom", "left"}  # no internal ':C_6_0'
    c = town01.junctions["C"]
    assert c.type == "priority"
    np.testing.assert_array_equal(c.center, [0.0, 0.0])
    assert c.shape.shape == (14, 2)
    assert c.incoming_lanes == ("top_in_0", "bottom_in_0", "left_in_0")
    assert set(c.internal_lanes) == set(INTERNAL)
    assert town01.junctions["top"].type == "dead_end"
    np.testing.assert_array_equal(town01.junctions["top"].center, [0.0, 300.0])


def test_bounds(town01: LaneMap) -> None:
    assert town01.bounds == (-300.0, -300.0, 4.0, 300.0)


def test_nearest_lanes_on_a_straight(town01: LaneMap) -> None:
    matches = town01.nearest_lanes([-2.0, 100.0], max_distance=5.0)
    assert [m.lane_id for m in matches] == ["top_in_0", "top_out_0"]
    first, second = matches
    assert first.distance == 0.0
    assert first.s == pytest.approx(200.0)
    assert first.heading == pytest.approx(-math.pi / 2)
    assert second.distance == pytest.approx(4.0)
    assert second.s == pytest.approx(92.0)
    assert second.heading == pytest.approx(math.pi / 2)
    assert town01.nearest_lanes([-3.0, 100.0], max_distance=0.5) == []


def test_nearest_lanes_in_the_junction_are_sorted(town01: LaneMap) -> None:
    matches = town01.nearest_lanes([-2.0, 5.0], max_distance=5.0)
    distances = [m.distance for m in matches]
    assert distances == sorted(distances)
    assert matches[0].lane_id == ":C_1_0"
    assert matches[0].s == pytest.approx(3.0)
    assert matches[1].lane_id == ":C_0_0"  # the right turn bends away from x = -2
    assert all(m.distance <= 5.0 for m in matches)
    assert {m.lane_id for m in matches} >= {":C_1_0", ":C_0_0", "top_in_0", ":C_2_0"}


def test_unknown_lane(town01: LaneMap) -> None:
    with pytest.raises(MapError, match="unknown lane 'nope'"):
        town01.lane("nope")


def test_load_map_is_cached_per_file(town01: LaneMap) -> None:
    assert load_map("town01_t") is town01
    assert load_map(NET) is town01
    assert load_map(str(NET)) is town01
    assert load_map(NET.parent) is town01  # a folder holding one .net.xml
    assert town01.path == NET


def test_unknown_map() -> None:
    with pytest.raises(MapError, match="unknown map 'no_such_map'") as info:
        load_map("no_such_map")
    assert "\n" not in str(info.value)
    assert "town01_t" in str(info.value)  # lists what is available
    assert isinstance(info.value, ValueError)
    with pytest.raises(MapError, match="unknown map"):
        load_map(Path("/nonexistent/x.net.xml"))


def test_maps_dir_from_environment(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "mine").mkdir()
    shutil.copy(NET, tmp_path / "mine" / "mine.net.xml")
    monkeypatch.setenv("RELEVANCE_MAPS_DIR", str(tmp_path))
    assert resolve_map_path("mine") == (tmp_path / "mine" / "mine.net.xml").resolve()
    with pytest.raises(MapError, match="unknown map 'town01_t'"):
        resolve_map_path("town01_t")
    copy = load_map("mine")
    assert copy.path.name == "mine.net.xml"
    assert sorted(copy.lanes) == sorted(NORMAL + INTERNAL)


def test_unreadable_map(tmp_path: Path) -> None:
    bad = tmp_path / "bad.net.xml"
    bad.write_text("this is not xml\n")
    with pytest.raises(MapError, match="cannot read map") as info:
        load_map(bad)
    assert "\n" not in str(info.value)


def test_arrays_are_read_only(town01: LaneMap) -> None:
    with pytest.raises(ValueError, match="read-only"):
        town01.lane("top_in_0").shape[0, 0] = 1.0


def _via(lane_map: LaneMap, from_lane: str, to_lane: str) -> list[str]:
    """The internal lanes of the connection from_lane -> to_lane."""
    for first in lane_map.lane(from_lane).successors:
        chain = [first]
        while lane_map.lane(chain[-1]).is_internal and to_lane not in chain:
            chain.append(lane_map.lane(chain[-1]).successors[0])
        if chain[-1] == to_lane:
            return chain[:-1]
    raise AssertionError(f"no connection {from_lane} -> {to_lane}")


def test_two_lane_traffic_light_crossing(crossing: LaneMap) -> None:
    assert crossing.junctions["C"].type == "traffic_light"
    assert crossing.lane("WC_0").width == pytest.approx(3.2)
    np.testing.assert_allclose(crossing.lane("WC_0").shape[:, 1], -4.8)
    east = _via(crossing, "WC_0", "CE_0")
    south = _via(crossing, "NC_0", "CS_0")
    west = _via(crossing, "EC_0", "CW_0")
    left = _via(crossing, "WC_1", "CN_1")  # split at an internal wait point
    assert len(east) == 1 and len(left) == 2
    assert south[0] in crossing.lane(east[0]).foe_lanes  # crossing through movements
    assert west[0] not in crossing.lane(east[0]).foe_lanes  # opposite, parallel
    assert set(west) <= set(crossing.lane(left[0]).foe_lanes)  # left turn vs oncoming
    assert crossing.lane(left[0]).link_index == crossing.lane(left[1]).link_index
    assert crossing.lane(left[1]).junction_id == "C"
    for lane in crossing.lanes.values():
        for foe in lane.foe_lanes:
            assert lane.id in crossing.lane(foe).foe_lanes


def test_nearest_junction_leaves_dead_ends_out(town01: LaneMap) -> None:
    assert nearest_junction(town01, (5.0, -3.0)).id == "C"
    # Beside the dead end of the top arm, the T is still the nearest junction.
    assert nearest_junction(town01, (0.0, 299.0)).id == "C"
    assert town01.junctions["top"].type == "dead_end"
