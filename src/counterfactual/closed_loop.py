"""Closed loop: the ego driven through SUMO traffic by our planner, with only the objects a
filter keeps (docs/closed_loop.md).

    python -m counterfactual.closed_loop --map MAP [--junction ID] --episodes N --seed S
        --filter FILTER [--filter FILTER ...] [--model DIR] --out DIR [--workers K]
        [--executor local|ray] [--ray-address ADDR] [--time-limit SECONDS]
        [--replan-interval SECONDS] [--start-headway SECONDS] [--progress | --no-progress]

An episode (:func:`run_episode`), a pure function of the seed, the episode index and the
filter:

1. The traffic as counterfactual.generate makes it: episode i draws its density (uniform in
   TrafficConfig.density_range), SUMO seed, traffic and ego generators from
   SeedSequence(seed, spawn_key=(i,)) (counterfactual.dataset.unit_seeds), SUMO fills and warms
   up the network.
2. The ego is sampled as in the dataset (counterfactual.sampling: 15-50 m before the junction,
   a goal 200-250 m on) and inserted as a SUMO vehicle on its route.
3. Every step dt = 0.1 s (the planner's and SUMO's step): the vehicles within D_max of road
   distance are perceived with their boxes and a 10 s prediction at constant speed along their
   lane and route (counterfactual.predictor); the filter (counterfactual.filters) keeps some;
   the planner plans with those, from the speed and acceleration the ego has (the last plan's
   at this step, as Autoware's motion_velocity_smoother stitches its initial motion); the ego
   moves to the plan's first point (0.1 s) in SUMO (moveToXY), SUMO steps, and the ego's box
   is checked against every vehicle's. (--replan-interval plans less often and drives the
   plan in between.)
4. It ends at the goal (the ego's centre within ClosedLoopConfig.goal_tolerance of it), at a
   collision, or at the time limit (30 s).

The same seed gives every filter the same traffic, ego and goal up to the first step at which
their plans differ, so the episodes pair up. Each finished episode is one Parquet file, written
atomically (DIR/episodes/FILTER/episode-00000.parquet): a killed run resumes where it stopped,
and any number of workers gives the same rows (the timing columns aside). At the end, all
episodes in DIR go to DIR/results.parquet, DIR/report.md and DIR/report.png
(counterfactual.loop_report).

Invalid input: one line `error: ...` on stderr, exit code 2; a worker process that died: exit
code 1 (run the same command again).
"""

from __future__ import annotations

import argparse
import dataclasses
import functools
import hashlib
import json
import math
import os
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from counterfactual import shards
from counterfactual.config import (
    ConfigError,
    EgoConfig,
    ExecutorKind,
    LabelConfig,
    TrafficConfig,
)
from counterfactual.dataset import (
    WorkerError,
    labeller_code_sha256,
    local_executor,
    ray_executor,
    unit_seeds,
)
from counterfactual.filters import FilterContext, FilterKind, FilterSpec, parse_filter, select
from counterfactual.loop_metrics import Boxes as _Boxes
from counterfactual.loop_metrics import (
    behind,
    box_gaps,
    comfort,
    one_box,
    overlapping,
    times_to_collision,
)
from counterfactual.network import RoadGraph, edge_graph, map_area_km2, road_graph
from counterfactual.predictor import PredictorConfig, predict
from counterfactual.sampling import EgoSample, SamplingError, sample_ego
from counterfactual.shards import DatasetError
from counterfactual.snapshot import VehicleStates
from planner import EgoState, PlannerConfig, PlanStatus, Scenario, plan
from planner.lanemap import LaneMap, MapError, load_map, resolve_map_path
from planner.planner import clear_ego_caches
from planner.prepared import scenario_road

EPISODE_DIR = "episodes"
# [s] the time gap an episode's ego starts with to the cars ahead and behind in its lane
# (EgoConfig.headway): the dataset's placements, 1 m from a car at any speed, leave no plan a
# way out.
CLOSED_LOOP_HEADWAY = 1.0
MANIFEST = "manifest.json"
RESULTS = "results.parquet"
FORMAT_VERSION = 1
# Columns that hold wall times: they differ between runs; every other column is a function of
# the configuration, the filter and the episode.
TIMING_COLUMNS = (
    "plan_time_mean_s",
    "plan_time_full_mean_s",
    "plan_time_full_per_plan_s",
    "filter_time_mean_s",
    "plan_time_per_plan_s",
    "wall_s",
)


@dataclass(frozen=True)
class ScriptedScene:
    """A hand-made episode instead of random traffic: no random vehicles, these ones (SUMO
    inserts them one step before the ego starts), and the ego where it is given.

    Attributes:
        vehicles: The other vehicles (counterfactual.traffic.ScriptedVehicle: id, route,
            depart_pos [m], depart_speed [m/s]).
        ego: The ego, its route and goal (counterfactual.sampling.EgoSample).
    """

    vehicles: tuple[Any, ...]
    ego: EgoSample


@dataclass(frozen=True)
class ClosedLoopConfig:
    """An evaluation's episodes; everything here determines the rows.

    Attributes:
        map: Map name under maps/ or a path to a SUMO .net.xml.
        seed: Seed of the whole evaluation.
        time_limit: An episode ends after this long [s].
        replan_interval: The ego plans every this long [s] (a multiple of the step, at most
            the plan's horizon) and drives its plan in between; each plan starts from the
            speed and acceleration the last one reached (EgoState.acceleration).
        goal_tolerance: The goal is reached when the ego's centre is this close [m].
        gap_range: Gaps and times to collision are measured to the vehicles whose centres lie
            within this distance of the ego's [m].
        traffic: The SUMO traffic (as the dataset's).
        ego: The ego's placement (as the dataset's, with a time gap of 1 s to the cars ahead
            and behind in its lane: EgoConfig.headway; ego.object_range is D_max).
        planner: The planner.
        predictor: The prediction grid.
        scripted: A hand-made scene for every episode instead of random traffic (tests).
    """

    map: str = "town01_t"
    seed: int = 0
    time_limit: float = 30.0
    replan_interval: float = 0.1
    goal_tolerance: float = 2.0
    gap_range: float = 50.0
    traffic: TrafficConfig = field(default_factory=TrafficConfig)
    ego: EgoConfig = field(default_factory=lambda: EgoConfig(headway=CLOSED_LOOP_HEADWAY))
    planner: PlannerConfig = field(default_factory=PlannerConfig)
    predictor: PredictorConfig = field(default_factory=PredictorConfig)
    scripted: ScriptedScene | None = None

    def __post_init__(self) -> None:
        if self.seed < 0:
            raise ConfigError(f"seed must be >= 0, got {self.seed}")
        if not (math.isfinite(self.time_limit) and self.time_limit > 0.0):
            raise ConfigError(f"time limit must be > 0 s, got {self.time_limit}")
        if self.goal_tolerance <= 0.0 or self.gap_range <= 0.0:
            raise ConfigError("goal_tolerance and gap_range must be > 0")
        self.traffic.validate()
        self.ego.validate()
        ratio = self.replan_interval / self.traffic.step_length
        if abs(ratio - round(ratio)) > 1e-9 or round(ratio) < 1:
            raise ConfigError(
                f"replan interval must be a multiple of {self.traffic.step_length} s, "
                f"got {self.replan_interval}"
            )
        if round(ratio) > self.planner.horizon.steps:
            raise ConfigError(
                f"replan interval must be at most the plan's horizon "
                f"({self.planner.horizon.duration} s), got {self.replan_interval}"
            )
        if abs(self.planner.horizon.dt - self.traffic.step_length) > 1e-9:
            raise ConfigError(
                f"the planner's step ({self.planner.horizon.dt} s) must be SUMO's step "
                f"({self.traffic.step_length} s): the ego moves one plan step per SUMO step"
            )

    @property
    def dt(self) -> float:
        """The loop's step [s]."""
        return self.traffic.step_length

    @property
    def replan_steps(self) -> int:
        """Steps between two plans."""
        return round(self.replan_interval / self.dt)

    @property
    def max_steps(self) -> int:
        """Steps before the time limit."""
        return round(self.time_limit / self.dt)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict of every field but `scripted`."""
        d = dataclasses.asdict(dataclasses.replace(self, scripted=None))
        d.pop("scripted")
        return json.loads(json.dumps(d))


@dataclass(frozen=True)
class EpisodeUnit:
    """One episode under one filter: the unit of work and of resumption.

    Attributes:
        filter: The filter's text (FilterSpec.name).
        episode: The episode index.
    """

    filter: str
    episode: int


@dataclass(frozen=True)
class EpisodeResult:
    """A finished episode: one row (episode_columns)."""

    unit: EpisodeUnit
    row: dict[str, Any]


# ---------------------------------------------------------------------------------------------
# One episode


def _lane_index(lane_map: LaneMap, lane_id: str) -> int:
    lane = lane_map.lanes[lane_id]
    return int(lane_id[len(lane.edge_id) + 1 :])


def route_edges(lane_map: LaneMap, lane_ids: Sequence[str]) -> tuple[str, ...]:
    """The normal edges of a planner route (lane ids, internal lanes included), in order."""
    out: list[str] = []
    for lid in lane_ids:
        lane = lane_map.lanes[lid]
        if not lane.is_internal and (not out or out[-1] != lane.edge_id):
            out.append(lane.edge_id)
    return tuple(out)


def perceived(
    graph: RoadGraph,
    ego_lane: tuple[str, float, tuple[float, float]],
    states: VehicleStates,
    max_distance: float,
) -> np.ndarray:
    """Indices (ascending) of the vehicles within max_distance [m] of road distance of the
    ego, whose lane, arc length [m] and centre [m] are ego_lane (counterfactual.network)."""
    here = graph.point(*ego_lane)
    keep = [
        i
        for i in range(len(states))
        if graph.between(
            here,
            graph.point(
                states.lane_ids[i],
                float(states.lane_s[i]),
                (float(states.x[i]), float(states.y[i])),
            ),
        )
        <= max_distance
    ]
    return np.array(keep, dtype=int)


def subset_states(states: VehicleStates, idx: np.ndarray) -> VehicleStates:
    """The vehicles at indices idx."""
    return VehicleStates(
        time=states.time,
        ids=tuple(states.ids[i] for i in idx),
        lane_ids=tuple(states.lane_ids[i] for i in idx),
        lane_s=states.lane_s[idx],
        x=states.x[idx],
        y=states.y[idx],
        heading=states.heading[idx],
        speed=states.speed[idx],
        length=states.length[idx],
        width=states.width[idx],
        route_ahead=tuple(states.route_ahead[i] for i in idx),
    )


def _boxes(states: VehicleStates) -> _Boxes:
    return _Boxes(states.x, states.y, states.heading, states.length, states.width, states.speed)


def timed_plan(scenario: Scenario, config: PlannerConfig) -> Any:
    """The planner's plan of a scene, timed from cold per-ego caches (the empty-scene plan:
    the oracle's labels or the model's features planned the same ego before and would make
    this plan look faster) but with the route and reference path made beforehand (they do not
    depend on the objects, and cost every filter the same); plans do not depend on caches."""
    clear_ego_caches()
    scenario_road(scenario, config)
    return plan(scenario, config)


def plan_both(
    scenario: Scenario, keep: np.ndarray, config: PlannerConfig, step: int
) -> tuple[Any, float]:
    """The plan with the kept objects, and the planning time [s] of the same scene with all
    of them, timed back to back (first one, then the other, alternating with the step), so
    that their ratio does not depend on how busy the machine was; for a filter that keeps
    everything the one plan and its time."""
    if keep.size == len(scenario.objects):
        result = timed_plan(scenario, config)
        return result, result.plan_time_s
    filtered = scenario.with_objects(keep)
    if step % 2:
        full = timed_plan(scenario, config)
        result = timed_plan(filtered, config)
    else:
        result = timed_plan(filtered, config)
        full = timed_plan(scenario, config)
    return result, full.plan_time_s


@dataclass
class _Trace:
    """What an episode records step by step (mutable, local to one episode)."""

    perceived: list[int] = field(default_factory=list)
    planned: list[int] = field(default_factory=list)
    plan_time: list[float] = field(default_factory=list)
    plan_time_full: list[float] = field(default_factory=list)
    filter_time: list[float] = field(default_factory=list)
    speeds: list[float] = field(default_factory=list)
    fallbacks: int = 0
    distance: float = 0.0
    min_gap: float = math.inf
    min_ttc: float = math.inf


def _ego_lane(result: Any, k: int, fallback: tuple[str, float]) -> tuple[str, float]:
    """The lane and arc length [m] along it of the plan's k-th point."""
    path = result.path
    s = float(result.trajectory.s[k])
    at = int(np.clip(np.searchsorted(path.s, s), 0, path.s.size - 1))
    li = int(path.lane_index[at])
    if li < 0 or li >= len(path.lane_ids):
        return fallback
    return path.lane_ids[li], s - float(path.lane_start_s[li])


def _setup_row(config: ClosedLoopConfig, spec: FilterSpec, episode: int) -> dict[str, Any]:
    return {"filter": spec.name, "episode": episode, "seed": config.seed}


def run_episode(
    config: ClosedLoopConfig, spec: FilterSpec, episode: int, context: FilterContext
) -> dict[str, Any]:
    """One episode (module docstring) as one row (episode_columns); a failure (SUMO, the ego
    could not be placed, a planner exception) is a row with outcome 'failed', never raised."""
    from counterfactual.traffic import EgoVehicle, LiveTraffic, TrafficError

    start_wall = time.perf_counter()
    lane_map = load_map(config.map)
    graph = road_graph(config.map)
    u_density, sumo_seed, traffic_rng, ego_rng = unit_seeds(config.seed, episode)
    low, high = config.traffic.density_range
    density = low + (high - low) * u_density
    vehicles = max(1, round(density * map_area_km2(lane_map)))
    if config.scripted is not None:
        density, vehicles = 0.0, 0
    row = _setup_row(config, spec, episode)
    row.update(sumo_seed=sumo_seed, density_veh_per_km2=density, vehicles=vehicles)
    trace = _Trace()
    outcome, error = "time_limit", ""
    collision: tuple[str, float, bool] | None = None
    goal_time = math.nan
    ego: EgoSample | None = None
    try:
        with LiveTraffic(
            resolve_map_path(config.map),
            edge_graph(config.map),
            config.traffic,
            vehicles,
            sumo_seed,
            traffic_rng,
        ) as traffic:
            traffic.warm_up()
            if config.scripted is not None:
                traffic.add_scripted(config.scripted.vehicles)
                traffic.step()
                ego = config.scripted.ego
            states = traffic.states()
            if ego is None:
                snapshot = states.snapshot(config.traffic.vehicle.object_class)
                ego = sample_ego(lane_map, config.map, snapshot, config.ego, ego_rng)
            traffic.insert_ego(
                EgoVehicle(
                    route_edges(lane_map, ego.route),
                    _lane_index(lane_map, ego.start.lane_id),
                    ego.length,
                    ego.width,
                )
            )
            context = dataclasses.replace(context, junction=ego.junction_id)
            state = ego.state()
            lane = (ego.start.lane_id, ego.start.s)
            trace.speeds.append(state.speed)
            result: Any = None
            since = 0
            for step in range(config.max_steps):
                if step % config.replan_steps == 0:
                    idx = perceived(
                        graph, (*lane, (state.x, state.y)), states, config.ego.object_range
                    )
                    objects = predict(lane_map, subset_states(states, idx), config.predictor)
                    scenario = Scenario(map=config.map, ego=state, objects=objects)
                    selection = select(spec, scenario, context)
                    result, full_time = plan_both(scenario, selection.keep, config.planner, step)
                    trace.plan_time_full.append(full_time)
                    trace.perceived.append(len(objects))
                    trace.planned.append(int(selection.keep.size))
                    trace.plan_time.append(result.plan_time_s)
                    trace.filter_time.append(selection.time_s)
                    trace.fallbacks += int(result.status is PlanStatus.FALLBACK)
                    since = 0
                traj = result.trajectory
                lane = _ego_lane(result, since, lane)
                new = EgoState(
                    x=float(traj.x[since]),
                    y=float(traj.y[since]),
                    heading=float(traj.heading[since]),
                    speed=float(traj.speed[since]),
                    goal_x=state.goal_x,
                    goal_y=state.goal_y,
                    length=state.length,
                    width=state.width,
                    acceleration=float(traj.accel[since]),
                )
                since += 1
                trace.distance += math.hypot(new.x - state.x, new.y - state.y)
                state = new
                trace.speeds.append(state.speed)
                traffic.move_ego(state.x, state.y, state.heading, state.speed)
                traffic.step()
                states = traffic.states()
                now = (step + 1) * config.dt
                collision = _check(config, state, states, trace, now)
                if collision is not None:
                    outcome = "collision"
                    break
                if math.hypot(state.x - state.goal_x, state.y - state.goal_y) <= (
                    config.goal_tolerance
                ):
                    outcome, goal_time = "goal", now
                    break
    except TrafficError as e:
        outcome, error = "failed", f"sumo: {e}"
    except SamplingError as e:
        outcome, error = "failed", f"ego: {e}"
    except Exception as e:  # the planner's failure is this episode's, not the run's
        outcome, error = "failed", f"planner: {type(e).__name__}: {e}"
    row.update(_ego_columns(ego))
    row.update(_outcome_columns(config, trace, outcome, error, collision, goal_time))
    row["wall_s"] = time.perf_counter() - start_wall
    return row


def _check(
    config: ClosedLoopConfig,
    state: EgoState,
    states: VehicleStates,
    trace: _Trace,
    now: float,
) -> tuple[str, float, bool] | None:
    """Updates the minimum gap and time to collision; the collision (vehicle id, time [s],
    whether it came from behind) if the ego's box touches a vehicle's."""
    ego_box = one_box(state.x, state.y, state.heading, state.length, state.width, state.speed)
    near = np.flatnonzero(np.hypot(states.x - state.x, states.y - state.y) <= config.gap_range)
    if not near.size:
        return None
    boxes = _boxes(subset_states(states, near))
    hit = overlapping(ego_box, boxes)
    gaps = box_gaps(ego_box, boxes)
    trace.min_gap = min(trace.min_gap, float(gaps.min()))
    trace.min_ttc = min(trace.min_ttc, float(times_to_collision(ego_box, boxes, gaps).min()))
    if hit.any():
        j = int(near[int(np.argmax(hit))])
        return states.ids[j], now, behind(ego_box, float(states.x[j]), float(states.y[j]))
    return None


def _ego_columns(ego: EgoSample | None) -> dict[str, Any]:
    if ego is None:
        return {
            "junction_id": "",
            "ego_start_lane": "",
            "ego_distance_to_junction_m": math.nan,
            "ego_start_speed": math.nan,
            "goal_distance_m": math.nan,
        }
    return {
        "junction_id": ego.junction_id,
        "ego_start_lane": ego.start.lane_id,
        "ego_distance_to_junction_m": float(ego.distance_to_junction),
        "ego_start_speed": float(ego.speed),
        "goal_distance_m": float(ego.goal_distance),
    }


def _outcome_columns(
    config: ClosedLoopConfig,
    trace: _Trace,
    outcome: str,
    error: str,
    collision: tuple[str, float, bool] | None,
    goal_time: float,
) -> dict[str, Any]:
    steps = len(trace.speeds) - 1
    plans = len(trace.planned)
    ride = comfort(np.array(trace.speeds), config.dt)
    perceived_total = int(sum(trace.perceived))
    planned_total = int(sum(trace.planned))
    return {
        "outcome": outcome,
        "error": error,
        "steps": steps,
        "duration_s": steps * config.dt,
        "reached_goal": outcome == "goal",
        "time_to_goal_s": goal_time,
        "distance_m": trace.distance,
        "collision": collision is not None,
        "collision_object": collision[0] if collision else "",
        "collision_time_s": collision[1] if collision else math.nan,
        "collision_from_behind": bool(collision[2]) if collision else False,
        "min_gap_m": trace.min_gap,
        "min_ttc_s": trace.min_ttc,
        "max_decel_mps2": ride.max_decel,
        "max_jerk_mps3": ride.max_jerk,
        "fallbacks": trace.fallbacks,
        "plans": plans,
        "perceived_mean": perceived_total / plans if plans else 0.0,
        "planned_mean": planned_total / plans if plans else 0.0,
        "perceived_total": perceived_total,
        "planned_total": planned_total,
        "plan_time_mean_s": float(np.mean(trace.plan_time)) if plans else 0.0,
        "plan_time_full_mean_s": float(np.mean(trace.plan_time_full)) if plans else 0.0,
        "filter_time_mean_s": float(np.mean(trace.filter_time)) if plans else 0.0,
        "perceived_per_plan": list(trace.perceived),
        "planned_per_plan": list(trace.planned),
        "plan_time_per_plan_s": list(trace.plan_time),
        "plan_time_full_per_plan_s": list(trace.plan_time_full),
    }


# ---------------------------------------------------------------------------------------------
# Many episodes: work units, resumption, executors


def episode_path(root: Path, spec: FilterSpec, episode: int) -> Path:
    """Where an episode's row is written."""
    return root / EPISODE_DIR / spec.slug / f"episode-{episode:05d}.parquet"


def done_episodes(root: Path, spec: FilterSpec) -> set[int]:
    """The episodes of a filter whose row exists."""
    folder = root / EPISODE_DIR / spec.slug
    if not folder.is_dir():
        return set()
    out = set()
    for p in folder.glob("episode-*.parquet"):
        digits = p.stem.removeprefix("episode-")
        if digits.isdigit():
            out.add(int(digits))
    return out


@functools.lru_cache(maxsize=4)
def _load_model(model_dir: str) -> Any:
    """The relevance model, once per process (loading does not change what it predicts)."""
    from model.inference import RelevanceModel

    return RelevanceModel.load(model_dir)


def run_unit(config: ClosedLoopConfig, model_dir: str | None, unit: EpisodeUnit) -> EpisodeResult:
    """One work unit (picklable through functools.partial, for the executors)."""
    spec = parse_filter(unit.filter)
    model = _load_model(model_dir) if (spec.needs_model and model_dir) else None
    context = FilterContext(
        model=model,
        junction=config.ego.junction,
        labels=LabelConfig(planner=config.planner),
    )
    return EpisodeResult(unit, run_episode(config, spec, unit.episode, context))


def _identity(config: ClosedLoopConfig) -> dict[str, Any]:
    net = resolve_map_path(config.map)
    return {
        "format": FORMAT_VERSION,
        "config": config.to_dict(),
        "map_sha256": hashlib.sha256(net.read_bytes()).hexdigest(),
        "code_sha256": labeller_code_sha256(),
    }


def _check_directory(root: Path, identity: dict[str, Any]) -> None:
    path = root / MANIFEST
    if path.exists():
        old = shards.read_json(path)
        if {k: old.get(k) for k in identity} != identity:
            differing = [k for k in identity if old.get(k) != identity[k]]
            raise DatasetError(
                f"{root} holds closed-loop episodes of another configuration or code "
                f"({', '.join(differing)} differs); use another --out or the same arguments"
            )
        return
    if root.exists() and any(root.iterdir()):
        raise DatasetError(f"{root} is not empty and holds no {MANIFEST}")


def _check_model(root: Path, spec: FilterSpec, model_dir: str | None) -> None:
    """A model filter needs a model, and keeps the one its first episodes were run with."""
    if not spec.needs_model:
        return
    if model_dir is None:
        raise ConfigError(f"filter {spec.name} needs --model DIR")
    meta = _load_model(model_dir).metadata
    marker = root / EPISODE_DIR / spec.slug / "model.json"
    if marker.exists():
        if shards.read_json(marker).get("model_sha256") != meta["model_sha256"]:
            raise DatasetError(
                f"{root}: filter {spec.name} was run with another model; use another --out"
            )
        return
    marker.parent.mkdir(parents=True, exist_ok=True)
    shards.write_json(marker, {"model_sha256": meta["model_sha256"], "model_dir": model_dir})


@dataclass(frozen=True)
class RunOptions:
    """How the episodes are run (not what they give).

    Attributes:
        workers: Parallel workers (processes, or CPUs of a local Ray instance).
        executor: 'local' or 'ray'.
        ray_address: An existing Ray cluster (ray only).
        progress: A progress bar on stderr; None: only on a terminal outside CI.
        model_dir: The relevance model's directory (model and topk filters).
        report: Write results.parquet, report.md and report.png at the end.
    """

    workers: int = 1
    executor: ExecutorKind = ExecutorKind.LOCAL
    ray_address: str | None = None
    progress: bool | None = None
    model_dir: str | None = None
    report: bool = True


def run_closed_loop(
    config: ClosedLoopConfig,
    filters: Sequence[FilterSpec],
    episodes: int,
    out: str | Path,
    options: RunOptions | None = None,
) -> pa.Table:
    """Runs (or resumes) episodes 0 .. episodes - 1 under each filter, then writes the results,
    the report and its plot from every episode in `out`.

    Returns:
        All rows in `out` (results.parquet), sorted by filter and episode.

    Raises:
        DatasetError: out holds episodes of another configuration or code, or another model.
        ConfigError: a model filter without a model.
        model.inference.ModelError: the model directory cannot be used.
        WorkerError: a worker process died (the run is resumable).
    """
    opts = options or RunOptions()
    if episodes < 1:
        raise ConfigError(f"episodes must be >= 1, got {episodes}")
    root = Path(out)
    identity = _identity(config)
    _check_directory(root, identity)
    root.mkdir(parents=True, exist_ok=True)
    if not (root / MANIFEST).exists():
        shards.write_json(root / MANIFEST, identity)
    for spec in filters:
        _check_model(root, spec, opts.model_dir)
    todo = [
        EpisodeUnit(spec.name, i)
        for spec in filters
        for i in sorted(set(range(episodes)) - done_episodes(root, spec))
    ]
    fn = functools.partial(run_unit, config, opts.model_dir)
    results = (
        local_executor(fn, todo, opts.workers)
        if ExecutorKind(opts.executor) is ExecutorKind.LOCAL
        else ray_executor(fn, todo, opts.workers, opts.ray_address)
    )
    bar = _progress_bar(len(todo), opts.progress)
    try:
        for result in results:
            spec = parse_filter(result.unit.filter)
            table = pa.Table.from_pylist([result.row], schema=EPISODE_SCHEMA)
            shards.write_parquet(episode_path(root, spec, result.unit.episode), table)
            if bar is not None:
                bar.update(1)
    finally:
        if bar is not None:
            bar.close()
        results.close()
    table = read_episodes(root)
    if opts.report:
        from counterfactual.loop_report import write_report

        shards.write_parquet(root / RESULTS, table)
        write_report(table, root)
    return table


def _progress_bar(total: int, enabled: bool | None) -> Any:
    if enabled is None:
        enabled = sys.stderr.isatty() and not os.environ.get("CI")
    if not enabled:
        return None
    from tqdm import tqdm

    return tqdm(total=total, unit="episode", desc="closed loop", file=sys.stderr)


def read_episodes(root: str | Path) -> pa.Table:
    """Every episode row in a closed-loop directory, sorted by filter and episode."""
    folder = Path(root) / EPISODE_DIR
    paths = sorted(folder.glob("*/episode-*.parquet")) if folder.is_dir() else []
    tables = [pq.read_table(p) for p in paths]
    if not tables:
        return EPISODE_SCHEMA.empty_table()
    table = pa.concat_tables(tables)
    return table.sort_by([("filter", "ascending"), ("episode", "ascending")])


_F64, _I64, _STR, _BOOL = pa.float64(), pa.int64(), pa.string(), pa.bool_()
EPISODE_SCHEMA = pa.schema(
    [
        ("filter", _STR),
        ("episode", _I64),
        ("seed", _I64),
        ("sumo_seed", _I64),
        ("density_veh_per_km2", _F64),
        ("vehicles", _I64),
        ("junction_id", _STR),
        ("ego_start_lane", _STR),
        ("ego_distance_to_junction_m", _F64),
        ("ego_start_speed", _F64),
        ("goal_distance_m", _F64),
        ("outcome", _STR),
        ("error", _STR),
        ("steps", _I64),
        ("duration_s", _F64),
        ("reached_goal", _BOOL),
        ("time_to_goal_s", _F64),
        ("distance_m", _F64),
        ("collision", _BOOL),
        ("collision_object", _STR),
        ("collision_time_s", _F64),
        ("collision_from_behind", _BOOL),
        ("min_gap_m", _F64),
        ("min_ttc_s", _F64),
        ("max_decel_mps2", _F64),
        ("max_jerk_mps3", _F64),
        ("fallbacks", _I64),
        ("plans", _I64),
        ("perceived_mean", _F64),
        ("planned_mean", _F64),
        ("perceived_total", _I64),
        ("planned_total", _I64),
        ("plan_time_mean_s", _F64),
        ("plan_time_full_mean_s", _F64),
        ("filter_time_mean_s", _F64),
        ("perceived_per_plan", pa.list_(_I64)),
        ("planned_per_plan", pa.list_(_I64)),
        ("plan_time_per_plan_s", pa.list_(_F64)),
        ("plan_time_full_per_plan_s", pa.list_(_F64)),
        ("wall_s", _F64),
    ]
)
"""One row per (filter, episode); docs/closed_loop.md describes every column."""


# ---------------------------------------------------------------------------------------------
# Command line


def tiny_run(
    out: str | Path,
    model_dir: str | None = None,
    episodes: int = 2,
    place: tuple[str, str | None] = ("town01_t", None),
) -> pa.Table:
    """A small closed-loop run for `make demo`: `episodes` episodes of 10 s under all,
    distance:30 and, with a model, model:0.1 and topk:3, at place = (map, junction id or None:
    EgoConfig.junction), the model's own (its features are centred on that junction)."""
    filters = [parse_filter(f) for f in ("all", "distance:30")]
    if model_dir is not None:
        filters += [parse_filter(f) for f in ("model:0.1", "topk:3")]
    map_name, junction = place
    config = ClosedLoopConfig(
        map=map_name,
        seed=0,
        time_limit=10.0,
        ego=EgoConfig(junction=junction, headway=CLOSED_LOOP_HEADWAY),
    )
    return run_closed_loop(
        config, filters, episodes, out, RunOptions(progress=False, model_dir=model_dir)
    )


def resolve_matching_distance(texts: Sequence[str], model_dir: str | None) -> list[str]:
    """The filters with `distance:match` replaced by distance:R, R the radius that keeps as
    many objects on average as the first model:TAU filter given (else model:0.1) on the first
    MATCH_SCENES scenes of the model's dataset (filters.matching_radius); the others as given.

    Raises:
        ConfigError: distance:match without --model, or the model's dataset is not there.
    """
    from counterfactual.filters import MATCH, MATCH_SCENES, matching_radius

    match = f"{FilterKind.DISTANCE.value}:{MATCH}"
    if match not in [t.strip() for t in texts]:
        return list(texts)
    if model_dir is None:
        raise ConfigError("distance:match needs --model (it matches the model filter)")
    from model.data import DataError, read_rows
    from model.inference import RelevanceModel

    specs = [parse_filter(t) for t in texts if t.strip() != match]
    tau = next((f.value for f in specs if f.kind is FilterKind.MODEL), 0.1)
    model = RelevanceModel.load(model_dir)
    dataset = model.metadata.get("dataset", {}).get("path")
    try:
        table, _ = read_rows(str(dataset))
    except DataError as e:
        raise ConfigError(f"distance:match: the model's dataset: {e}") from None
    from counterfactual.dataset import scenarios_from_table

    counts, distances = [], []
    for k, (_, scene) in enumerate(scenarios_from_table(table)):
        if k >= MATCH_SCENES:
            break
        predicted = np.array(list(model.predict(scene).values()))
        counts.append(int((predicted > tau).sum()))
        objects = scene.objects
        distances.append(np.hypot(objects.x - scene.ego.x, objects.y - scene.ego.y))
    radius = matching_radius(np.array(counts), distances)
    sys.stderr.write(
        f"distance:match -> distance:{radius:g} (keeps {np.mean(counts):.2f} objects per scene"
        f" as model:{tau:g} does, {len(counts)} scenes of {dataset})\n"
    )
    return [f"distance:{radius:g}" if t.strip() == match else t for t in texts]


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    from counterfactual.generate import map_argument
    from planner.cli import DefaultsHelpFormatter, fail

    parser = argparse.ArgumentParser(
        prog="python -m counterfactual.closed_loop",
        description="Drive the ego through SUMO traffic with only the objects a filter keeps.",
        formatter_class=DefaultsHelpFormatter,
    )
    parser.add_argument("--map", default="town01_t", help="map name, folder or .net.xml")
    parser.add_argument("--junction", metavar="ID", help="the junction every ego approaches")
    parser.add_argument("--episodes", type=int, required=True, help="episodes per filter")
    parser.add_argument("--seed", type=int, required=True, help="seed of the evaluation")
    parser.add_argument(
        "--filter",
        action="append",
        required=True,
        help="all | model:TAU | topk:K | distance:R | distance:match (R keeping as many"
        " objects as model:TAU on the model's dataset) | oracle:TAU (repeat for several)",
    )
    parser.add_argument("--model", help="relevance model directory (model and topk filters)")
    parser.add_argument("--out", required=True, help="results directory (created or resumed)")
    parser.add_argument("--workers", type=int, default=1, help="parallel workers (default 1)")
    parser.add_argument(
        "--executor",
        choices=[e.value for e in ExecutorKind],
        default=ExecutorKind.LOCAL.value,
        help="local: a pool of processes; ray: one Ray task per episode",
    )
    parser.add_argument("--ray-address", help="an existing Ray cluster (default: start one)")
    parser.add_argument(
        "--time-limit", type=float, default=ClosedLoopConfig.time_limit, help="[s] per episode"
    )
    parser.add_argument(
        "--replan-interval",
        type=float,
        default=ClosedLoopConfig.replan_interval,
        help="[s] between two plans, a multiple of 0.1 (default 0.1: every step)",
    )
    parser.add_argument(
        "--start-headway",
        type=float,
        default=CLOSED_LOOP_HEADWAY,
        metavar="SECONDS",
        help="the time gap the ego starts with to the cars ahead and behind in its lane "
        "(default 1.0; 0: placed as in the dataset)",
    )
    parser.add_argument(
        "--progress",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="progress bar on stderr (default: on a terminal outside CI)",
    )
    args = parser.parse_args(argv)
    if args.workers < 1:
        fail(f"--workers must be >= 1, got {args.workers}")
    if args.ray_address and args.executor != ExecutorKind.RAY.value:
        fail("--ray-address needs --executor ray")
    from model.inference import ModelError

    try:
        texts = resolve_matching_distance(args.filter, args.model)
        filters = list(dict.fromkeys(parse_filter(f) for f in texts))
        config = ClosedLoopConfig(
            map=map_argument(args.map),
            seed=args.seed,
            time_limit=args.time_limit,
            replan_interval=args.replan_interval,
            ego=EgoConfig(junction=args.junction, headway=args.start_headway),
        )
        from counterfactual.sampling import ego_junctions

        ego_junctions(load_map(config.map), config.map, config.ego)
        options = RunOptions(
            workers=args.workers,
            executor=ExecutorKind(args.executor),
            ray_address=args.ray_address,
            progress=args.progress,
            model_dir=str(Path(args.model).resolve()) if args.model else None,
        )
        # The importable module's function, not __main__'s: Ray's workers unpickle the work
        # function by its module name.
        from counterfactual import closed_loop

        table = closed_loop.run_closed_loop(config, filters, args.episodes, args.out, options)
    except (ConfigError, DatasetError, MapError, ModelError) as e:
        fail(str(e))
    except WorkerError as e:
        fail(str(e), code=1)
    outcomes: dict[str, dict[str, int]] = {}
    for name, outcome in zip(
        table.column("filter").to_pylist(), table.column("outcome").to_pylist(), strict=True
    ):
        outcomes.setdefault(name, {}).setdefault(outcome, 0)
        outcomes[name][outcome] += 1
    json.dump({"out": str(args.out), "outcomes": outcomes}, sys.stdout)
    sys.stdout.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
