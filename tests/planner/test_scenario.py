"""Scenario parsing, masked copies and predicted-trajectory interpolation."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest
import shapely

from planner.scenario import Scenario, box_corners, boxes_overlap

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def two_objects() -> Scenario:
    doc = json.loads((EXAMPLES / "free_road.json").read_text())
    doc["objects"] = [
        {
            "id": "a",
            "class": "vehicle",
            "length": 5.0,
            "width": 2.1,
            "x": 0.0,
            "y": 0.0,
            "heading": 0.0,
            "speed": 2.0,
            "predicted_trajectory": {"dt": 0.5, "points": [[1.0, 0.0], [2.0, 0.0]]},
        },
        {
            "id": "b",
            "class": "vehicle",
            "length": 4.0,
            "width": 2.0,
            "x": 10.0,
            "y": 5.0,
            "heading": 1.0,
            "speed": 0.0,
            "predicted_trajectory": {"dt": 1.0, "points": []},
        },
    ]
    return Scenario.from_dict(doc)


def test_defaults_and_round_trip() -> None:
    sc = two_objects()
    assert (sc.ego.length, sc.ego.width) == (5.0, 2.1)
    again = Scenario.from_dict(sc.to_dict())
    assert again.to_dict() == sc.to_dict()
    assert again.objects.ids == ("a", "b")


def test_masked_copies_leave_the_scene_unchanged() -> None:
    sc = two_objects()
    only_b = sc.with_objects([False, True])
    assert only_b.objects.ids == ("b",)
    assert sc.objects.ids == ("a", "b")
    assert only_b.ego is sc.ego
    assert len(sc.empty().objects) == 0
    assert sc.with_objects([1]).objects.length.tolist() == [4.0]


def test_positions_interpolate_and_hold_the_last_point() -> None:
    sc = two_objects()
    pos = sc.objects.positions_at(np.array([0.0, 0.25, 0.5, 1.0, 3.0]))
    np.testing.assert_allclose(pos[0, :, 0], [0.0, 0.5, 1.0, 2.0, 2.0])
    np.testing.assert_allclose(pos[1], [[10.0, 5.0]] * 5)  # no points: stays where it is
    heading = sc.objects.headings_at(pos)
    np.testing.assert_allclose(heading[0, :3], 0.0)
    np.testing.assert_allclose(heading[1], 1.0)  # standing still keeps its heading


def test_duplicate_ids_are_rejected() -> None:
    doc = two_objects().to_dict()
    doc["objects"][1]["id"] = "a"
    with pytest.raises(ValueError, match=r"objects\[1\]\.id"):
        Scenario.from_dict(doc)


def test_heading_is_radians_counter_clockwise_from_x() -> None:
    sc = Scenario.load(EXAMPLES / "free_road.json")
    assert sc.ego.heading == pytest.approx(-math.pi / 2, abs=1e-6)


def test_boxes_overlap_agrees_with_shapely_on_random_boxes() -> None:
    rng = np.random.default_rng(7)
    n = 3000
    a = (rng.uniform(-3, 3, n), rng.uniform(-3, 3, n), rng.uniform(-4, 4, n), 4.5, 2.0)
    b = (
        rng.uniform(-3, 3, n),
        rng.uniform(-3, 3, n),
        rng.uniform(-4, 4, n),
        rng.uniform(1, 6, n),
        rng.uniform(1, 3, n),
    )
    got = boxes_overlap(a, b)
    poly_a = shapely.polygons(
        [box_corners(a[0][i], a[1][i], a[2][i], a[3], a[4]) for i in range(n)]
    )
    poly_b = shapely.polygons(
        [box_corners(b[0][i], b[1][i], b[2][i], b[3][i], b[4][i]) for i in range(n)]
    )
    expected = shapely.intersects(poly_a, poly_b)
    assert 0.2 < expected.mean() < 0.8  # both outcomes are well represented
    np.testing.assert_array_equal(got, expected)


def test_the_egos_acceleration_defaults_to_0_and_is_written_only_when_given() -> None:
    doc = json.loads((EXAMPLES / "free_road.json").read_text())
    fresh = Scenario.from_dict(doc)
    assert fresh.ego.acceleration == 0.0 and "acceleration" not in fresh.to_dict()["ego"]
    doc["ego"]["acceleration"] = -1.5
    braking = Scenario.from_dict(doc)
    assert braking.ego.acceleration == -1.5
    assert Scenario.from_dict(braking.to_dict()).ego == braking.ego
