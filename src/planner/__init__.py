"""planner: an Autoware-like Frenet speed-QP planner on SUMO maps.

from planner import Scenario, plan
result = plan(Scenario.load("examples/free_road.json"))
"""

from planner.config import PlannerConfig
from planner.planner import (
    PlanResult,
    PlanStatus,
    PreparedScene,
    Trajectory,
    plan,
    plan_prepared,
    prepare,
)
from planner.scenario import EgoState, ObjectTracks, Scenario, ScenarioError

__all__ = [
    "EgoState",
    "ObjectTracks",
    "PlanResult",
    "PlanStatus",
    "PlannerConfig",
    "PreparedScene",
    "Scenario",
    "ScenarioError",
    "Trajectory",
    "plan",
    "plan_prepared",
    "prepare",
]
