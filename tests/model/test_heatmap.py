"""Relevance heatmaps: road cells, hypothetical objects, a trained model's grid, the CLI."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from model import HeatmapConfig, RelevanceModel
from model.heatmap import HeatmapBuilder, hypothetical_objects, movements, road_cells
from planner import EgoState

EGO = EgoState(x=-2.0, y=30.0, heading=-math.pi / 2, speed=13.89, goal_x=-2.0, goal_y=-200.0)
SMALL = HeatmapConfig(half_extent=40.0)


def test_road_cells_cover_the_lanes_only(town01) -> None:
    cells = road_cells(town01, np.zeros(2), SMALL)
    assert len(cells.x_edges) == 41 and cells.x_edges[0] == -40.0
    on = {(round(x), round(y)) for x, y in cells.centre}
    assert (-1, 31) in on and (3, -21) in on and (-21, -1) in on  # lanes of the three arms
    assert (21, 21) not in on and (11, -1) not in on  # off the road; no right arm
    # A 40 m window: two 4 m lanes (4 cells across) per arm, plus the junction.
    assert 200 < len(cells.centre) < 300


def test_movements_from_an_approach_lane(town01) -> None:
    lines = movements(town01, "top_in_0", 100.0)
    ends = sorted((round(line[-1][0]), round(line[-1][1])) for line in lines)
    assert ends == [(-300, 2), (-2, -300)]  # right into the stem, straight on to the bottom
    assert len(movements(town01, "top_out_0", 100.0)) == 1


def test_hypothetical_objects_drive_their_lane_at_constant_speed(town01) -> None:
    cells = road_cells(town01, np.zeros(2), SMALL)
    objects = hypothetical_objects(town01, cells, SMALL)
    assert len(objects) > len(cells.centre)
    # The configured speeds, capped at each lane's limit (turns inside the junction are slower).
    assert set(SMALL.speeds) <= set(np.unique(objects.speed))
    assert objects.speed.max() == max(SMALL.speeds)
    # On the northbound lane far from the junction: heading north, 5 m per 0.5 s at 10 m/s.
    pick = np.flatnonzero(
        (objects.xy[:, 0] == 1.0) & (objects.xy[:, 1] == -31.0) & (objects.speed == 10.0)
    )
    assert pick.size >= 1
    k = pick[0]
    assert objects.heading[k] == pytest.approx(math.pi / 2)
    np.testing.assert_allclose(objects.traj[k, :4, 0], 1.0, atol=1e-9)  # keeps its offset
    np.testing.assert_allclose(np.diff(objects.traj[k, :4, 1]), 5.0, atol=1e-9)


def test_a_trained_models_grid(corridor_model: Path) -> None:
    # The model learnt "3 m when in the ego's corridor ahead of the ego, else 0".
    builder = HeatmapBuilder(RelevanceModel.load(corridor_model), HeatmapConfig(half_extent=60.0))
    grid = builder.grid("town01_t", EGO)
    assert grid.relevance.shape == (60, 60)
    assert math.isnan(grid.value_at(21.0, 21.0))  # off the road
    assert np.nanmin(grid.relevance) >= 0.0
    for x in (-3.0, -1.0):
        # Behind the ego on its own lane nothing matters: exactly 0 ...
        for y in (39.0, 45.0, 51.0, 59.0):
            assert grid.value_at(x, y) == 0.0, (x, y)
        # ... ahead of it a standing car is in its way.
        for y in (21.0, 15.0, 9.0):
            assert grid.value_at(x, y) == pytest.approx(3.0, abs=0.3), (x, y)
    # Cells whose cars would start on the ego or within 1 m of its ends are left out (NaN):
    # the dataset has no such scene. The ego and a hypothetical car are 5 m long.
    for y in (31.0, 29.0, 27.0, 33.0, 35.0):
        assert math.isnan(grid.value_at(-1.0, y)), y
    assert grid.value_at(-1.0, 23.0) == pytest.approx(3.0, abs=0.3)  # 2 m ahead of its front
    assert grid.value_at(-1.0, 37.0) == 0.0  # 2 m behind its rear
    again = builder.grid("town01_t", EGO)  # warm: the cached features
    np.testing.assert_array_equal(grid.relevance, again.relevance)


def test_a_real_models_grid_is_finite_on_the_road(extended_model: Path) -> None:
    builder = HeatmapBuilder(RelevanceModel.load(extended_model), SMALL)
    grid = builder.grid("town01_t", EGO)
    road = np.isfinite(grid.relevance)
    assert 200 < road.sum() < 300
    assert (grid.relevance[road] >= 0.0).all()
    # Naming the junction the ego approaches anyway changes nothing.
    named = builder.grid("town01_t", EGO, junction="C")
    np.testing.assert_array_equal(named.relevance, grid.relevance)


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "model.heatmap", *args], capture_output=True, text=True, timeout=300
    )


def test_heatmap_cli(extended_model: Path, tmp_path: Path) -> None:
    scenario = tmp_path / "ego.json"
    ego = {
        "x": -2.0,
        "y": 30.0,
        "heading": -math.pi / 2,
        "speed": 5.56,
        "goal": {"x": -2.0, "y": -200.0},
    }
    scenario.write_text(json.dumps({"map": "town01_t", "ego": ego}))
    png, npz = tmp_path / "h.png", tmp_path / "h.npz"
    args = [str(scenario), "--model", str(extended_model), "--out", str(png), "--grid", str(npz)]
    done = run(*args, "--extent", "30")
    assert done.returncode == 0, done.stderr
    report = json.loads(done.stdout)
    assert png.stat().st_size > 1000
    with np.load(npz) as grid:
        assert grid["relevance"].shape == (len(grid["x_edges"]) - 1, len(grid["y_edges"]) - 1)
        assert np.isfinite(grid["relevance"]).sum() == report["road_cells"]


@pytest.mark.parametrize("bad", ["scenario", "model", "cell", "junction"])
def test_heatmap_cli_rejects_bad_input(bad: str, extended_model: Path, tmp_path: Path) -> None:
    scenario = tmp_path / "ego.json"
    scenario.write_text('{"map": "town01_t", "ego": {"x": 1}}' if bad == "scenario" else "{}")
    if bad != "scenario":
        ego = {
            "x": -2.0,
            "y": 30.0,
            "heading": -1.5708,
            "speed": 5.0,
            "goal": {"x": -2.0, "y": -200.0},
        }
        scenario.write_text(json.dumps({"map": "town01_t", "ego": ego}))
    model = tmp_path if bad == "model" else extended_model
    cell = "-1" if bad == "cell" else "2"
    junction = "nowhere" if bad == "junction" else "C"
    done = run(
        str(scenario),
        *("--model", str(model), "--out", str(tmp_path / "h.png")),
        *("--cell", cell, "--junction", junction),
    )
    assert done.returncode == 2
    assert done.stderr.startswith("error: ") and done.stderr.count("\n") == 1
    if bad == "junction":
        assert "'nowhere' is not a junction of map town01_t.net.xml" in done.stderr
