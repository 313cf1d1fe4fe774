"""The paper's Fig. 3-6 placed at CARLA's Town01 junction 278 (the committed maps/town01) and
on the built-in map: where the egos and cars stand, and what the planner does with them."""

from __future__ import annotations

import math

import numpy as np
import pytest

from counterfactual import relevance
from model.features import approached_junction
from model.heatmap import PAPER_FIGURES
from model.paper_scenes import (
    FIGURE_DISTANCE,
    SceneError,
    figure_egos,
    pair_scenes,
)
from planner import plan
from planner.lanemap import load_map

CENTRE_278 = np.array([331.3, 196.5])  # [m] junction 278 of the import (docs/counterfactual.md)


def test_the_built_in_map_keeps_its_figures() -> None:
    assert figure_egos() == PAPER_FIGURES
    scenes = pair_scenes()
    assert set(scenes) == {"fig3_crossing_left_turn", "fig4_waiting_at_stop_line"}
    assert all(s.map == "town01_t" for s in scenes.values())


def test_town01_figure_egos_approach_junction_278_from_their_arms() -> None:
    lane_map = load_map("town01")
    egos = figure_egos("town01", "278")
    assert set(egos) == set(PAPER_FIGURES)
    # Through road north-south, the stem from the west (as on the built-in map).
    arms = {
        "fig5_top_straight_50kmh": -math.pi / 2,  # heading south, from the top
        "fig6_left_turning_right_50kmh": 0.0,  # east, from the stem
        "fig6_bottom_turning_left_50kmh": math.pi / 2,  # north, from the bottom
    }
    for name, heading in arms.items():
        ego = egos[name]
        offset = np.hypot(ego.x - CENTRE_278[0], ego.y - CENTRE_278[1])
        assert offset == pytest.approx(FIGURE_DISTANCE, abs=0.5)
        assert abs(math.remainder(ego.heading - heading, 2 * math.pi)) < 0.01
        assert approached_junction(lane_map, ego)[0] == "278"
    assert egos["fig5_top_straight_50kmh"].speed == pytest.approx(50 / 3.6)
    assert egos["fig5_top_straight_20kmh"].speed == pytest.approx(20 / 3.6)
    # Goals beyond the exits: south for the straight run and the right turn, west for the left.
    assert egos["fig5_top_straight_50kmh"].goal_y < CENTRE_278[1] - 100.0
    assert egos["fig6_left_turning_right_50kmh"].goal_y < CENTRE_278[1] - 100.0
    assert egos["fig6_bottom_turning_left_50kmh"].goal_x < CENTRE_278[0] - 100.0


def test_town01_fig3_car_makes_the_ego_yield_and_fig4_car_changes_nothing() -> None:
    scenes = pair_scenes("town01", "278")
    fig3, fig4 = scenes["fig3_crossing_left_turn"], scenes["fig4_waiting_at_stop_line"]
    # The paper's Fig. 3: the priority ego slows for a car from the stem turning left (its
    # ADE 6.1 m); ours yields too.
    decisions = {d.object_id: d.decision.value for d in plan(fig3).decisions}
    assert decisions == {"o1": "yield"}
    assert relevance(fig3, mode="add")["o1"] > 1.0
    # Fig. 4: a car standing at the stem's stop line: both plans coincide.
    assert relevance(fig4, mode="add") == {"o1": 0.0}
    car = fig4.objects
    assert car.speed[0] == 0.0 and np.all(car.traj[0] == [car.x[0], car.y[0]])
    # Its front at the stop line (5.8 m west of the centre: docs/counterfactual.md).
    assert CENTRE_278[0] - (car.x[0] + 2.5) == pytest.approx(5.8, abs=0.5)


def test_figures_need_a_named_t_junction() -> None:
    with pytest.raises(SceneError, match="name the junction"):
        figure_egos("town01")
    with pytest.raises(SceneError, match="not a junction"):
        pair_scenes("town01", "no_such_junction")


def test_the_town01_examples_are_the_placed_scenes() -> None:
    # examples/town01/*.json (written by examples/generate.py) are what pair_scenes builds.
    import json
    from pathlib import Path

    from model.paper_scenes import pair_scene_dicts

    folder = Path(__file__).resolve().parents[2] / "examples" / "town01"
    for name, doc in pair_scene_dicts("town01", "278").items():
        assert json.loads((folder / f"{name}.json").read_text()) == doc
