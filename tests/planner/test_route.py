"""Routing on the built-in T-junction: all six movements, start/goal placement, errors."""

import math

import numpy as np
import pytest

from planner.lanemap import LaneMap
from planner.route import RouteError, find_route, goal_lane, start_lane

SOUTH, NORTH, EAST = -math.pi / 2, math.pi / 2, 0.0


@pytest.mark.parametrize(
    ("ego", "heading", "goal", "lanes"),
    [
        ((-2.0, 40.0), SOUTH, (-2.0, -250.0), ("top_in_0", ":C_1_0", "bottom_out_0")),
        ((-2.0, 40.0), SOUTH, (-250.0, 2.0), ("top_in_0", ":C_0_0", "left_out_0")),
        ((2.0, -40.0), NORTH, (2.0, 250.0), ("bottom_in_0", ":C_2_0", "top_out_0")),
        ((2.0, -40.0), NORTH, (-250.0, 2.0), ("bottom_in_0", ":C_3_0", ":C_6_0", "left_out_0")),
        ((-40.0, -2.0), EAST, (2.0, 250.0), ("left_in_0", ":C_5_0", "top_out_0")),
        ((-40.0, -2.0), EAST, (-2.0, -250.0), ("left_in_0", ":C_4_0", "bottom_out_0")),
    ],
    ids=["top->bottom", "top->left", "bottom->top", "bottom->left", "left->top", "left->bottom"],
)
def test_six_movements(
    town01: LaneMap,
    ego: tuple[float, float],
    heading: float,
    goal: tuple[float, float],
    lanes: tuple[str, ...],
) -> None:
    route = find_route(town01, ego, heading, goal)
    assert route.lane_ids == lanes
    # Ego 40 m before the junction edge at 8 m: 32 m to go on the first lane; the goal is
    # 250 m out, 242 m along the last lane.
    assert route.start_s == pytest.approx(260.0)
    assert route.goal_s == pytest.approx(242.0)
    internal = sum(town01.lane(lane_id).length for lane_id in lanes[1:-1])
    assert route.length == pytest.approx(32.0 + internal + 242.0)
    np.testing.assert_array_equal(route.goal_xy, goal)


def test_straight_route_length(town01: LaneMap) -> None:
    assert find_route(town01, (-2.0, 40.0), SOUTH, (-2.0, -250.0)).length == pytest.approx(290.0)


def test_goal_ahead_on_the_same_lane(town01: LaneMap) -> None:
    route = find_route(town01, (-2.0, 200.0), SOUTH, (-2.0, 100.0))
    assert route.lane_ids == ("top_in_0",)
    assert (route.start_s, route.goal_s, route.length) == pytest.approx((100.0, 200.0, 100.0))


def test_goal_behind_on_the_same_lane_is_unreachable(town01: LaneMap) -> None:
    with pytest.raises(RouteError, match="goal is unreachable") as info:
        find_route(town01, (-2.0, 100.0), SOUTH, (-2.0, 200.0))
    assert info.value.field == "ego.goal"


def test_goal_on_the_opposite_lane_is_unreachable(town01: LaneMap) -> None:
    # No U-turns at the dead ends: northbound traffic never reaches the southbound lane.
    with pytest.raises(RouteError, match="unreachable") as info:
        find_route(town01, (2.0, -40.0), NORTH, (-2.0, -100.0))
    assert info.value.field == "ego.goal"


def test_start_lane_respects_heading(town01: LaneMap) -> None:
    north = start_lane(town01, (2.0, 40.0), NORTH)
    assert north.lane_id == "top_out_0"
    assert north.s == pytest.approx(32.0)
    # Within 45 deg still agrees; heading given outside [-pi, pi) is wrapped.
    assert start_lane(town01, (2.0, 40.0), NORTH + math.radians(40)).lane_id == "top_out_0"
    assert start_lane(town01, (2.0, 40.0), NORTH + 2 * math.pi).lane_id == "top_out_0"
    # x = 0 is 2 m from both lanes: the heading picks the southbound one.
    assert start_lane(town01, (0.0, 40.0), SOUTH).lane_id == "top_in_0"


@pytest.mark.parametrize("heading", [SOUTH, EAST, NORTH + math.radians(50)])
def test_heading_against_traffic(town01: LaneMap, heading: float) -> None:
    with pytest.raises(RouteError, match="ego heading is against traffic") as info:
        start_lane(town01, (2.0, 40.0), heading)
    assert info.value.field == "ego"
    assert str(info.value).startswith("ego: ")


def test_ego_off_the_road(town01: LaneMap) -> None:
    with pytest.raises(RouteError, match="ego is off the road") as info:
        find_route(town01, (50.0, 50.0), NORTH, (2.0, 250.0))
    assert info.value.field == "ego"
    assert "\n" not in str(info.value)
    # Half the lane width plus 1 m: 3 m from the centre line is on the road, 3.5 m is not.
    assert start_lane(town01, (5.0, 100.0), NORTH).lane_id == "top_out_0"
    with pytest.raises(RouteError, match="off the road"):
        start_lane(town01, (5.5, 100.0), NORTH)


def test_goal_off_the_road(town01: LaneMap) -> None:
    with pytest.raises(RouteError, match="goal is off the road") as info:
        find_route(town01, (-2.0, 40.0), SOUTH, (50.0, -100.0))
    assert info.value.field == "ego.goal"
    assert str(info.value).startswith("ego.goal: goal is off the road")
    assert goal_lane(town01, (-4.9, -100.0)).lane_id == "bottom_out_0"
    with pytest.raises(RouteError, match="goal is off the road"):
        goal_lane(town01, (-5.1, -100.0))


def test_goal_prefers_normal_lanes(town01: LaneMap) -> None:
    # 0.5 m before the junction: the internal lane :C_1_0 passes right through the goal, but
    # the normal lane top_in_0, ending 0.5 m away, is preferred.
    match = goal_lane(town01, (-2.0, 7.5))
    assert match.lane_id == "top_in_0"
    assert match.s == pytest.approx(292.0)
    # Deep inside the junction only internal lanes are close.
    assert town01.lane(goal_lane(town01, (-2.0, 0.0)).lane_id).is_internal


def test_ego_inside_the_junction(town01: LaneMap) -> None:
    # At (-2, 5) the straight :C_1_0 and the right turn :C_0_0 overlap; the goal decides.
    right = find_route(town01, (-2.0, 5.0), SOUTH, (-250.0, 2.0))
    assert right.lane_ids == (":C_0_0", "left_out_0")
    straight = find_route(town01, (-2.0, 5.0), SOUTH, (-2.0, -100.0))
    assert straight.lane_ids == (":C_1_0", "bottom_out_0")
    assert straight.length == pytest.approx(13.0 + 92.0)


def test_route_error_is_a_value_error() -> None:
    error = RouteError("ego", "ego is off the road:\n far away")
    assert isinstance(error, ValueError)
    assert error.field == "ego"
    assert str(error) == "ego: ego is off the road: far away"


def test_invalid_positions(town01: LaneMap) -> None:
    with pytest.raises(RouteError) as info:
        find_route(town01, (math.nan, 0.0), SOUTH, (-2.0, -100.0))
    assert info.value.field == "ego"
    with pytest.raises(RouteError) as info:
        find_route(town01, (-2.0, 40.0), SOUTH, (1.0, 2.0, 3.0))
    assert info.value.field == "ego.goal"


def test_goal_on_the_neighbouring_lane_of_a_two_lane_road(crossing: LaneMap) -> None:
    # Ego in the right lane (y = -4.8); the goal lies in the left lane (y = -1.6) beyond the
    # crossing. No lane changes are planned, so the route ends on the ego's lane of the goal's
    # road, at the goal's projection.
    route = find_route(crossing, (-100.0, -4.8), EAST, (150.0, -1.6))
    assert route.lane_ids[0] == "WC_0"
    assert route.lane_ids[-1] == "CE_0"
    assert len(route.lane_ids) == 3
    assert route.goal_s == pytest.approx(150.0 - crossing.lane("CE_0").shape[0, 0])
    assert route.length == pytest.approx(250.0)


def test_left_turn_only_from_the_left_lane(crossing: LaneMap) -> None:
    route = find_route(crossing, (-100.0, -1.6), EAST, (1.6, 150.0))
    assert route.lane_ids[0] == "WC_1"
    assert route.lane_ids[-1] == "CN_1"
    assert len(route.lane_ids) == 4  # through the internal wait point
    with pytest.raises(RouteError, match="unreachable"):
        find_route(crossing, (-100.0, -4.8), EAST, (1.6, 150.0))


def test_a_goal_behind_the_ego_around_a_block_is_refused_as_a_loop(carla_map: LaneMap) -> None:
    # On CARLA's Town01 (two generated scenarios): the goal 37 m behind the ego on its own lane
    # -2_0, reached only around the block (205 m); the path would pass the ego's position
    # twice, and positions on it would be ambiguous (the ego was placed on the second pass,
    # past the goal, and the empty-scene plan fell back to an emergency stop).
    with pytest.raises(RouteError, match="comes back to the ego's position on lane -2_0") as err:
        find_route(carla_map, np.array([107.93, 330.66]), math.pi, np.array([145.02, 330.66]))
    assert err.value.field == "ego.goal"
    # At the start of a junction, its goal 2.7 m behind it on the lane that ends there: no
    # lane is passed twice, but the route's last lane ends at the ego.
    with pytest.raises(RouteError, match="comes back to the ego's position on lane 2_0"):
        find_route(carla_map, np.array([145.02, 326.66]), 0.0, np.array([142.36, 326.66]))
    # A goal 200 m ahead around the same block is planned.
    route = find_route(carla_map, np.array([107.93, 330.66]), math.pi, np.array([2.0, 200.0]))
    assert route.length > 100.0
