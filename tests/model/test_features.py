"""Features with known answers on hand-made rows of the built-in map."""

from __future__ import annotations

import math

import numpy as np
import pyarrow as pa
import pytest

from model import FeatureSet, ObjectRows, compute_features, feature_names
from model.features import (
    PAPER_FEATURES,
    TRAJ_STEPS,
    FeatureError,
    ObjectArrays,
    _time_to_reach,
    ego_motion,
    heading_bin,
    junction_arms,
    select_junction,
    side_index,
)
from planner import EgoState

# The ego comes from the top going straight south at 10 m/s.
EGO = EgoState(x=-2.0, y=40.0, heading=-math.pi / 2, speed=10.0, goal_x=-2.0, goal_y=-200.0)


def rows_for(objects: list[dict[str, float]], ego: EgoState = EGO) -> ObjectRows:
    """Rows of objects moving at constant velocity along their heading."""
    n = len(objects)
    xy = np.array([[o["x"], o["y"]] for o in objects], float)
    heading = np.array([o["heading"] for o in objects], float)
    speed = np.array([o["speed"] for o in objects], float)
    t = np.arange(1, TRAJ_STEPS + 1) * 0.5
    step = np.stack([np.cos(heading), np.sin(heading)], axis=-1) * speed[:, None]
    traj = xy[:, None, :] + t[None, :, None] * step[:, None, :]
    objects = ObjectArrays(
        ids=np.array([f"o{i}" for i in range(n)], dtype=object),
        length=np.full(n, 5.0),
        width=np.full(n, 2.1),
        xy=xy,
        heading=heading,
        speed=speed,
        traj=traj,
    )
    return ObjectRows.for_ego("town01_t", ego, ("C", np.zeros(2)), objects)


def named(rows: ObjectRows, kind: str = "extended") -> dict[str, np.ndarray]:
    x = compute_features(rows, kind)
    return dict(zip(feature_names(kind), x.T, strict=True))


def test_arms_of_the_t_junction_are_top_left_bottom(town01) -> None:
    arms = junction_arms(town01, "C")
    np.testing.assert_allclose(arms, [math.pi / 2, math.pi, -math.pi / 2], atol=1e-9)


@pytest.mark.parametrize(
    ("xy", "side"),
    [
        ((0.0, 30.0), 0),
        ((-2.0, 100.0), 0),
        ((-30.0, 0.0), 1),
        ((-150.0, 2.0), 1),
        ((0.0, -30.0), 2),
    ],
)
def test_side_of_a_point(town01, xy: tuple[float, float], side: int) -> None:
    arms = junction_arms(town01, "C")
    assert side_index(np.array([xy]), np.zeros(2), arms)[0] == side


@pytest.mark.parametrize(
    ("degrees", "expected"),
    [(90, 0), (46, 0), (134, 0), (180, 1), (-90, 2), (270, 2), (0, 3), (314, 2), (316, 3), (44, 3)],
)
def test_heading_bins(degrees: float, expected: int) -> None:
    assert heading_bin(np.array([math.radians(degrees)]))[0] == expected


def test_paper_features_of_an_object_at_the_top() -> None:
    # A car at (0, 30) heading south at 5 m/s: distance 30, side top = 0, heading bin 2.
    f = named(rows_for([{"x": 0.0, "y": 30.0, "heading": -math.pi / 2, "speed": 5.0}]), "paper")
    assert f["obj_initial_distance"][0] == pytest.approx(30.0)
    assert f["obj_initial_angle"][0] == 0
    assert f["obj_initial_orientation"][0] == 2
    assert f["obj_initial_speed"][0] == 5.0
    # After 10 s at 5 m/s it is at (0, -20): distance 20, side bottom.
    assert f["obj_final_distance"][0] == pytest.approx(20.0)
    assert f["obj_final_angle"][0] == 2
    assert f["ego_distance"][0] == pytest.approx(math.hypot(2.0, 40.0))
    assert f["ego_angle"][0] == 0
    assert f["ego_orientation"][0] == 2
    assert f["goal_angle"][0] == 2
    assert f["goal_distance"][0] == pytest.approx(math.hypot(2.0, 200.0))


def test_extended_set_extends_the_paper_set() -> None:
    names = feature_names(FeatureSet.EXTENDED)
    assert names[: len(PAPER_FEATURES)] == PAPER_FEATURES
    assert len(set(names)) == len(names)
    assert not {"relevance", "relevance_remove", "plan_status", "obj_decision"} & set(names)


def test_object_ahead_in_the_ego_lane() -> None:
    # A car standing 20 m ahead in the ego's lane: in the corridor from t = 0, 15 m gap.
    f = named(rows_for([{"x": -2.0, "y": 20.0, "heading": -math.pi / 2, "speed": 0.0}]))
    assert f["obj_s_0s"][0] == pytest.approx(20.0, abs=1e-6)
    assert f["obj_lat_gap_0s"][0] == pytest.approx(-2.1, abs=1e-6)  # centred: -(1.05 + 1.05)
    assert f["obj_rel_heading_cos"][0] == pytest.approx(1.0)
    assert f["obj_gap_0s"][0] == pytest.approx(15.0, abs=1e-6)  # 20 - 2.5 - 2.5
    assert f["conflict_enter_s"][0] == 0.0
    assert f["conflict_at_m"][0] == pytest.approx(20.0, abs=1e-6)
    # The free plan at 10 m/s reaches the car's rear (15 m ahead of its front) in about 1.5 s.
    assert 1.2 < f["conflict_ego_arrival_s"][0] < 1.8
    assert f["conflict_share"][0] == 1.0
    assert f["ego_turn_rad"][0] == pytest.approx(0.0, abs=1e-6)
    assert f["ego_link_minor"][0] == 0.0
    # Junction entry at y = 8: 32 m ahead of the ego at y = 40.
    assert f["ego_to_junction_m"][0] == pytest.approx(32.0, abs=0.5)


def test_oncoming_and_following_objects_never_enter_the_corridor() -> None:
    f = named(
        rows_for(
            [
                {"x": 2.0, "y": 20.0, "heading": math.pi / 2, "speed": 10.0},  # other lane
                {"x": -2.0, "y": 60.0, "heading": math.pi / 2, "speed": 5.0},  # behind, away
            ]
        )
    )
    assert f["obj_lat_gap_0s"][0] == pytest.approx(4.0 - 2.1, abs=1e-6)
    assert f["obj_speed_along"][0] == pytest.approx(-10.0)
    assert f["obj_s_0s"][1] == pytest.approx(-20.0, abs=1e-6)
    np.testing.assert_array_equal(f["conflict_enter_s"], [20.0, 20.0])  # never_time
    np.testing.assert_array_equal(f["conflict_share"], [0.0, 0.0])


def test_a_crossing_box_is_wide_across_the_path_and_short_along_it() -> None:
    # A 5.0 x 2.1 m car standing across the ego's lane 20 m ahead, its centre 6 m to the left
    # of the path: across the path it spans its length, along it its width.
    f = named(rows_for([{"x": 4.0, "y": 20.0, "heading": 0.0, "speed": 0.0}]))
    assert f["obj_lat_gap_0s"][0] == pytest.approx(6.0 - 2.5 - 1.05, abs=1e-6)
    assert f["obj_gap_0s"][0] == pytest.approx(20.0 - 2.5 - 1.05, abs=1e-6)
    assert f["obj_rel_heading_cos"][0] == pytest.approx(0.0, abs=1e-9)
    assert f["obj_rel_heading_sin"][0] == pytest.approx(1.0)  # heading east, path south


def test_a_car_that_stops_keeps_its_heading() -> None:
    # A car crossing the ego's path eastwards at 4 m/s that stops after 1 s (4 m): its box
    # stays across the path (the last moving direction), not the heading of a zero step.
    rows = rows_for([{"x": -8.0, "y": 20.0, "heading": 0.0, "speed": 4.0}])
    traj = rows.traj.copy()
    traj[0, 2:] = traj[0, 1]  # standing from t = 1 s on, at x = -4
    objects = ObjectArrays(
        ids=rows.object_id,
        length=rows.obj_length,
        width=rows.obj_width,
        xy=rows.obj_xy,
        heading=rows.obj_heading,
        speed=rows.obj_speed,
        traj=traj,
    )
    still = ObjectRows.for_ego("town01_t", EGO, ("C", np.zeros(2)), objects)
    f = named(still)
    # At 5 s: centre 2 m right of the path (x = -4 against -2), box 2.5 m to each side.
    assert f["obj_lat_gap_5s"][0] == pytest.approx(2.0 - 2.5 - 1.05, abs=1e-6)


def test_cached_projections_are_those_of_the_points_asked() -> None:
    # Batches large enough to be cached; the second differs from the first in one coordinate
    # that is not in the cache key's sample: it must be projected, not answered from the cache.
    from model.features import _PROJECTION_KEY_STRIDE, _project_cached

    path = ego_motion("town01_t", [EGO], ["C"]).paths[0]
    rng = np.random.default_rng(7)
    points = rng.uniform(-60.0, 60.0, size=(3000, 21, 2))
    changed = points.copy()
    changed.reshape(-1)[1] += 5.0
    assert 1 % _PROJECTION_KEY_STRIDE != 0
    for batch in (points, changed, points):
        s, d, tx, ty = _project_cached(path, batch)
        s_direct, d_direct = path.to_frenet(batch)
        np.testing.assert_array_equal(s, s_direct)
        np.testing.assert_array_equal(d, d_direct)
        heading = path.sample(s_direct, "heading")
        np.testing.assert_array_equal(tx, np.cos(heading))
        np.testing.assert_array_equal(ty, np.sin(heading))
    assert not s.flags.writeable  # shared with the cache


def test_ego_turn_and_right_of_way_from_the_stem() -> None:
    # From the stem turning left (north): a minor link and +pi/2.
    ego = EgoState(x=-30.0, y=-2.0, heading=0.0, speed=8.0, goal_x=2.0, goal_y=200.0)
    f = named(rows_for([{"x": 2.0, "y": -40.0, "heading": math.pi / 2, "speed": 10.0}], ego))
    assert f["ego_turn_rad"][0] == pytest.approx(math.pi / 2, abs=0.05)
    assert f["ego_link_minor"][0] == 1.0
    assert f["ego_angle"][0] == 1


def test_the_features_junction_is_the_approached_one_unless_named(town01) -> None:
    junction_id, centre = select_junction(town01, EGO)
    assert junction_id == "C"
    np.testing.assert_array_equal(centre, [0.0, 0.0])
    assert select_junction(town01, EGO, "C")[0] == "C"
    with pytest.raises(FeatureError, match="'nowhere' is not a junction of map"):
        select_junction(town01, EGO, "nowhere")
    with pytest.raises(FeatureError, match="'top' is not a junction"):
        select_junction(town01, EGO, "top")  # a dead end


def test_the_route_features_measure_the_named_junction() -> None:
    # Named or not, C's entry is at y = 8, 32 m ahead. A junction the route does not cross (a
    # dead end behind the ego, for the sake of the test) is entered at the end of the path.
    motion = ego_motion("town01_t", [EGO] * 3, ["C", None, "top"])
    np.testing.assert_allclose(motion.junction_entry_s[:2] - motion.s0[:2], 32.0, atol=0.5)
    assert motion.junction_entry_s[2] == pytest.approx(float(motion.paths[2].s[-1]))
    assert motion.turn[2] == 0.0 and motion.minor[2] == 0.0
    with pytest.raises(FeatureError, match="one junction per ego"):
        ego_motion("town01_t", [EGO], ["C", "C"])


def test_time_to_reach_interpolates() -> None:
    t = np.array([0.0, 1.0, 2.0])
    s = np.array([[0.0, 10.0, 20.0], [0.0, 0.0, 0.0]])
    out = _time_to_reach(s, t, np.array([15.0, 5.0]), never=20.0)
    np.testing.assert_allclose(out, [1.5, 20.0])
    assert _time_to_reach(s[:1], t, np.array([-3.0]), never=20.0)[0] == 0.0


def _table(objects: int, relevance: float) -> pa.Table:
    n = objects
    columns = {
        "scenario_id": [0] * n,
        "map": ["town01_t"] * n,
        "junction_id": ["C"] * n,
        "junction_x": [0.0] * n,
        "junction_y": [0.0] * n,
        "ego_x": [-2.0] * n,
        "ego_y": [40.0] * n,
        "ego_heading": [-math.pi / 2] * n,
        "ego_speed": [10.0] * n,
        "ego_length": [5.0] * n,
        "ego_width": [2.1] * n,
        "goal_x": [-2.0] * n,
        "goal_y": [-200.0] * n,
        "object_id": [f"v{i}" for i in range(n)],
        "obj_length": [5.0] * n,
        "obj_width": [2.1] * n,
        "obj_x": [-2.0 + 4.0 * (i % 2) for i in range(n)],
        "obj_y": [20.0 - 10.0 * i for i in range(n)],
        "obj_heading": [-math.pi / 2] * n,
        "obj_speed": [0.0] * n,
        "obj_traj_dt_s": [0.5] * n,
        "obj_traj_x": [[-2.0 + 4.0 * (i % 2)] * TRAJ_STEPS for i in range(n)],
        "obj_traj_y": [[20.0 - 10.0 * i] * TRAJ_STEPS for i in range(n)],
        "relevance": [relevance] * n,
    }
    return pa.table(columns)


def test_rows_from_a_table_match_hand_made_rows() -> None:
    rows = ObjectRows.from_table(_table(3, 0.0))
    assert len(rows) == 3
    assert rows.traj.shape == (3, TRAJ_STEPS, 2)
    f = named(rows, "paper")
    np.testing.assert_allclose(f["obj_initial_distance"], np.hypot([-2.0, 2.0, -2.0], [20, 10, 0]))


def test_features_do_not_read_the_label() -> None:
    a = compute_features(ObjectRows.from_table(_table(3, 0.0)), "extended")
    b = compute_features(ObjectRows.from_table(_table(3, 7.5)), "extended")
    np.testing.assert_array_equal(a, b)


def test_rows_without_the_needed_columns_are_rejected() -> None:
    with pytest.raises(FeatureError, match="obj_traj_x"):
        ObjectRows.from_table(_table(2, 0.0).drop(["obj_traj_x"]))
