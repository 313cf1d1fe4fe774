"""The OSQP wrapper: a cached solver given new matrix values answers as a fresh one would."""

from __future__ import annotations

from planner_scenes import GOAL_BOTTOM, SOUTH, car, ego, identical, scene

import planner.qp as qp_module
from planner import plan
from planner.planner import clear_caches, clear_ego_caches


def lead_scene(lead_speed: float):
    """The ego at 10 m/s behind a slower lead 50 m ahead: the plan follows it, with follow
    rows whose coefficients depend on the lead's speed."""
    return scene(
        ego(-2.0, 110.0, SOUTH, 10.0, GOAL_BOTTOM),
        car("o1", -2.0, 60.0, SOUTH, lead_speed, GOAL_BOTTOM),
    )


def test_a_solver_updated_in_place_plans_as_a_fresh_one_bit_for_bit() -> None:
    target, other = lead_scene(8.0), lead_scene(5.0)
    clear_caches()
    fresh = plan(target)
    assert fresh.decisions[0].decision.value == "follow"
    # The same solver objects first solve the other scene (other follow coefficients), then
    # get the target's matrix values in place.
    clear_caches()
    first = plan(other)
    solvers = len(qp_module._osqp_cache())
    clear_ego_caches()
    again = plan(target)
    assert len(qp_module._osqp_cache()) == solvers  # no new set-up: updated in place
    assert not identical(first, fresh)
    assert identical(again, fresh)
    assert again.iterations == fresh.iterations
