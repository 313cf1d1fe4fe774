"""Reference paths and the Frenet frame on the built-in T-junction."""

import ast
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from planner.frenet import ReferencePath, build_reference_path
from planner.lanemap import LaneMap, MapError

STRAIGHT = ("top_in_0", ":C_1_0", "bottom_out_0")  # southbound through, x = -2
STEM_LEFT = ("left_in_0", ":C_5_0", "top_out_0")
MAIN_RIGHT = ("top_in_0", ":C_0_0", "left_out_0")
MAIN_LEFT = ("bottom_in_0", ":C_3_0", ":C_6_0", "left_out_0")  # split at a wait point
CURVED = [STEM_LEFT, MAIN_RIGHT, MAIN_LEFT, ("left_in_0", ":C_4_0", "bottom_out_0")]


def _circle_radius(points: np.ndarray) -> float:
    """Least-squares circle through (N, 2) points [m]: x^2 + y^2 = 2 a x + 2 b y + c."""
    design = np.column_stack([2.0 * points, np.ones(len(points))])
    a, b, c = np.linalg.lstsq(design, np.sum(points**2, axis=1), rcond=None)[0]
    return float(np.sqrt(c + a * a + b * b))


def test_straight_route_is_exact(town01: LaneMap) -> None:
    path = build_reference_path(town01, STRAIGHT)
    assert np.all(path.x == -2.0)
    assert np.all(path.curvature == 0.0)
    assert np.all(path.heading == -math.pi / 2)
    assert path.length == pytest.approx(600.0)
    assert path.ds == pytest.approx(0.5)
    assert len(path.s) == 1201
    np.testing.assert_allclose(path.y, 300.0 - path.s)
    np.testing.assert_allclose(path.lane_start_s, [0.0, 292.0, 308.0])
    assert path.lane_ids == STRAIGHT
    assert np.all(path.speed_limit == 13.89)
    np.testing.assert_array_equal(np.unique(path.lane_index), [0, 1, 2])
    assert path.lane_index[int(np.searchsorted(path.s, 300.0))] == 1


def test_lateral_sign_and_arc_length_on_a_straight(town01: LaneMap) -> None:
    path = build_reference_path(town01, STRAIGHT)
    # Southbound, so left is +x: x = 0 is 2 m left, x = -4 is 2 m right.
    s, d = path.to_frenet([[0.0, 100.0], [-4.0, 100.0], [-2.0, -250.0]])
    np.testing.assert_allclose(s, [200.0, 200.0, 550.0])
    np.testing.assert_allclose(d, [2.0, -2.0, 0.0], atol=1e-12)
    x, y, heading = path.to_cartesian([200.0, 200.0], [2.0, -2.0])
    np.testing.assert_allclose(x, [0.0, -4.0], atol=1e-12)
    np.testing.assert_allclose(y, [100.0, 100.0])
    np.testing.assert_allclose(heading, -math.pi / 2)


def test_extrapolation_beyond_the_ends(town01: LaneMap) -> None:
    path = build_reference_path(town01, STRAIGHT)
    s, d = path.to_frenet([[-2.0, 310.0], [-1.0, -310.0]])
    np.testing.assert_allclose(s, [-10.0, 610.0])
    np.testing.assert_allclose(d, [0.0, 1.0], atol=1e-12)
    x, y, heading = path.to_cartesian([-10.0, 610.0], [0.0, 1.0])
    np.testing.assert_allclose(x, [-2.0, -1.0], atol=1e-12)
    np.testing.assert_allclose(y, [310.0, -310.0])
    np.testing.assert_allclose(heading, -math.pi / 2)


def test_shapes(town01: LaneMap) -> None:
    path = build_reference_path(town01, STEM_LEFT)
    points = np.random.default_rng(0).uniform(-10.0, 10.0, size=(3, 4, 2))
    s, d = path.to_frenet(points)
    assert s.shape == d.shape == (3, 4)
    x, y, heading = path.to_cartesian(s, d)
    assert x.shape == y.shape == heading.shape == (3, 4)
    s0, d0 = path.to_frenet(np.array([-40.0, -2.0]))
    assert s0.shape == d0.shape == ()
    assert float(s0) == pytest.approx(260.0)
    x0, y0, h0 = path.to_cartesian(260.0)
    assert (float(x0), float(y0), float(h0)) == pytest.approx((-40.0, -2.0, 0.0))
    with pytest.raises(ValueError, match=r"\(\.\.\., 2\)"):
        path.to_frenet(np.zeros((4, 3)))


@pytest.mark.parametrize(("route", "sign"), [(STEM_LEFT, 1.0), (MAIN_RIGHT, -1.0)])
def test_turn_curvature_matches_the_lane_arc(
    town01: LaneMap, route: tuple[str, ...], sign: float
) -> None:
    path = build_reference_path(town01, route)
    lane = town01.lane(route[1])
    # Radius of the internal lane's centre line around its middle (+-2.5 m of arc).
    lane_s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(lane.shape, axis=0).T))])
    middle = np.abs(lane_s - lane.length / 2) <= 2.5
    radius = _circle_radius(lane.shape[middle])
    curvature = float(path.sample(path.lane_start_s[1] + lane.length / 2, "curvature"))
    assert curvature == pytest.approx(sign / radius, rel=0.08)
    # Straight lanes away from the turn have exactly zero curvature.
    far = (path.s < path.lane_start_s[1] - 5.0) | (path.s > path.lane_start_s[2] + 5.0)
    assert np.all(path.curvature[far] == 0.0)


@pytest.mark.parametrize("route", CURVED)
def test_curvature_integrates_to_the_heading_change(
    town01: LaneMap, route: tuple[str, ...]
) -> None:
    path = build_reference_path(town01, route)
    turn = math.remainder(path.heading[-1] - path.heading[0], 2.0 * math.pi)
    assert abs(turn) == pytest.approx(math.pi / 2)
    assert np.trapezoid(path.curvature, path.s) == pytest.approx(turn, rel=1e-6)
    # The heading is continuous: no step larger than the sharpest turn allows.
    assert np.max(np.abs(np.diff(np.unwrap(path.heading)))) < 0.5 * path.ds


@pytest.mark.parametrize("route", CURVED)
@pytest.mark.parametrize("seed", [0, 1])
def test_round_trip_near_curves(town01: LaneMap, route: tuple[str, ...], seed: int) -> None:
    path = build_reference_path(town01, route)
    rng = np.random.default_rng(seed)
    # Points within 3 m of the path, dense around the junction.
    s = rng.uniform(path.lane_start_s[1] - 20.0, path.lane_start_s[-1] + 20.0, 5000)
    d = rng.uniform(-3.0, 3.0, s.shape)
    x, y, _ = path.to_cartesian(s, d)
    s2, d2 = path.to_frenet(np.stack([x, y], axis=-1))
    np.testing.assert_allclose(s2, s, atol=1e-6)
    np.testing.assert_allclose(d2, d, atol=1e-6)
    x2, y2, _ = path.to_cartesian(s2, d2)
    assert np.max(np.hypot(x2 - x, y2 - y)) < 1e-6


def test_round_trip_for_points_in_the_junction(town01: LaneMap) -> None:
    path = build_reference_path(town01, MAIN_LEFT)
    points = np.random.default_rng(2).uniform(-8.0, 8.0, size=(4000, 2))
    s, d = path.to_frenet(points)
    near = np.abs(d) < 3.0
    assert near.sum() > 1000
    x, y, _ = path.to_cartesian(s[near], d[near])
    np.testing.assert_allclose(np.stack([x, y], axis=-1), points[near], atol=1e-6)


@pytest.mark.parametrize("route", [STRAIGHT, *CURVED])
def test_points_far_from_the_path_project_from_their_nearest_sample(
    town01: LaneMap, route: tuple[str, ...]
) -> None:
    # 60-400 m away: outside the lookup grid (50 m around the path), where the nearest sample
    # is found by a scan.
    path = build_reference_path(town01, route)
    rng = np.random.default_rng(3)
    angle, radius = rng.uniform(-math.pi, math.pi, 500), rng.uniform(60.0, 400.0, 500)
    centre = np.array([path.x.mean(), path.y.mean()])
    points = centre + radius[:, None] * np.stack([np.cos(angle), np.sin(angle)], axis=-1)
    s, d = path.to_frenet(points)
    x, y, _ = path.to_cartesian(s, d)
    back = np.hypot(x - points[:, 0], y - points[:, 1]) < 1e-6
    # Beyond a curve's radius, on its inside, a point has no consistent foot (clamped).
    assert back.all() if route == STRAIGHT else back.mean() > 0.6
    # The foot lies within a segment of the nearest sample.
    gaps = np.hypot(points[:, None, 0] - path.x, points[:, None, 1] - path.y)
    nearest_s = path.s[np.argmin(gaps, axis=1)]
    inside = back & (s >= 0.0) & (s <= path.length)
    assert inside.sum() > 100
    assert np.all(np.abs(s - nearest_s)[inside] <= path.ds + 1e-9)


def test_lateral_offset_is_the_distance_on_a_curve(town01: LaneMap) -> None:
    path = build_reference_path(town01, STEM_LEFT)
    s = np.linspace(280.0, 320.0, 81)
    x, y, heading = path.to_cartesian(s, 1.5)
    x0, y0, _ = path.to_cartesian(s)
    np.testing.assert_allclose(np.hypot(x - x0, y - y0), 1.5)
    # The offset points left of the heading.
    cross = np.cos(heading) * (y - y0) - np.sin(heading) * (x - x0)
    assert np.all(cross > 0.0)


@settings(max_examples=200, deadline=None)
@given(
    fraction=st.floats(min_value=-0.02, max_value=1.02),
    d=st.floats(min_value=-2.5, max_value=2.5),
    route_index=st.integers(min_value=0, max_value=len(CURVED) - 1),
)
def test_round_trip_property(town01: LaneMap, fraction: float, d: float, route_index: int) -> None:
    path = build_reference_path(town01, CURVED[route_index])
    s = fraction * path.length
    x, y, _ = path.to_cartesian(s, d)
    s2, d2 = path.to_frenet(np.stack([x, y], axis=-1))
    assert float(s2) == pytest.approx(s, abs=1e-6)
    assert float(d2) == pytest.approx(d, abs=1e-6)


def test_speed_limits(town01: LaneMap) -> None:
    path = build_reference_path(town01, STEM_LEFT)
    turn = path.lane_index == 1
    assert np.all(path.speed_limit[turn] == 8.58)
    assert np.all(path.speed_limit[~turn] == 13.89)
    start, end = path.lane_start_s[1], path.lane_start_s[2]
    np.testing.assert_array_equal(
        path.sample([start - 1.0, start, (start + end) / 2, end + 1.0], "speed_limit"),
        [13.89, 8.58, 8.58, 13.89],
    )
    np.testing.assert_array_equal(path.sample([0.0, start + 1.0, 1e9], "lane_index"), [0, 1, 2])
    assert float(path.sample(100.0, "heading")) == pytest.approx(0.0)
    assert float(path.sample(100.0, "y")) == pytest.approx(-2.0)
    with pytest.raises(ValueError, match="unknown reference path field"):
        path.sample(0.0, "colour")


def test_speed_of_lanes_without_samples(town01: LaneMap) -> None:
    # At ~19.4 m spacing no sample falls on :C_3_0 (292-297.5 m) or :C_6_0 (297.5-308.2 m).
    path = build_reference_path(town01, MAIN_LEFT, ds=20.0)
    assert not np.any(np.isin(path.lane_index, [1, 2]))
    np.testing.assert_array_equal(
        path.sample([294.0, 300.0, 320.0], "speed_limit"), [8.58, 8.58, 13.89]
    )


def test_split_left_turn_joins_without_gaps(town01: LaneMap) -> None:
    path = build_reference_path(town01, MAIN_LEFT)
    lengths = [town01.lane(lane_id).length for lane_id in MAIN_LEFT]
    np.testing.assert_allclose(path.lane_start_s, np.concatenate([[0.0], np.cumsum(lengths[:-1])]))
    assert path.length == pytest.approx(sum(lengths))
    steps = np.hypot(np.diff(path.x), np.diff(path.y))
    assert np.all(steps <= path.ds + 1e-9)
    assert np.all(steps > 0.95 * path.ds)  # kinks cut corners only slightly


def test_cached_and_read_only(town01: LaneMap) -> None:
    path = build_reference_path(town01, STEM_LEFT)
    assert build_reference_path(town01, list(STEM_LEFT)) is path
    assert build_reference_path(town01, STEM_LEFT, ds=0.5) is path
    coarse = build_reference_path(town01, STEM_LEFT, ds=2.0)
    assert coarse is not path
    assert coarse.ds <= 2.0
    np.testing.assert_allclose(np.diff(coarse.s), coarse.ds)
    with pytest.raises(ValueError, match="read-only"):
        path.x[0] = 0.0


def test_invalid_inputs(town01: LaneMap) -> None:
    with pytest.raises(ValueError, match="at least one lane"):
        build_reference_path(town01, [])
    with pytest.raises(ValueError, match="ds > 0"):
        build_reference_path(town01, STRAIGHT, ds=0.0)
    with pytest.raises(MapError, match="unknown lane"):
        build_reference_path(town01, ["top_in_0", "nope"])
    with pytest.raises(ValueError, match="uniform steps"):
        ReferencePath(
            s=np.array([0.0, 1.0, 3.0]),
            x=np.zeros(3),
            y=np.zeros(3),
            heading=np.zeros(3),
            curvature=np.zeros(3),
            speed_limit=np.zeros(3),
            lane_index=np.zeros(3, dtype=int),
            lane_ids=("a",),
            lane_start_s=np.zeros(1),
            lane_speed_limit=np.zeros(1),
            ds=1.0,
        )


def test_frenet_does_not_import_sumo_or_the_map_at_run_time() -> None:
    source = Path(__file__).resolve().parents[2] / "src" / "planner" / "frenet.py"
    tree = ast.parse(source.read_text())
    imported = set()
    for node in tree.body:  # module level only: the map is imported under TYPE_CHECKING
        if isinstance(node, ast.Import):
            imported |= {alias.name for alias in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            imported.add(node.module)
    assert not {name for name in imported if "sumo" in name or name == "planner.lanemap"}


def test_cartesian_points_of_nan_are_nan(town01: LaneMap) -> None:
    path = build_reference_path(town01, STRAIGHT)
    x, y, heading = path.to_cartesian([np.nan, 200.0], [0.0, np.nan])
    assert np.isnan([x, y, heading]).all()
    x, y, heading = path.to_cartesian([np.nan, 200.0])
    assert np.isnan([x[0], y[0], heading[0]]).all()
    assert (x[1], y[1]) == (-2.0, 100.0)
