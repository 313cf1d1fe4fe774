"""The ego's placement and its objects, on empty and on crowded snapshots."""

from __future__ import annotations

import math

import numpy as np
import pytest

from counterfactual.config import ConfigError, EgoConfig
from counterfactual.network import lane_point, road_graph
from counterfactual.sampling import (
    EgoSample,
    SamplingError,
    approach_junctions,
    approach_lanes,
    build_scenario,
    ego_junctions,
    headway_short,
    place_before_junction,
    place_goal,
    sample_ego,
    select_objects,
    stop_line_offset,
)
from counterfactual.snapshot import Snapshot
from planner.lanemap import LaneMap
from planner.route import find_route

STOP_LINE = math.hypot(2.0, 8.0)  # [m] from an incoming lane's end to the junction centre


def snapshot(town01: LaneMap, cars: list[tuple[str, float, float]]) -> Snapshot:
    """Cars (lane id, centre s [m], speed [m/s]) standing still in their future."""
    points = [lane_point(town01.lanes[lid], s) for lid, s, _ in cars]
    n = len(cars)
    xy = np.array([[p.x, p.y] for p in points]).reshape(n, 2)
    return Snapshot(
        time=0.0,
        ids=tuple(f"v{i}" for i in range(n)),
        classes=("vehicle",) * n,
        lane_ids=tuple(lid for lid, _, _ in cars),
        lane_s=np.array([s for _, s, _ in cars], dtype=float),
        x=xy[:, 0].copy(),
        y=xy[:, 1].copy(),
        heading=np.array([p.heading for p in points], dtype=float),
        speed=np.array([v for _, _, v in cars], dtype=float),
        length=np.full(n, 5.0),
        width=np.full(n, 2.1),
        future_dt=0.5,
        future_xy=np.repeat(xy[:, None, :], 20, axis=1),
        future_valid=np.ones((n, 20), dtype=bool),
    )


def test_approaches_of_the_t_junction(town01: LaneMap) -> None:
    assert approach_junctions(town01) == ["C"]
    assert set(approach_lanes(town01, "C")) == {"top_in_0", "bottom_in_0", "left_in_0"}
    assert stop_line_offset(town01, "left_in_0", "C") == pytest.approx(math.hypot(8.0, 2.0))


def test_a_chosen_junction_must_have_an_approach(town01: LaneMap) -> None:
    assert ego_junctions(town01, "town01_t", EgoConfig()) == ["C"]
    assert ego_junctions(town01, "town01_t", EgoConfig(junction="C")) == ["C"]
    with pytest.raises(ConfigError, match="'top' of map town01_t has no drivable approach"):
        ego_junctions(town01, "town01_t", EgoConfig(junction="top"))  # a dead end
    with pytest.raises(ConfigError, match=r"'X' is not a junction of map town01_t \(.*: C\)"):
        ego_junctions(town01, "town01_t", EgoConfig(junction="X"))
    with pytest.raises(ConfigError, match="non-empty"):
        EgoConfig(junction=" ").validate()


@pytest.mark.parametrize("distance", [15.0, 32.5, 50.0])
def test_place_before_junction_measures_the_driving_distance(
    town01: LaneMap, distance: float
) -> None:
    p = place_before_junction(town01, "left_in_0", "C", distance, np.random.default_rng(0))
    assert p is not None
    assert 292.0 - p.s + math.hypot(8.0, 2.0) == pytest.approx(distance)
    assert p.y == pytest.approx(-2.0) and p.heading == pytest.approx(0.0)
    assert place_before_junction(town01, "left_in_0", "C", 5.0, np.random.default_rng(0)) is None


@pytest.mark.parametrize("seed", range(6))
def test_place_goal_follows_a_route_of_the_drawn_length(town01: LaneMap, seed: int) -> None:
    start = lane_point(town01.lanes["bottom_in_0"], 250.0)
    goal = place_goal(town01, start, 220.0, np.random.default_rng(seed))
    assert goal.lane_id in {"top_out_0", "left_out_0"}
    route = find_route(town01, np.array([start.x, start.y]), start.heading,
                       np.array([goal.x, goal.y]))  # fmt: skip
    assert route.length == pytest.approx(220.0, abs=1e-6)


def test_goal_beyond_the_dead_end_stays_on_the_exit_arm(town01: LaneMap) -> None:
    start = lane_point(town01.lanes["top_in_0"], 260.0)
    goal = place_goal(town01, start, 5000.0, np.random.default_rng(1))
    lane = town01.lanes[goal.lane_id]
    assert goal.lane_id in {"left_out_0", "bottom_out_0"}
    assert goal.s == pytest.approx(lane.length - 1.0)


@pytest.mark.parametrize("seed", range(20))
def test_sampled_ego_follows_the_papers_ranges(town01: LaneMap, seed: int) -> None:
    config = EgoConfig()
    ego = sample_ego(town01, "town01_t", snapshot(town01, []), config, np.random.default_rng(seed))
    lane = town01.lanes[ego.start.lane_id]
    assert ego.start.lane_id in approach_lanes(town01, "C")
    assert 15.0 <= ego.distance_to_junction <= 50.0
    remaining = lane.length - ego.start.s + stop_line_offset(town01, lane.id, "C")
    assert remaining == pytest.approx(ego.distance_to_junction)
    assert 0.0 <= ego.speed <= lane.speed_limit
    assert 200.0 - 1e-6 <= ego.goal_distance <= 250.0 + 1e-6
    assert not town01.lanes[ego.goal.lane_id].is_internal
    assert ego.route[0] == ego.start.lane_id and ego.route[-1] == ego.goal.lane_id
    state = ego.state()
    assert (state.x, state.y, state.heading) == (ego.start.x, ego.start.y, ego.start.heading)


@pytest.mark.parametrize("seed", range(3))
def test_the_chosen_junction_changes_nothing_on_a_one_junction_map(
    town01: LaneMap, seed: int
) -> None:
    snap = snapshot(town01, [])
    drawn = sample_ego(town01, "town01_t", snap, EgoConfig(), np.random.default_rng(seed))
    chosen = EgoConfig(junction="C")
    named = sample_ego(town01, "town01_t", snap, chosen, np.random.default_rng(seed))
    assert (named.start, named.goal, named.speed) == (drawn.start, drawn.goal, drawn.speed)


def test_same_generator_state_gives_the_same_ego(town01: LaneMap) -> None:
    snap = snapshot(town01, [])
    a = sample_ego(town01, "town01_t", snap, EgoConfig(), np.random.default_rng(42))
    b = sample_ego(town01, "town01_t", snap, EgoConfig(), np.random.default_rng(42))
    assert a.start == b.start and a.goal == b.goal and a.speed == b.speed


def test_ego_is_never_placed_on_a_car(town01: LaneMap) -> None:
    # A queue every 7.5 m (SUMO's standstill spacing) on two approaches leaves only the third.
    queue = [(lid, 292.0 - 2.5 - 7.5 * k, 0.0) for lid in ("top_in_0", "left_in_0")
             for k in range(10)]  # fmt: skip
    snap = snapshot(town01, queue)
    for seed in range(10):
        ego = sample_ego(town01, "town01_t", snap, EgoConfig(), np.random.default_rng(seed))
        assert ego.start.lane_id == "bottom_in_0"


def test_a_headway_keeps_the_time_gap_to_the_car_ahead_and_the_car_behind(
    town01: LaneMap,
) -> None:
    # Ego at s = 200 m of top_in_0, 5 m long: boxes 5 m long meet at 5 m between centres.
    ego = lane_point(town01.lanes["top_in_0"], 200.0)
    size, gap = (5.0, 2.1), (1.0, 1.0)
    # A standing car 17 m ahead (box gap 12 m): 1 m + 1 s at 10 m/s fits, at 12 m/s not.
    ahead = snapshot(town01, [("top_in_0", 217.0, 0.0)])
    assert not headway_short(ego, 10.0, size, ahead, gap)
    assert headway_short(ego, 12.0, size, ahead, gap)
    # A car 17 m behind: its own speed counts, not the ego's.
    behind = snapshot(town01, [("top_in_0", 183.0, 12.0)])
    assert headway_short(ego, 0.0, size, behind, gap)
    assert not headway_short(ego, 13.0, size, snapshot(town01, [("top_in_0", 183.0, 10.0)]), gap)
    # A car in another lane does not count.
    assert not headway_short(ego, 13.0, size, snapshot(town01, [("left_in_0", 200.0, 13.0)]), gap)


def test_the_headway_is_drawn_again_with_the_same_draws(town01: LaneMap) -> None:
    # Without cars the headway changes nothing; with a fast car behind on every approach, no
    # ego starts within its 1 s gap.
    empty = snapshot(town01, [])
    for seed in range(5):
        a = sample_ego(town01, "town01_t", empty, EgoConfig(), np.random.default_rng(seed))
        b = sample_ego(
            town01, "town01_t", empty, EgoConfig(headway=1.0), np.random.default_rng(seed)
        )
        assert (a.start, a.speed, a.goal) == (b.start, b.speed, b.goal)
    cars = [(lid, s, 13.0) for lid in ("top_in_0", "left_in_0", "bottom_in_0")
            for s in (250.0, 230.0)]  # fmt: skip
    snap = snapshot(town01, cars)
    for seed in range(10):
        ego = sample_ego(
            town01, "town01_t", snap, EgoConfig(headway=1.0), np.random.default_rng(seed)
        )
        assert not headway_short(
            ego.start, ego.speed, (5.0, 2.1), snapshot(town01, cars), (1.0, 1.0)
        )
    with pytest.raises(ConfigError, match="headway"):
        EgoConfig(headway=-1.0).validate()


def test_no_free_position_is_a_sampling_error(town01: LaneMap) -> None:
    queue = [(lid, 292.0 - 2.5 - 6.0 * k, 0.0)
             for lid in ("top_in_0", "left_in_0", "bottom_in_0") for k in range(12)]  # fmt: skip
    with pytest.raises(SamplingError, match="no free ego position"):
        sample_ego(town01, "town01_t", snapshot(town01, queue), EgoConfig(max_attempts=30),
                   np.random.default_rng(0))  # fmt: skip


def test_objects_within_the_road_distance(town01: LaneMap) -> None:
    start = lane_point(town01.lanes["top_in_0"], 260.0)  # (-2, 40), 32 m before the stop line
    goal = lane_point(town01.lanes["bottom_out_0"], 180.0)
    ego = EgoSample("C", np.zeros(2), start, 8.0, 32.0 + STOP_LINE, goal, 262.0,
                    ("top_in_0", ":C_1_0", "bottom_out_0"), 5.0, 2.1)  # fmt: skip
    cars = [
        ("top_out_0", 50.0, 10.0),  # oncoming on the ego's road, 18 m away
        ("left_in_0", 200.0, 5.0),  # (-100, -2): 32 + 92 m and two stop lines
        ("bottom_out_0", 280.0, 10.0),  # 280 m past the junction: beyond 300 m
    ]
    snap = snapshot(town01, cars)
    idx, dist = select_objects(road_graph("town01_t"), ego, snap, 300.0)
    assert list(idx) == [0, 1]
    assert dist == pytest.approx([18.0, 124.0 + 2.0 * STOP_LINE])
    scene = build_scenario("town01_t", ego, snap, idx)
    assert scene.objects.ids == ("v0", "v1")
    assert np.array_equal(scene.objects.traj, snap.future_xy[idx])
    assert np.array_equal(scene.objects.valid, snap.future_valid[idx])
    assert scene.ego == ego.state()
    scene.check_map()
