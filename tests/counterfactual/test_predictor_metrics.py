"""The closed loop's map-based predictor and its safety and comfort measures: known answers
on the built-in map (junction centre (0, 0); southbound lane x = -2, northbound x = +2)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from counterfactual.loop_metrics import (
    Boxes,
    box_gaps,
    comfort,
    one_box,
    overlapping,
    times_to_collision,
)
from counterfactual.predictor import PredictorConfig, lanes_along_route, predict
from counterfactual.snapshot import VehicleStates
from planner.lanemap import load_map


def _states(
    lane: str,
    s: float,
    xy: tuple[float, float],
    heading: float,
    speed: float,
    route: tuple[str, ...],
) -> VehicleStates:
    return VehicleStates(
        time=0.0,
        ids=("v",),
        lane_ids=(lane,),
        lane_s=np.array([s]),
        x=np.array([xy[0]]),
        y=np.array([xy[1]]),
        heading=np.array([heading]),
        speed=np.array([speed]),
        length=np.array([5.0]),
        width=np.array([2.1]),
        route_ahead=(route,),
    )


def test_a_car_keeps_its_speed_along_its_lane_and_route() -> None:
    lane_map = load_map("town01_t")
    # top_in_0 runs from (-2, 300) to (-2, 8): a car at y = 100 (s = 200) going south at 10 m/s.
    states = _states("top_in_0", 200.0, (-2.0, 100.0), -math.pi / 2, 10.0, ("bottom_out",))
    tracks = predict(lane_map, states, PredictorConfig())
    assert tracks.traj.shape == (1, 20, 2)
    # 5 s: 50 m on, still on its lane; 10 s: 100 m on, straight through the junction.
    np.testing.assert_allclose(tracks.traj[0, 9], [-2.0, 50.0], atol=1e-9)
    np.testing.assert_allclose(tracks.traj[0, 19], [-2.0, 0.0], atol=1e-6)
    assert tracks.valid.all()
    lanes = lanes_along_route(lane_map, "top_in_0", ("bottom_out",))
    assert lanes[0] == "top_in_0" and lanes[-1] == "bottom_out_0"
    assert all(lane_map.lanes[lid].is_internal for lid in lanes[1:-1])


def test_a_car_at_the_end_of_its_route_holds_and_is_marked_invalid() -> None:
    lane_map = load_map("town01_t")
    # bottom_out_0 ends at (-2, -300): 20 m left at 10 m/s, no route after it.
    states = _states("bottom_out_0", 272.0, (-2.0, -280.0), -math.pi / 2, 10.0, ())
    tracks = predict(lane_map, states, PredictorConfig())
    assert tracks.valid[0].tolist() == [True] * 4 + [False] * 16
    np.testing.assert_allclose(tracks.traj[0, 3], [-2.0, -300.0], atol=1e-9)
    np.testing.assert_allclose(tracks.traj[0, -1], [-2.0, -300.0], atol=1e-9)


def test_a_car_off_its_lane_starts_where_it_is_and_unknown_lanes_go_straight() -> None:
    lane_map = load_map("town01_t")
    states = _states("top_in_0", 200.0, (-1.0, 100.0), -math.pi / 2, 0.0, ("bottom_out",))
    tracks = predict(lane_map, states, PredictorConfig())
    np.testing.assert_allclose(tracks.traj[0], np.tile([-1.0, 100.0], (20, 1)))
    states = _states("nowhere_0", 0.0, (5.0, 5.0), 0.0, 2.0, ())
    tracks = predict(lane_map, states, PredictorConfig(dt=0.5, steps=4))
    np.testing.assert_allclose(tracks.traj[0], [[6, 5], [7, 5], [8, 5], [9, 5]])


def _boxes(x: list[float], y: list[float], heading: list[float], speed: list[float]) -> Boxes:
    n = len(x)
    return Boxes(
        np.array(x, float),
        np.array(y, float),
        np.array(heading, float),
        np.full(n, 5.0),
        np.full(n, 2.0),
        np.array(speed, float),
    )


def test_gaps_and_times_to_collision() -> None:
    ego = one_box(0.0, 0.0, 0.0, 5.0, 2.0, 10.0)
    # Ahead in the lane 12 m (gap 7 m), standing: closing at 10 m/s -> 0.7 s. Beside it,
    # 3 m to the left (gap 1 m), same speed: not closing. Diagonal: corner to corner.
    # Overlapping: gap 0, time 0.
    others = _boxes(
        [12.0, 0.0, 8.0, 3.0], [0.0, 3.0, 5.0, 0.5], [0.0, 0.0, 0.0, 0.3], [0.0, 10.0, 10.0, 0.0]
    )
    gaps = box_gaps(ego, others)
    np.testing.assert_allclose(gaps[:3], [7.0, 1.0, math.hypot(3.0, 3.0)], atol=1e-12)
    assert gaps[3] == 0.0
    assert overlapping(ego, others).tolist() == [False, False, False, True]
    ttc = times_to_collision(ego, others, gaps)
    assert ttc[0] == pytest.approx(0.7)
    assert ttc[1] == math.inf and ttc[2] == math.inf and ttc[3] == 0.0
    # Rotated a quarter turn, a box keeps its gap.
    turned = _boxes([0.0], [12.0], [math.pi / 2], [0.0])
    assert box_gaps(one_box(0.0, 0.0, math.pi / 2, 5.0, 2.0, 0.0), turned)[0] == pytest.approx(7.0)


def test_comfort_from_executed_speeds() -> None:
    # 10 m/s, braking at 2 m/s^2 for 0.3 s, then at 4 m/s^2: jerk (4 - 2) / 0.1 = 20 m/s^3.
    ride = comfort(np.array([10.0, 9.8, 9.6, 9.4, 9.0, 8.6]), 0.1)
    assert ride.max_decel == pytest.approx(4.0)
    assert ride.max_jerk == pytest.approx(20.0)
    assert comfort(np.array([3.0]), 0.1).max_decel == 0.0
