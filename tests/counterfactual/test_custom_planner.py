"""The labeller with another planner than ours (counterfactual.Planner): the IDM planner of
idm_planner.py on the paper's Fig. 3 scene, and what the labeller checks of a plan."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pytest
from cf_support import HALF_PI, car
from idm_planner import IDMPlan, IDMPlanner, Points

from counterfactual import DefaultPlanner, LabelConfig, Planner, label, relevance
from planner import PlannerConfig, Scenario, plan

ROOT = Path(__file__).resolve().parents[2]


def fig3_with_a_car_behind() -> Scenario:
    """The paper's Fig. 3 (o1 turns left from the stem across the ego's path, the ego drives
    straight through at 13.89 m/s) plus a car 30 m behind the ego, slower than it."""
    scene = Scenario.load(ROOT / "examples" / "fig3_crossing_left_turn.json").to_dict()
    scene["objects"].append(car("behind", -2.0, 90.0, -HALF_PI, 10.0))
    return Scenario.from_dict(scene)


def test_the_idm_planner_is_a_planner() -> None:
    assert isinstance(IDMPlanner(), Planner)
    assert isinstance(DefaultPlanner(), Planner)


def test_its_empty_scene_plan_is_constant_speed_along_the_route() -> None:
    scene = fig3_with_a_car_behind()
    t = 0.1 * np.arange(1, 51)
    reference = IDMPlanner().plan(scene.empty()).trajectory
    # Southbound on the lane x = -2 at the ego's 13.89 m/s, from y = 60.
    np.testing.assert_allclose(reference.x, -2.0, atol=1e-9)
    np.testing.assert_allclose(reference.y, 60.0 - 13.89 * t, atol=1e-9)


def test_it_labels_the_fig3_scene() -> None:
    scene = fig3_with_a_car_behind()
    scores = relevance(scene, mode="add", planner=IDMPlanner())
    assert set(scores) == {"o1", "behind"}
    # Never ahead of the ego: never a lead, the plan is the empty scene's, ADE exactly 0.
    assert scores["behind"] == 0.0
    # o1 enters the ego's lane 4.0 s from now, its centre ~6 m ahead of the ego's (a lead from
    # then on, until it has crossed): the IDM ego brakes from then on, and only then. A planner
    # that only follows reacts late to a crossing car: o1 is relevant, less so than to ours.
    free = IDMPlanner().plan(scene.empty()).trajectory
    slowed = IDMPlanner().plan(scene.with_objects([0])).trajectory
    assert slowed.y[:40].tolist() == free.y[:40].tolist()
    assert np.all(slowed.y[40:] > free.y[40:])
    assert slowed.y[-1] - free.y[-1] > 2.0
    assert math.isfinite(scores["o1"]) and scores["o1"] > 0.1
    assert scores["o1"] == pytest.approx(float(np.mean(slowed.y - free.y)), abs=1e-9)
    assert scores["o1"] < relevance(scene, mode="add")["o1"]


def test_another_planner_is_called_on_every_counterfactual_scene() -> None:
    scene = fig3_with_a_car_behind()
    labels = label(scene, planner=IDMPlanner())
    # The empty scene, the full scene, each object alone; all-but-one of two objects is the
    # other alone, planned once. No pruning, no decisions.
    assert labels.plans == 4
    assert labels.decisions == ("", "")
    assert labels.add_status == labels.remove_status == ("ok", "ok")
    assert labels.solve_time_s == 0.0 < labels.plan_time_s
    assert labels.remove.tolist() == [labels.add[0], 0.0]


def test_ours_passed_explicitly_gives_the_default_labels_bit_for_bit() -> None:
    scene = fig3_with_a_car_behind()
    config = PlannerConfig()
    ours = label(scene, planner=DefaultPlanner(config))
    default = label(scene)
    assert ours.add.tolist() == default.add.tolist()
    assert ours.remove.tolist() == default.remove.tolist()
    assert ours.decisions == default.decisions == ("yield", "ignore")
    # Pruned: the car behind is never planned alone.
    assert ours.plans == default.plans == 2

    # Not pruned, through the protocol (a subclass is not ours), the same labels.
    class Wrapped(DefaultPlanner):
        pass

    wrapped = label(scene, planner=Wrapped(config))
    assert wrapped.add.tolist() == default.add.tolist()
    assert wrapped.remove.tolist() == default.remove.tolist()
    assert wrapped.plans == 4
    assert DefaultPlanner(config).plan(scene).trajectory.y.tolist() == (
        plan(scene, config).trajectory.y.tolist()
    )


@dataclass(frozen=True)
class Shortened:
    """The IDM planner's plans, cut or spoilt, to check what the labeller accepts."""

    points: int = 50
    spoil: bool = False

    def plan(self, scenario: Scenario) -> IDMPlan:
        traj = IDMPlanner().plan(scenario).trajectory
        y = traj.y.copy()
        if self.spoil:
            y[3] = np.nan
        return IDMPlan(Points(traj.x[: self.points], y[: self.points]), status="ok")


def test_a_trajectory_of_another_length_is_refused() -> None:
    with pytest.raises(
        ValueError, match=r"trajectory.x of shape \(49,\); the labeller needs \(50,\)"
    ):
        relevance(fig3_with_a_car_behind(), planner=Shortened(points=49))


def test_a_non_finite_trajectory_is_refused() -> None:
    with pytest.raises(ValueError, match=r"non-finite trajectory\.y"):
        relevance(fig3_with_a_car_behind(), planner=Shortened(spoil=True))


def test_the_horizon_sets_the_points_asked_for() -> None:
    config = LabelConfig(
        planner=replace(PlannerConfig(), horizon=replace(PlannerConfig().horizon, steps=49))
    )
    scores = relevance(fig3_with_a_car_behind(), config=config, planner=Shortened(points=49))
    assert scores["behind"] == 0.0


def test_the_docs_show_the_idm_planner_as_it_is() -> None:
    source = (Path(__file__).parent / "idm_planner.py").read_text()
    docs = (ROOT / "docs" / "counterfactual.md").read_text()
    assert source.split('"""\n\n', 1)[1] in docs
