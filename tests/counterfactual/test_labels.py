"""Counterfactual relevance: ADE, the add-one and removal modes, the paper's figures."""

from __future__ import annotations

import math

import numpy as np
import pytest
from cf_support import HALF_PI, by_definition, car, fig1, fig4

from counterfactual import LabelConfig, Mode, ade, label, relevance
from planner import Scenario, Trajectory
from planner.planner import plan_prepared, prepare


def _trajectory(x: np.ndarray, y: np.ndarray) -> Trajectory:
    t = np.arange(1, x.size + 1) * 0.1
    zeros = np.zeros_like(x)
    return Trajectory(t=t, x=x, y=y, heading=zeros, speed=zeros, accel=zeros, s=zeros, d=zeros)


def test_ade_of_a_constant_offset_is_its_length() -> None:
    x = np.linspace(0.0, 20.0, 50)
    a = _trajectory(x, np.zeros(50))
    b = _trajectory(x + 3.0, np.full(50, 4.0))
    assert ade(a, b) == pytest.approx(5.0, abs=1e-12)
    assert ade(a, a) == 0.0


def test_ade_is_the_mean_over_the_steps() -> None:
    a = _trajectory(np.zeros(4), np.zeros(4))
    b = _trajectory(np.array([0.0, 0.0, 2.0, 6.0]), np.zeros(4))
    assert ade(a, b) == pytest.approx(2.0)


def test_ade_rejects_different_lengths() -> None:
    with pytest.raises(ValueError, match="differ in length"):
        ade(_trajectory(np.zeros(3), np.zeros(3)), _trajectory(np.zeros(4), np.zeros(4)))


@pytest.mark.parametrize("ego_speed", [4.0, 8.0])
def test_fig1_add_mode_finds_both_cars_relevant(ego_speed: float) -> None:
    scores = relevance(fig1(ego_speed), mode="add")
    assert set(scores) == {"A", "B"}
    assert scores["A"] > 1.0
    assert scores["B"] > 1.0


@pytest.mark.parametrize("ego_speed", [4.0, 8.0])
def test_fig1_remove_mode_is_confounded(ego_speed: float) -> None:
    scores = relevance(fig1(ego_speed), mode="remove")
    assert scores["A"] == pytest.approx(0.0, abs=0.05)
    assert scores["B"] == pytest.approx(0.0, abs=0.05)


@pytest.mark.parametrize("mode", ["add", "remove"])
def test_fig4_car_waiting_at_the_stop_line_is_irrelevant(mode: str) -> None:
    assert relevance(fig4(), mode=mode) == {"S": 0.0}


def test_car_behind_the_ego_is_exactly_irrelevant() -> None:
    scene = Scenario.from_dict(
        {
            "map": "town01_t",
            "ego": {"x": -2.0, "y": 60.0, "heading": -HALF_PI, "speed": 10.0,
                    "goal": {"x": -2.0, "y": -250.0}},
            "objects": [car("behind", -2.0, 90.0, -HALF_PI, 10.0)],
        }
    )  # fmt: skip
    assert relevance(scene, "add") == {"behind": 0.0}
    assert relevance(scene, "remove") == {"behind": 0.0}
    # Every plan reuses the empty-scene plan: its solve is the only one counted, once.
    labels = label(scene)
    assert labels.plans == 2
    assert labels.solve_time_s == prepare(scene).free.solve_time_s > 0.0


def test_lead_car_standing_in_the_lane_is_relevant() -> None:
    scene = Scenario.from_dict(
        {
            "map": "town01_t",
            "ego": {"x": -2.0, "y": 150.0, "heading": -HALF_PI, "speed": 10.0,
                    "goal": {"x": -2.0, "y": -250.0}},
            "objects": [car("lead", -2.0, 90.0, -HALF_PI, 0.0)],
        }
    )  # fmt: skip
    labels = label(scene)
    assert labels.decisions == ("stop",)
    # Alone it is the whole scene: both counterfactuals compare the same two plans.
    assert labels.add[0] > 1.0
    assert labels.remove[0] == labels.add[0]
    # The empty-scene plan's solve and the one with the car, each once.
    with_car = plan_prepared(prepare(scene))
    assert not with_car.speed_reused
    assert labels.solve_time_s > prepare(scene).free.solve_time_s


def test_empty_scene_has_no_labels() -> None:
    assert relevance(fig1().empty()) == {}
    labels = label(fig1().empty())
    assert labels.object_ids == ()
    assert labels.reference_status == "ok"


def test_labelling_leaves_the_scenario_unchanged() -> None:
    scene = fig1()
    before = scene.to_dict()
    label(scene)
    assert scene.to_dict() == before


def test_labels_equal_the_definition_bit_for_bit() -> None:
    """Fig. 1 plus a car behind the ego, one driving away and one parked on another arm:
    pruned or not, the labels are those of fresh plans of every counterfactual scene."""
    base = fig1().to_dict()
    base["objects"] += [
        car("behind", -60.0, -2.0, 0.0, 8.0),
        car("away", -2.0, -30.0, -HALF_PI, 12.0),
        car("parked", -150.0, 2.0, math.pi, 0.0),
    ]
    scene = Scenario.from_dict(base)
    expected = by_definition(scene)
    pruned = label(scene, config=LabelConfig(prune=True))
    unpruned = label(scene, config=LabelConfig(prune=False))
    for labels in (pruned, unpruned):
        assert labels.add.tolist() == expected["add"]
        assert labels.remove.tolist() == expected["remove"]
        assert list(labels.add_status) == expected["add_status"]
        assert list(labels.remove_status) == expected["remove_status"]
    assert pruned.plans < unpruned.plans
    assert pruned.decisions[2:] == ("ignore", "ignore", "ignore")


def test_modes_are_independent_of_each_other() -> None:
    scene = fig1()
    both = label(scene)
    assert np.array_equal(label(scene, modes=[Mode.ADD]).add, both.add)
    assert np.array_equal(label(scene, modes=["remove"]).remove, both.remove)
    assert np.isnan(label(scene, modes=["add"]).remove).all()


def test_unknown_mode_is_rejected() -> None:
    with pytest.raises(ValueError):
        relevance(fig1(), mode="swap")


def test_relevance_stays_callable_after_importing_the_cli_module() -> None:
    import counterfactual
    import counterfactual.relevance

    assert counterfactual.relevance(fig4()) == {"S": 0.0}
