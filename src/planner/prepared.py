"""A scene prepared once: the ego's road, its empty-scene plan and timing, and every object's
analysis, to plan the scene and any subset of its objects (its counterfactuals)."""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from planner.config import PlannerConfig
from planner.lanemap import LaneMap
from planner.obstacles import (
    DecisionContext,
    EgoTiming,
    SceneAnalysis,
    analyse,
)
from planner.road import (
    RoadContext,
    road_context,
    road_from_state,
)
from planner.scenario import Scenario
from planner.speed_solve import (
    SpeedSolution,
    free_plan,
    initial_accel,
)
from planner.timing import (
    ego_timing,
)


@dataclass(frozen=True, eq=False)
class PreparedScene:
    """A scene analysed once, to plan it and any of its counterfactuals (subsets of its
    objects) without repeating the routing, the empty-scene plan or the objects' analysis.

    Attributes:
        scenario: The scene.
        config: The planner configuration.
        road: Route, path and speed limits of the ego.
        free: The empty-scene speed plan (the counterfactual reference).
        timing: When the free plan reaches each s (None without objects).
        analysis: Every object's occupancy and own constraint (None without objects).
        t: (N+1,) the planner's time grid [s].
        lane_map: The scene's map (for the objects' right of way).
    """

    scenario: Scenario
    config: PlannerConfig
    road: RoadContext
    free: SpeedSolution
    timing: EgoTiming | None
    analysis: SceneAnalysis | None
    t: np.ndarray
    lane_map: LaneMap

    @property
    def initial(self) -> tuple[float, float]:
        """The state every plan of the scene starts from: the ego's speed [m/s] and its
        acceleration within the hard limits [m/s^2] (speed_solve.initial_accel)."""
        return initial_state(self.scenario, self.config)

    @functools.cached_property
    def context(self) -> DecisionContext:
        """What the objects' decisions read of the scene besides the objects and the timing."""
        return decision_context(self.road, self.t, self.config, self.scenario.ego.length)


def decision_context(
    road: RoadContext, t: np.ndarray, config: PlannerConfig, ego_length: float
) -> DecisionContext:
    """The decisions' context of the ego on `road` on the planner grid t (N+1,) [s]: its
    front never beyond the goal."""
    return DecisionContext(
        road.lane_map, road.path, road.s0, t, config.obstacles, road.s_goal + 0.5 * ego_length
    )


def prepare(scenario: Scenario, config: PlannerConfig | None = None) -> PreparedScene:
    """Routes the ego, plans the empty scene and analyses each object on its own."""
    cfg = config or _DEFAULT_CONFIG
    ego = scenario.ego
    initial = initial_state(scenario, cfg)
    road = road_from_state(scenario_road(scenario, cfg), initial, cfg.limits)
    t = np.arange(cfg.horizon.steps + 1) * cfg.horizon.dt
    free = free_plan(road, *initial, cfg)
    timing: EgoTiming | None = None
    analysis: SceneAnalysis | None = None
    lane_map = road.lane_map
    if len(scenario.objects):
        timing = ego_timing(road, initial, cfg, ego.length, ego.width)
        context = decision_context(road, t, cfg, ego.length)
        analysis = analyse(context, scenario.objects, timing)
    return PreparedScene(scenario, cfg, road, free, timing, analysis, t, lane_map)


def scenario_road(scenario: Scenario, config: PlannerConfig) -> RoadContext:
    """The ego's route, reference path and road limits (road_context of its pose and goal;
    cached)."""
    ego = scenario.ego
    return road_context(
        scenario.map,
        (ego.x, ego.y),
        ego.heading,
        (ego.goal_x, ego.goal_y),
        config.horizon.path_resolution,
        config.limits,
    )


def initial_state(scenario: Scenario, config: PlannerConfig) -> tuple[float, float]:
    """The ego's speed [m/s] and its acceleration within the hard limits [m/s^2], the state
    every plan of `scenario` starts from."""
    ego = scenario.ego
    return ego.speed, initial_accel(ego.acceleration, config.limits)


_DEFAULT_CONFIG = PlannerConfig()
