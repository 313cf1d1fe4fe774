"""The model on CARLA's real Town01: features centred on the paper's junction, a LightGBM model
trained on the small Town01 dataset (tests/conftest.py), inference and a heatmap around the
junction. The map is the committed maps/town01; datasets and models stay in tmp folders.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest

from counterfactual.dataset import scenarios_from_table
from counterfactual.network import lane_point, next_normal_lanes
from model import FeatureSet, HeatmapConfig, LightGBMConfig, RelevanceModel, TrainConfig
from model.data import LabelledData, load_data
from model.features import junction_arms
from model.heatmap import HeatmapBuilder
from model.heatmap import main as heatmap_main
from model.train import save_model, train_model
from planner import EgoState
from planner.lanemap import LaneMap

# The three approaches of junction 278 and their sides (arms counter-clockwise from +y).
SIDES = {"-17_0": 0, "-4_0": 1, "18_0": 2}  # top (southbound), the stem (eastbound), bottom


@pytest.fixture(scope="module")
def data(carla_town01_dataset: Path) -> LabelledData:
    return load_data(carla_town01_dataset, FeatureSet.EXTENDED)


@pytest.fixture(scope="module")
def model_dir(
    data: LabelledData, carla_town01_dataset: Path, tmp_path_factory: pytest.TempPathFactory
) -> Path:
    """Extended features, the paper's LightGBM configuration, at most 100 trees, one thread
    (two threads on a busy 2-core machine spend seconds spinning in OpenMP)."""
    lightgbm = LightGBMConfig(max_rounds=100, num_threads=1)
    config = TrainConfig(feature_set=FeatureSet.EXTENDED, lightgbm=lightgbm)
    result = train_model(data, config)
    out = tmp_path_factory.mktemp("carla-models") / "extended"
    save_model(out, data, config, result, carla_town01_dataset)
    return out


@pytest.fixture(scope="module")
def model(model_dir: Path) -> RelevanceModel:
    return RelevanceModel.load(model_dir)


def top_ego(carla_map: LaneMap, speed: float = 50 / 3.6) -> EgoState:
    """The paper's Fig. 5 ego on Town01: on the top arm, 30 m of driving before the centre of
    junction 278, going straight on to the bottom arm."""
    lane = carla_map.lanes["-17_0"]
    start = lane_point(lane, lane.length - (30.0 - 12.09))  # the stop line is 12.09 m out
    south = min(
        next_normal_lanes(carla_map, lane.id), key=lambda n: carla_map.lanes[n[0]].shape[-1][1]
    )
    goal = lane_point(carla_map.lanes[south[0]], 30.0)
    return EgoState(start.x, start.y, start.heading, speed, goal.x, goal.y)


def test_arms_of_town01s_junctions(carla_map: LaneMap) -> None:
    for junction in carla_map.junctions.values():
        arms = junction_arms(carla_map, junction.id)
        assert len(arms) == len(junction.incoming_lanes)  # one lane each way per road
        start = np.abs((arms - math.pi / 2 + math.pi) % (2 * math.pi) - math.pi)
        assert np.argmin(start) == 0  # the first is the one nearest +y
        assert np.all(np.diff((arms - arms[0]) % (2 * math.pi)) > 0)  # counter-clockwise
    # The paper's T: top, left (the stem), bottom, as on the built-in map.
    top, left, bottom = np.degrees(junction_arms(carla_map, "278"))
    assert top == pytest.approx(90.0, abs=15.0)
    assert left == pytest.approx(180.0, abs=5.0)
    assert bottom == pytest.approx(-90.0, abs=15.0)


def test_features_are_centred_on_the_papers_junction(
    carla_rows: pa.Table, data: LabelledData
) -> None:
    assert np.isfinite(data.features).all()
    lanes = carla_rows["ego_lane_id"].to_pylist()
    np.testing.assert_array_equal(data.ego_side, [SIDES[lane] for lane in lanes])
    f = dict(zip(data.names, data.features.T, strict=True))
    straight = np.hypot(
        carla_rows["ego_x"].to_numpy() - carla_rows["junction_x"].to_numpy(),
        carla_rows["ego_y"].to_numpy() - carla_rows["junction_y"].to_numpy(),
    )
    np.testing.assert_allclose(f["ego_distance"], straight)
    # The route features measure the same junction: its entry lies ahead, before its centre.
    driving = carla_rows["ego_distance_to_junction_m"].to_numpy()
    assert np.all(f["ego_to_junction_m"] > 0.0) and np.all(f["ego_to_junction_m"] < driving)


def test_a_model_trained_on_town01_predicts_its_scenes(
    model: RelevanceModel, model_dir: Path, carla_rows: pa.Table, data: LabelledData
) -> None:
    metrics = json.loads((model_dir / "metrics.json").read_text())
    assert math.isfinite(metrics["rmse"]) and metrics["n"] > 0
    # Inference picks the junction from the ego's route: the one the rows were sampled at.
    for scenario_id, scene in list(scenarios_from_table(carla_rows))[:4]:
        predicted = model.predict(scene)
        assert model.predict(scene, junction="278") == predicted
        mine = data.scenario_id == scenario_id
        np.testing.assert_allclose(
            [predicted[oid] for oid in data.object_id[mine]],
            model.predict_features(data.features[mine]),
            atol=1e-9,
        )


def test_a_heatmap_around_the_papers_junction(model: RelevanceModel, carla_map: LaneMap) -> None:
    ego = top_ego(carla_map)
    centre = carla_map.junctions["278"].center
    builder = HeatmapBuilder(model, HeatmapConfig(half_extent=60.0))
    grid = builder.grid(str(carla_map.path), ego)
    assert grid.relevance.shape == (60, 60)
    np.testing.assert_allclose([grid.x_edges[[0, -1]].mean(), grid.y_edges[[0, -1]].mean()], centre)
    road = np.isfinite(grid.relevance)
    assert 250 < road.sum() < 600 and (grid.relevance[road] >= 0.0).all()
    assert math.isnan(grid.value_at(centre[0] + 25.0, centre[1] + 25.0))  # a block, no road
    for lane_id in SIDES:  # every approach, 8 m before its end (10 m ahead of the ego on its own)
        lane = carla_map.lanes[lane_id]
        p = lane_point(lane, lane.length - 8.0)
        assert math.isfinite(grid.value_at(p.x, p.y)), lane_id
    assert math.isnan(grid.value_at(ego.x, ego.y))  # no car starts on the ego
    # The junction the ego approaches, named: the same grid; another one: its own window.
    named = builder.grid(str(carla_map.path), ego, junction="278")
    np.testing.assert_array_equal(named.relevance, grid.relevance)
    other = builder.grid(str(carla_map.path), ego, junction="194")
    assert other.x_edges[[0, -1]].mean() == pytest.approx(carla_map.junctions["194"].center[0])
    assert other.y_edges[[0, -1]].mean() == pytest.approx(carla_map.junctions["194"].center[1])


def test_heatmap_cli_on_the_map_folder(
    model_dir: Path, carla_map: LaneMap, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    ego = top_ego(carla_map)
    state = {"x": ego.x, "y": ego.y, "heading": ego.heading, "speed": ego.speed}
    scene = {
        "map": str(carla_map.path.parent),
        "ego": {**state, "goal": {"x": ego.goal_x, "y": ego.goal_y}},
    }
    path = tmp_path / "ego.json"
    path.write_text(json.dumps(scene))
    png, npz = tmp_path / "h.png", tmp_path / "h.npz"
    args = [str(path), "--model", str(model_dir), "--out", str(png), "--grid", str(npz)]
    assert heatmap_main([*args, "--extent", "40", "--junction", "278"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert png.stat().st_size > 1000 and report["road_cells"] > 150
    with np.load(npz) as grid:
        assert np.isfinite(grid["relevance"]).sum() == report["road_cells"]
