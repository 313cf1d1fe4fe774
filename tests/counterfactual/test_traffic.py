"""SUMO traffic through libsumo: density, conversions, ground-truth futures, seeding, errors."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from counterfactual.config import TrafficConfig
from counterfactual.network import edge_graph
from counterfactual.snapshot import Snapshot
from counterfactual.traffic import TrafficError, simulate
from planner.lanemap import LaneMap, resolve_map_path

VEHICLES = 40
SNAPSHOTS = 4


def run(
    vehicles: int = VEHICLES,
    seed: int = 11,
    rng_seed: int = 5,
    snapshots: int = SNAPSHOTS,
    config: TrafficConfig | None = None,
) -> list[Snapshot]:
    return list(
        simulate(
            resolve_map_path("town01_t"),
            edge_graph("town01_t"),
            config or TrafficConfig(),
            vehicles,
            seed,
            np.random.default_rng(rng_seed),
            snapshots,
        )
    )


@pytest.fixture(scope="module")
def snapshots() -> list[Snapshot]:
    return run()


def test_snapshots_after_the_warm_up_at_the_interval(snapshots: list[Snapshot]) -> None:
    config = TrafficConfig()
    times = np.array([s.time for s in snapshots])
    assert len(snapshots) == SNAPSHOTS
    assert times[0] >= config.warmup_min
    assert np.allclose(np.diff(times), config.snapshot_interval)
    for s in snapshots:
        s.validate()
        # The count is reached and kept: a vehicle that has just left is replaced at an entry
        # within a step or two.
        assert VEHICLES - 3 <= len(s) <= VEHICLES
        assert len(set(s.ids)) == len(s)
        assert s.future_xy.shape == (len(s), 20, 2)
        assert s.classes == ("vehicle",) * len(s)
        assert np.all(s.length == 5.0) and np.all(s.width == 2.1)


def test_centres_lie_on_the_lanes_at_sumos_lane_position(
    snapshots: list[Snapshot], town01: LaneMap
) -> None:
    """The converted centre (front bumper minus half the length along the heading) is where
    SUMO's own lane position puts it: lane start + (lane position - length / 2) along the lane;
    the heading (compass angle converted) is the lane's direction."""
    checked = 0
    for s in snapshots:
        for i, lane_id in enumerate(s.lane_ids):
            lane = town01.lanes[lane_id]
            if lane.is_internal or s.lane_s[i] < 0.5 * s.length[i]:
                continue  # SUMO's angle is that of its back-to-front line until wholly on a lane
            start, end = lane.shape[0], lane.shape[-1]
            direction = (end - start) / np.hypot(*(end - start))
            expected = start + s.lane_s[i] * direction
            assert (s.x[i], s.y[i]) == pytest.approx(tuple(expected), abs=1e-6)
            lane_heading = np.arctan2(direction[1], direction[0])
            assert abs(np.angle(np.exp(1j * (s.heading[i] - lane_heading)))) < 1e-9
            assert -np.pi <= s.heading[i] < np.pi
            assert 0.0 <= s.speed[i] <= lane.speed_limit + 1e-6
            checked += 1
    assert checked > 100


def test_futures_are_the_later_positions_of_the_same_run(snapshots: list[Snapshot]) -> None:
    """Snapshots are 5 s apart and futures 0.5 s apart: point k = 9 of a snapshot is the next
    snapshot's position, point 19 the one after."""
    for a, b, k in [(0, 1, 9), (1, 2, 9), (0, 2, 19), (1, 3, 19)]:
        now, later = snapshots[a], snapshots[b]
        common = [vid for vid in now.ids if vid in later.ids]
        assert len(common) > VEHICLES // 2
        for vid in common:
            i, j = now.ids.index(vid), later.ids.index(vid)
            assert now.future_valid[i, k]
            assert tuple(now.future_xy[i, k]) == (later.x[j], later.y[j])


def test_future_steps_are_physical(snapshots: list[Snapshot]) -> None:
    for s in snapshots:
        path = np.concatenate([np.stack([s.x, s.y], -1)[:, None], s.future_xy], axis=1)
        step = np.hypot(*np.diff(path, axis=1).transpose(2, 0, 1))
        assert np.all(step <= 13.89 * 0.5 + 1e-6)  # never faster than the speed limit


def test_vehicles_leaving_the_network_hold_their_last_position(
    snapshots: list[Snapshot],
) -> None:
    left = 0
    for s in snapshots:
        for i in np.flatnonzero(~s.future_valid.all(axis=1)):
            valid = s.future_valid[i]
            first_gone = int(np.argmin(valid))
            assert not valid[first_gone:].any()  # once gone, gone
            last = s.future_xy[i, first_gone - 1] if first_gone else np.array([s.x[i], s.y[i]])
            assert np.all(s.future_xy[i, first_gone:] == last)
            assert max(abs(last[0]), abs(last[1])) > 280.0  # at a dead end
            left += 1
    assert left > 0


def test_same_seeds_same_traffic(snapshots: list[Snapshot]) -> None:
    again = run()
    for a, b in zip(snapshots, again, strict=True):
        assert a.ids == b.ids and a.lane_ids == b.lane_ids and a.time == b.time
        for name in ("x", "y", "heading", "speed", "lane_s", "future_xy", "future_valid"):
            assert np.array_equal(getattr(a, name), getattr(b, name)), name


def test_other_seeds_other_traffic(snapshots: list[Snapshot]) -> None:
    for other in (run(seed=12, snapshots=1), run(rng_seed=6, snapshots=1)):
        assert not np.array_equal(other[0].x, snapshots[0].x[: len(other[0])])


def test_a_sumo_error_is_a_traffic_error_and_sumo_recovers() -> None:
    broken = dataclasses.replace(TrafficConfig(), extra_sumo_args=("--no-such-option", "1"))
    with pytest.raises(TrafficError, match="SUMO did not start"):
        run(config=broken)
    assert len(run(vehicles=5, snapshots=1)[0]) == 5


def test_an_abandoned_run_closes_sumo() -> None:
    runner = simulate(
        resolve_map_path("town01_t"),
        edge_graph("town01_t"),
        TrafficConfig(),
        5,
        1,
        np.random.default_rng(0),
        3,
    )
    next(runner)
    runner.close()
    assert len(run(vehicles=5, snapshots=1)[0]) == 5
