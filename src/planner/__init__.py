"""planner: an Autoware-like Frenet speed-QP planner on SUMO maps.

from planner import Scenario, plan
result = plan(Scenario.load("examples/free_road.json"))
"""

try:
    from planner import _kernels  # noqa: F401  (the compiled loops, built on install)
except ImportError as error:  # a source tree that was never installed
    raise ImportError(
        "planner._kernels is not built: install the project (`make test`, or "
        "`pip install -e .`), which compiles src/planner/_kernels.c with the C compiler"
    ) from error

from planner.config import PlannerConfig
from planner.planner import plan, plan_prepared
from planner.prepared import PreparedScene, prepare
from planner.result import PlanResult, Trajectory
from planner.scenario import EgoState, ObjectTracks, Scenario, ScenarioError
from planner.speed_solve import PlanStatus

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
