"""Road geometry on the built-in T-junction: points on lanes, routes, road distances, area."""

from __future__ import annotations

import math

import numpy as np
import pytest

from counterfactual.network import (
    edge_graph,
    lane_point,
    map_area_km2,
    next_normal_lanes,
    previous_normal_lanes,
    road_graph,
)
from planner.lanemap import LaneMap

# From the end of every incoming lane to the junction centre: |(+-2, 8)| or |(-8, -2)|.
STOP_LINE = math.hypot(2.0, 8.0)


def test_lane_point_interpolates_along_the_centre_line(town01: LaneMap) -> None:
    p = lane_point(town01.lanes["top_in_0"], 100.0)
    assert (p.x, p.y) == pytest.approx((-2.0, 200.0))
    assert p.heading == pytest.approx(-math.pi / 2)
    end = lane_point(town01.lanes["left_in_0"], 1.0e6)  # clipped to the lane
    assert (end.x, end.y, end.s) == pytest.approx((-8.0, -2.0, 292.0))


def test_map_area_is_the_bounding_box(town01: LaneMap) -> None:
    # x from -300 to the junction outline at +4, y from -300 to 300.
    assert map_area_km2(town01) == pytest.approx(0.304 * 0.600)


def test_lanes_around_the_junction(town01: LaneMap) -> None:
    nexts = dict(next_normal_lanes(town01, "left_in_0"))
    assert set(nexts) == {"top_out_0", "bottom_out_0"}
    assert nexts["top_out_0"] == pytest.approx(town01.lanes[":C_5_0"].length)
    assert next_normal_lanes(town01, "top_out_0") == []
    assert {lid for lid, _ in previous_normal_lanes(town01, "left_out_0")} == {
        "top_in_0",
        "bottom_in_0",
    }


def test_edge_graph_has_the_six_movements() -> None:
    graph = edge_graph("town01_t")
    assert set(graph.sources) == {"top_in", "bottom_in", "left_in"}
    movements = {(e, n) for e, nexts in zip(graph.edges, graph.successors, strict=True)
                 for n in nexts}  # fmt: skip
    assert movements == {
        ("top_in", "left_out"),
        ("top_in", "bottom_out"),
        ("bottom_in", "top_out"),
        ("bottom_in", "left_out"),
        ("left_in", "top_out"),
        ("left_in", "bottom_out"),
    }


@pytest.mark.parametrize("seed", range(5))
def test_random_routes_are_movements_to_a_dead_end(seed: int) -> None:
    graph = edge_graph("town01_t")
    rng = np.random.default_rng(seed)
    for start in graph.sources:
        route = graph.random_route(start, rng, max_length=10_000.0)
        assert len(route) == 2 and route[1] in graph.successors[graph.index(start)]
    assert graph.random_route("top_out", rng, 10_000.0) == ("top_out",)


def _point(lane_id: str, s: float, town01: LaneMap):
    p = lane_point(town01.lanes[lane_id], s)
    return road_graph("town01_t").point(lane_id, s, (p.x, p.y))


def test_road_distance_through_the_junction(town01: LaneMap) -> None:
    graph = road_graph("town01_t")
    ego = _point("top_in_0", 260.0, town01)  # (-2, 40): 32 m before the stop line
    car = _point("left_in_0", 200.0, town01)  # (-100, -2): 92 m before the stop line
    assert graph.between(ego, car) == pytest.approx(32.0 + 92.0 + 2.0 * STOP_LINE)
    assert graph.between(car, ego) == graph.between(ego, car)


def test_road_distance_along_one_road_either_direction(town01: LaneMap) -> None:
    graph = road_graph("town01_t")
    ego = _point("top_in_0", 260.0, town01)  # y = 40, southbound
    ahead_same_lane = _point("top_in_0", 280.0, town01)  # y = 20
    behind = _point("top_in_0", 100.0, town01)  # y = 200
    oncoming = _point("top_out_0", 92.0, town01)  # y = 100, northbound
    assert graph.between(ego, ahead_same_lane) == pytest.approx(20.0)
    assert graph.between(ego, behind) == pytest.approx(160.0)
    assert graph.between(ego, oncoming) == pytest.approx(60.0)


def test_road_distance_into_the_junction(town01: LaneMap) -> None:
    graph = road_graph("town01_t")
    ego = _point("bottom_in_0", 242.0, town01)  # (2, -58): 50 m before the stop line
    inside = graph.point(":C_1_0", 8.0, (-2.0, 0.0))  # straight through, at the centre line
    assert graph.between(ego, inside) == pytest.approx(50.0 + STOP_LINE + 2.0)
