"""Rows in the authors' format rebuilt as one-object scenes on Town01 (maps/town01), and the
--relabel command line on a small hand-written CSV (no rows from ../shared)."""

from __future__ import annotations

import dataclasses
import json
import math
import os
from pathlib import Path

import numpy as np
import pytest

from counterfactual import relevance
from counterfactual.authors import (
    AUTHORS_CENTRE,
    COLUMNS,
    RebuildConfig,
    agreement,
    curve_limits,
    drive_to,
    junction_sides,
    lane_samples,
    path_to,
    place,
    point_beyond,
    polar,
    rebuild_row,
    sumo_heading_bin,
)
from counterfactual.compare import main
from counterfactual.network import lane_point
from planner import plan
from planner.frenet import build_reference_path
from planner.lanemap import LaneMap, load_map
from planner.obstacles import Decision

CONFIG = RebuildConfig()
REFERENCE = (
    Path(__file__).resolve().parents[3]
    / "shared"
    / "reference"
    / "authors-causal-dataset-sample.csv"
)
TOP, LEFT, BOTTOM, RIGHT = 0, 1, 2, 3
EAST, SOUTH, WEST, NORTH = 0, 1, 2, 3


@pytest.fixture(scope="module")
def town01() -> LaneMap:
    return load_map("town01")


# A car standing 20 m up the top arm.
STANDING = {
    "obj_initial_distance": 20.0,
    "obj_initial_angle": TOP,
    "obj_initial_orientation": SOUTH,
    "obj_initial_speed": 0.0,
    "obj_final_distance": 20.0,
    "obj_final_angle": TOP,
}


def row(**values: float) -> dict[str, float]:
    """A row of the authors' format: the ego 40 m up the top arm at 10 m/s going straight on
    (10 s later 60 m down the bottom arm), unless given."""
    base = {
        "ego_distance": 40.0,
        "ego_angle": TOP,
        "ego_speed": 10.0,
        "ego_orientation": SOUTH,
        "goal_distance": 60.0,
        "goal_angle": BOTTOM,
        "relevance": 0.0,
    }
    return base | values


def test_heading_bins_follow_sumos_angle() -> None:
    """SUMO's angle is clockwise from north: a car heading south is at 180 degrees, bin 1."""
    headings = np.array(
        [0.0, -math.pi / 2, math.pi, math.pi / 2, math.radians(40.0), math.radians(50.0)]
    )
    assert sumo_heading_bin(headings).tolist() == [EAST, SOUTH, WEST, NORTH, EAST, NORTH]


def test_sides_are_the_ts_arms_and_the_missing_right(town01: LaneMap) -> None:
    sides = np.degrees(junction_sides(town01, "278"))
    assert sides == pytest.approx([90.0, 180.0, -90.0, 0.0], abs=15.0)
    centre = np.asarray(AUTHORS_CENTRE)
    points = centre + np.array([[0.0, 30.0], [-30.0, 0.0], [0.0, -30.0], [2.5, 0.5]])
    distance, side = polar(points, centre, junction_sides(town01, "278"))
    assert side.tolist() == [TOP, LEFT, BOTTOM, RIGHT]
    assert distance == pytest.approx([30.0, 30.0, 30.0, math.hypot(2.5, 0.5)])


@pytest.mark.parametrize(("lane_id", "s"), [("-17_0", 20.0), ("18_0", 5.0), ("-4_0", 150.0)])
def test_polar_round_trip(town01: LaneMap, lane_id: str, s: float) -> None:
    """A lane point -> (distance, side, heading bin) -> the same lane point."""
    point = lane_point(town01.lanes[lane_id], s)
    distance, side = polar(
        np.array([point.x, point.y]), AUTHORS_CENTRE, junction_sides(town01, "278")
    )
    placed = place(
        town01, CONFIG, float(distance[0]), int(side[0]), int(sumo_heading_bin(point.heading))
    )
    assert placed is not None
    assert placed.lane_id == lane_id
    assert math.hypot(placed.x - point.x, placed.y - point.y) < 0.1


def test_nothing_is_placed_where_no_lane_heads_that_way(town01: LaneMap) -> None:
    assert place(town01, CONFIG, 30.0, TOP, EAST) is None  # the top arm runs north-south
    assert lane_samples(town01, CONFIG).road.min() == 0.0


def test_the_goal_is_the_first_point_ahead_at_its_distance(town01: LaneMap) -> None:
    ego = place(town01, CONFIG, 40.0, TOP, SOUTH)
    assert ego is not None and ego.lane_id == "-17_0"
    straight = path_to(town01, CONFIG, ego, 60.0, BOTTOM)
    assert straight is not None
    assert straight.length == pytest.approx(100.0, abs=3.0)
    turn = path_to(town01, CONFIG, ego, 30.0, LEFT)  # the right turn into the stem
    assert turn is not None and any(lid.startswith(":278") for lid in turn.lane_ids)
    assert path_to(town01, CONFIG, ego, 45.0, TOP) is None  # behind it


def test_a_point_beyond_goes_straight_on(town01: LaneMap) -> None:
    lane = town01.lanes["-17_0"]
    start = lane_point(lane, lane.length - 40.0)
    assert point_beyond(town01, start, 10.0).s == pytest.approx(start.s + 10.0)
    on = point_beyond(town01, start, 100.0)  # through the T, 60 m down the bottom arm
    assert abs(on.heading + math.pi / 2) < 0.1
    distance, side = polar(np.array([on.x, on.y]), AUTHORS_CENTRE, junction_sides(town01, "278"))
    assert side[0] == BOTTOM and 40.0 < distance[0] < 80.0


def test_a_turning_car_slows_to_the_curve_speed(town01: LaneMap) -> None:
    """From the stem, left into the bottom arm: the SUMO-like drive slows on the turn to about
    sqrt(a_lat / kappa) and covers its path in 10 s."""
    start = place(town01, CONFIG, 40.0, LEFT, EAST)
    assert start is not None
    lane_path = path_to(town01, CONFIG, start, 50.0, BOTTOM)
    assert lane_path is not None
    path = build_reference_path(town01, lane_path.lane_ids)
    s0 = float(path.to_frenet(np.array([start.x, start.y]))[0])
    ahead = path.s >= s0
    limit = curve_limits(path, CONFIG)[ahead]
    motion = drive_to(path.s[ahead] - s0, limit, 12.0, lane_path.length, CONFIG)
    assert motion is not None and not motion.held
    assert motion.s[-1] == pytest.approx(lane_path.length, abs=0.05)
    assert limit.min() < 0.8 * limit.max()  # the curve limit binds in the turn
    assert motion.v.min() < 0.8 * 12.0 and motion.v.min() <= limit.min() * motion.speed_factor + 0.3
    # a final point nearer than braking at 4.5 m/s^2 from 12 m/s (16 m): it stops there
    held = drive_to(path.s[ahead] - s0, limit, 12.0, 10.0, CONFIG)
    assert held is not None and held.held
    assert held.s[-1] == pytest.approx(10.0) and held.v[-1] == 0.0
    # a little farther: a steady slow drive (a small speed factor), not a stop
    slow = drive_to(path.s[ahead] - s0, limit, 12.0, 30.0, CONFIG)
    assert slow is not None and not slow.held and 0.0 < slow.speed_factor < 0.2
    assert slow.s[-1] == pytest.approx(30.0, abs=0.05) and slow.v[-1] > 0.5


def test_a_car_stopped_ahead_on_the_egos_lane_is_relevant(town01: LaneMap) -> None:
    rebuilt = rebuild_row(row() | STANDING, town01, CONFIG)
    assert rebuilt.reason == "" and rebuilt.scenario is not None
    obj = rebuilt.scenario.objects
    assert np.allclose(obj.traj[0], [obj.x[0], obj.y[0]])  # it stays where it is
    assert relevance(rebuilt.scenario, mode="add")["o"] > 1.0


def test_the_goal_lies_past_the_egos_point_10_s_on(town01: LaneMap) -> None:
    """Row 1046 of the sample in shape: a slow ego from the bottom going straight on (10 s
    later 5 m past the centre) and a slow car ahead on the top arm, past that point. The
    authors' ego drove on (its 10 s point matches its speed), so the goal lies 200 m further:
    the ego's free plan speeds up and the car is an obstacle on its way; with the goal at the
    10 s point the plan is held back by the goal and the car, beyond the route's end, is
    ignored."""
    slow = row(
        ego_distance=24.0,
        ego_angle=BOTTOM,
        ego_speed=2.3,
        ego_orientation=NORTH,
        goal_distance=5.0,
        goal_angle=TOP,
        obj_initial_distance=18.0,
        obj_initial_angle=TOP,
        obj_initial_orientation=NORTH,
        obj_initial_speed=1.6,
        obj_final_distance=35.0,
        obj_final_angle=TOP,
    )
    beyond = rebuild_row(slow, town01, CONFIG).scenario
    at_point = rebuild_row(slow, town01, dataclasses.replace(CONFIG, goal_beyond=0.0)).scenario
    assert beyond is not None and at_point is not None
    assert beyond.ego.goal_y > beyond.objects.y[0] + 50.0  # up the top arm, past the car
    free = plan(beyond.empty()).trajectory.speed[-1]
    assert free > 5.0  # drives on
    assert plan(at_point.empty()).trajectory.speed[-1] < free - 1.0  # slowed by the goal
    assert plan(beyond).decisions[0].decision is Decision.STOP  # slower than 3 m/s
    assert plan(at_point).decisions[0].decision is Decision.IGNORE


def test_a_car_behind_the_ego_is_irrelevant(town01: LaneMap) -> None:
    behind = row(
        obj_initial_distance=60.0,
        obj_initial_angle=TOP,
        obj_initial_orientation=SOUTH,
        obj_initial_speed=8.0,
        obj_final_distance=30.0,
        obj_final_angle=BOTTOM,
    )
    rebuilt = rebuild_row(behind, town01, CONFIG)
    assert rebuilt.scenario is not None
    final = rebuilt.scenario.objects.traj[0, -1]
    distance, side = polar(final, AUTHORS_CENTRE, junction_sides(town01, "278"))
    assert side[0] == BOTTOM and distance[0] == pytest.approx(30.0, abs=0.3)
    assert relevance(rebuilt.scenario, mode="add")["o"] == 0.0


def test_rows_that_cannot_be_rebuilt_say_why(town01: LaneMap) -> None:
    car = {"obj_initial_speed": 5.0, "obj_final_distance": 70.0, "obj_final_angle": LEFT}
    wrong_way = row(obj_initial_distance=30.0, obj_initial_angle=TOP, obj_initial_orientation=EAST)
    assert "heading" in rebuild_row(wrong_way | car, town01, CONFIG).reason
    bad_side = row(obj_initial_distance=30.0, obj_initial_angle=7, obj_initial_orientation=SOUTH)
    assert "out of range" in rebuild_row(bad_side | car, town01, CONFIG).reason
    far = row(obj_initial_distance=30.0, obj_initial_angle=TOP, obj_initial_orientation=SOUTH)
    far |= {"obj_initial_speed": 1.0, "obj_final_distance": 200.0, "obj_final_angle": LEFT}
    assert "reach" in rebuild_row(far, town01, CONFIG).reason


def test_agreement_known_answers() -> None:
    theirs = np.array([0.0, 0.0, 2.0, 0.5, 0.05, 3.0])
    ours = np.array([0.0, 1.0, 1.0, 0.0, 0.0, 4.0])
    a = agreement(theirs, ours)
    assert (a.n, a.relevant_theirs, a.relevant_ours, a.relevant_both) == (6, 3, 3, 2)
    assert a.precision == pytest.approx(2 / 3) and a.recall == pytest.approx(2 / 3)
    assert a.f1 == pytest.approx(2 / 3)
    assert a.rmse == pytest.approx(math.sqrt((1 + 1 + 0.25 + 0.0025 + 1) / 6))
    assert -1.0 <= a.spearman <= 1.0


def write_csv(path: Path, rows: list[dict[str, float]]) -> Path:
    lines = [",".join(COLUMNS)]
    lines += [",".join(f"{r[c]:g}" for c in COLUMNS) for r in rows]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_relabel_command_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Three hand-made rows: a standing car ahead (theirs 3 m), a car behind (0), a row with
    an unknown side (skipped)."""
    behind = STANDING | {
        "obj_initial_distance": 60.0,
        "obj_initial_speed": 8.0,
        "obj_final_distance": 30.0,
        "obj_final_angle": BOTTOM,
    }
    rows = [row(relevance=3.0) | STANDING, row() | behind, row(ego_angle=5) | STANDING]
    csv = write_csv(tmp_path / "authors.csv", rows)
    assert main(["--relabel", str(csv), "--map", "town01", "--junction", "278", "--json"]) == 0
    out = capsys.readouterr().out
    summary = json.loads(out.strip().splitlines()[-1])
    assert summary["n"] == 2 and summary["skipped"] == 1
    assert summary["skipped_reasons"] == {"side or heading bin out of range": 1}
    assert summary["precision"] == 1.0 and summary["recall"] == 1.0 and summary["f1"] == 1.0
    assert summary["spearman"] == pytest.approx(1.0)
    assert summary["rmse"] >= 0.0
    assert "| ego top | 2 |" in out and "| object 0-20 m |" in out


def test_relabel_bad_input_exits_2(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.csv"
    bad.write_text("ego_distance,relevance\n1,0\n")
    for args in (
        ["--relabel", str(bad)],
        ["--relabel", str(tmp_path / "missing.csv")],
        ["--relabel", str(write_csv(tmp_path / "ok.csv", [row() | STANDING])), "--junction", "999"],
    ):
        with pytest.raises(SystemExit) as exc:
            main(args)
        assert exc.value.code == 2
        err = capsys.readouterr().err
        assert err.startswith("error: ") and err.count("\n") == 1


@pytest.mark.skipif(
    not (REFERENCE.is_file() and os.environ.get("RELEVANCE_SLOW")),
    reason="the authors' sample (../shared) and RELEVANCE_SLOW=1 (a few minutes)",
)
def test_relabel_the_authors_sample(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--relabel", str(REFERENCE), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert summary["n"] >= 1000
    assert summary["f1"] > 0.4 and summary["spearman"] > 0.4
