"""Features of (ego, object) pairs: the paper's polar encoding and our route-relative one.

numpy (and one numba-compiled loop, box_along_path) on top of the planner's map, route and
Frenet frame; no label is ever read here.
One function per feature group; each returns a dict {feature name: (N,) array} in a fixed order
(see docs/model.md for the definitions).

- :func:`paper_features`: the paper's 12 columns, polar coordinates centred on the junction,
  angles discretised into the junction's arms (top 0, left 1, bottom 2 on the built-in map),
  headings into four 90-degree bins (45-135 deg = 0, 135-225 = 1, 225-315 = 2, 315-45 = 3).
- :func:`ego_route_features`, :func:`frenet_features`, :func:`free_plan_gap_features`,
  :func:`conflict_features`: ours, from the ego's route (Frenet path) and its free plan (the
  planner's plan of the empty scene, which does not depend on any object).

Headings are radians, 0 = +x, counter-clockwise; positions are box centres [m]; times [s].
"""

from __future__ import annotations

import functools
import hashlib
import math
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
from numba import njit

from model.config import FeatureConfig, FeatureSet
from planner import EgoState, Scenario, plan
from planner.frenet import ReferencePath
from planner.lanemap import LaneMap, load_map
from planner.scenario import interpolate_knots

PAPER_FEATURES: tuple[str, ...] = (
    "ego_distance",
    "ego_angle",
    "ego_speed",
    "ego_orientation",
    "goal_distance",
    "goal_angle",
    "obj_initial_distance",
    "obj_initial_angle",
    "obj_initial_orientation",
    "obj_initial_speed",
    "obj_final_distance",
    "obj_final_angle",
)
"""The paper's features, named as the authors' released columns."""

LABEL = "relevance"
TRAJ_DT = 0.5  # [s] step of the dataset's predicted trajectories
TRAJ_STEPS = 20  # points per predicted trajectory (10 s)
_ARM_MERGE = math.radians(45.0)  # lanes whose directions differ less belong to one arm


class FeatureError(ValueError):
    """Rows that features cannot be computed from (missing columns, wrong shapes)."""


@dataclass(frozen=True, eq=False)
class ObjectArrays:
    """N objects around one ego, as ObjectRows.for_ego takes them.

    Attributes:
        ids: (N,) object ids (object array of str).
        length: (N,) box length [m].
        width: (N,) box width [m].
        xy: (N, 2) centre now [m].
        heading: (N,) [rad].
        speed: (N,) [m/s].
        traj: (N, TRAJ_STEPS, 2) predicted centres at t = 0.5, ..., 10 s [m].
    """

    ids: np.ndarray
    length: np.ndarray
    width: np.ndarray
    xy: np.ndarray
    heading: np.ndarray
    speed: np.ndarray
    traj: np.ndarray


@dataclass(frozen=True)
class ObjectRows:
    """N (ego, object) pairs: each object with its scene's ego and junction.

    Attributes:
        map: The map all rows live on (name under maps/ or a .net.xml path).
        scenario_id: (N,) int64 scene of each row; rows of one scene share the ego columns.
        object_id: (N,) object ids (str).
        junction_id: (N,) id of the junction the features are centred on (str): the one the
            ego approaches (the dataset's sampled junction).
        junction_xy: (N, 2) its centre [m].
        ego_xy: (N, 2) ego box centre [m].
        ego_heading: (N,) [rad].
        ego_speed: (N,) [m/s].
        ego_length: (N,) [m].
        ego_width: (N,) [m].
        goal_xy: (N, 2) the ego's goal [m].
        obj_length: (N,) [m].
        obj_width: (N,) [m].
        obj_xy: (N, 2) object box centre [m].
        obj_heading: (N,) [rad].
        obj_speed: (N,) [m/s].
        traj: (N, K, 2) predicted centres [m] at t = dt, 2 dt, ..., K dt, dt = TRAJ_DT,
            K = TRAJ_STEPS (the object holds its last position once it has left).
    """

    map: str
    scenario_id: np.ndarray
    object_id: np.ndarray
    junction_id: np.ndarray
    junction_xy: np.ndarray
    ego_xy: np.ndarray
    ego_heading: np.ndarray
    ego_speed: np.ndarray
    ego_length: np.ndarray
    ego_width: np.ndarray
    goal_xy: np.ndarray
    obj_length: np.ndarray
    obj_width: np.ndarray
    obj_xy: np.ndarray
    obj_heading: np.ndarray
    obj_speed: np.ndarray
    traj: np.ndarray

    def __post_init__(self) -> None:
        n = len(self.scenario_id)
        for name in ("junction_xy", "ego_xy", "goal_xy", "obj_xy"):
            if getattr(self, name).shape != (n, 2):
                raise FeatureError(f"{name} must have shape ({n}, 2)")
        if self.traj.shape != (n, TRAJ_STEPS, 2):
            raise FeatureError(f"traj must have shape ({n}, {TRAJ_STEPS}, 2)")

    def __len__(self) -> int:
        return len(self.scenario_id)

    @functools.cached_property
    def positions(self) -> np.ndarray:
        """(N, K + 1, 2) centres [m] at t = 0, dt, ..., K dt (current position first; made once
        per rows, which are frozen)."""
        return np.concatenate([self.obj_xy[:, None, :], self.traj], axis=1)

    @classmethod
    def from_table(cls, table: pa.Table) -> ObjectRows:
        """Rows of a causal dataset (counterfactual.read_dataset), any label columns ignored.

        Raises:
            FeatureError: a column is missing, the rows mix maps or the trajectories are not
                20 points 0.5 s apart.
        """
        needed = (
            "scenario_id map junction_id junction_x junction_y ego_x ego_y ego_heading "
            "ego_speed ego_length ego_width goal_x goal_y object_id obj_length obj_width obj_x "
            "obj_y obj_heading obj_speed obj_traj_dt_s obj_traj_x obj_traj_y"
        ).split()
        missing = [c for c in needed if c not in table.column_names]
        if missing:
            raise FeatureError(f"dataset rows lack columns: {', '.join(missing)}")
        maps = pc.unique(table["map"]).to_pylist()
        if len(maps) != 1:
            raise FeatureError(f"rows must come from one map, got {maps}")
        n = table.num_rows
        dt = table["obj_traj_dt_s"].to_numpy()
        if n and not np.allclose(dt, TRAJ_DT):
            raise FeatureError(f"predicted trajectories must be {TRAJ_DT} s apart")

        def col(name: str) -> np.ndarray:
            return np.asarray(table[name].to_numpy(), dtype=float)

        def pair(a: str, b: str) -> np.ndarray:
            return np.stack([col(a), col(b)], axis=-1).reshape(n, 2)

        def points(name: str) -> np.ndarray:
            flat = pc.list_flatten(table[name]).to_numpy()
            if flat.size != n * TRAJ_STEPS:
                raise FeatureError(f"{name} must hold {TRAJ_STEPS} points per row")
            return np.asarray(flat, dtype=float).reshape(n, TRAJ_STEPS)

        traj = np.stack([points("obj_traj_x"), points("obj_traj_y")], axis=-1)
        return cls(
            map=str(maps[0]),
            scenario_id=np.asarray(table["scenario_id"].to_numpy(), dtype=np.int64),
            object_id=np.asarray(table["object_id"].to_pylist(), dtype=object),
            junction_id=np.asarray(table["junction_id"].to_pylist(), dtype=object),
            junction_xy=pair("junction_x", "junction_y"),
            ego_xy=pair("ego_x", "ego_y"),
            ego_heading=col("ego_heading"),
            ego_speed=col("ego_speed"),
            ego_length=col("ego_length"),
            ego_width=col("ego_width"),
            goal_xy=pair("goal_x", "goal_y"),
            obj_length=col("obj_length"),
            obj_width=col("obj_width"),
            obj_xy=pair("obj_x", "obj_y"),
            obj_heading=col("obj_heading"),
            obj_speed=col("obj_speed"),
            traj=traj,
        )

    @classmethod
    def from_scenario(
        cls, scenario: Scenario, scenario_id: int = 0, junction: str | None = None
    ) -> ObjectRows:
        """Rows of one planner scenario: its objects, their predictions resampled to the
        dataset's grid (t = 0.5, ..., 10 s; an object stays at its last point).

        Args:
            scenario: The scene.
            scenario_id: The rows' scenario id.
            junction: Id of the junction the features are centred on; None: the one the ego
                approaches (approached_junction).

        Raises:
            planner.route.RouteError: the ego has no route to its goal.
            FeatureError: `junction` is not a junction of the map.
        """
        lane_map = load_map(scenario.map)
        ego = scenario.ego
        junction_id, junction_xy = select_junction(lane_map, ego, junction)
        objs = scenario.objects
        n = len(objs)
        t = np.arange(1, TRAJ_STEPS + 1) * TRAJ_DT
        traj = objs.positions_at(t) if n else np.zeros((0, TRAJ_STEPS, 2))
        arrays = ObjectArrays(
            ids=np.asarray(objs.ids, dtype=object),
            length=np.asarray(objs.length, float),
            width=np.asarray(objs.width, float),
            xy=np.stack([objs.x, objs.y], axis=-1).reshape(n, 2),
            heading=np.asarray(objs.heading, float),
            speed=np.asarray(objs.speed, float),
            traj=np.asarray(traj, float).reshape(n, TRAJ_STEPS, 2),
        )
        return cls.for_ego(
            scenario.map, ego, (junction_id, junction_xy), arrays, scenario_id=scenario_id
        )

    @classmethod
    def for_ego(
        cls,
        map_name: str,
        ego: EgoState,
        junction: tuple[str, np.ndarray],
        objects: ObjectArrays,
        scenario_id: int = 0,
    ) -> ObjectRows:
        """Rows of N objects around one ego; `junction` is the (id, centre (2,) [m]) the
        features are centred on."""
        n = len(objects.xy)
        junction_id, junction_xy = junction

        def full(value: float) -> np.ndarray:
            return np.full(n, float(value))

        return cls(
            map=map_name,
            scenario_id=np.full(n, scenario_id, dtype=np.int64),
            object_id=objects.ids,
            junction_id=np.full(n, junction_id, dtype=object),
            junction_xy=np.tile(np.asarray(junction_xy, float), (n, 1)),
            ego_xy=np.tile([ego.x, ego.y], (n, 1)).astype(float),
            ego_heading=full(ego.heading),
            ego_speed=full(ego.speed),
            ego_length=full(ego.length),
            ego_width=full(ego.width),
            goal_xy=np.tile([ego.goal_x, ego.goal_y], (n, 1)).astype(float),
            obj_length=objects.length,
            obj_width=objects.width,
            obj_xy=objects.xy,
            obj_heading=objects.heading,
            obj_speed=objects.speed,
            traj=objects.traj,
        )


# ---------------------------------------------------------------------------------------------
# Junction geometry


def approached_junction(lane_map: LaneMap, ego: EgoState) -> tuple[str, np.ndarray]:
    """The first junction on the ego's route and its centre (2,) [m].

    Raises:
        planner.route.RouteError: the ego has no route.
        FeatureError: the route crosses no junction.
    """
    from planner.route import find_route

    route = find_route(lane_map, ego.xy, ego.heading, ego.goal_xy)
    for lane_id in route.lane_ids:
        lane = lane_map.lanes[lane_id]
        if lane.is_internal and lane.junction_id is not None:
            junction = lane_map.junctions.get(lane.junction_id)
            if junction is None:
                continue
            return junction.id, np.array(junction.center, dtype=float)
    raise FeatureError("the ego's route crosses no junction")


def select_junction(
    lane_map: LaneMap, ego: EgoState, junction: str | None = None
) -> tuple[str, np.ndarray]:
    """The junction features are centred on and its centre (2,) [m]: `junction` when given
    (a junction id of the map), else the one the ego approaches (approached_junction).

    Raises:
        FeatureError: `junction` is not a junction of the map, or (without one) the ego's
            route crosses no junction.
        planner.route.RouteError: without `junction`, the ego has no route.
    """
    if junction is None:
        return approached_junction(lane_map, ego)
    found = lane_map.junctions.get(junction)
    if found is None or found.type == "dead_end":
        raise FeatureError(f"{junction!r} is not a junction of map {lane_map.path.name}")
    return found.id, np.array(found.center, dtype=float)


def junction_arms(lane_map: LaneMap, junction_id: str, probe: float = 20.0) -> np.ndarray:
    """Directions of a junction's arms [rad], counter-clockwise from the one nearest +y.

    An arm is the road of the lanes that end at or start from the junction; its direction is
    that of the lanes' points `probe` metres from the junction, seen from its centre. On the
    built-in map: top (pi/2), left (pi), bottom (-pi/2), i.e. sides 0, 1, 2.

    Returns:
        (A,) arm directions in [-pi, pi).
    """
    return _junction_arms(lane_map, junction_id, float(probe))


@functools.cache
def _junction_arms(lane_map: LaneMap, junction_id: str, probe: float) -> np.ndarray:
    junction = lane_map.junctions[junction_id]
    internal = set(junction.internal_lanes)
    points = []
    for lane in lane_map.lanes.values():
        if lane.is_internal:
            continue
        if lane.id in junction.incoming_lanes:
            points.append(_point_at(lane.shape[::-1], probe))
        elif internal.intersection(lane.predecessors):
            points.append(_point_at(lane.shape, probe))
    if not points:
        raise FeatureError(f"junction {junction_id!r} has no arms")
    rel = np.asarray(points) - junction.center
    angles = np.sort(np.arctan2(rel[:, 1], rel[:, 0]))
    arms: list[list[float]] = [[angles[0]]]
    for a in angles[1:]:
        if a - arms[-1][-1] < _ARM_MERGE:
            arms[-1].append(a)
        else:
            arms.append([a])
    if len(arms) > 1 and angles[0] + 2 * math.pi - arms[-1][-1] < _ARM_MERGE:
        arms[0].extend(arms.pop())  # the cluster that wraps around -pi
    directions = np.array([_circular_mean(np.asarray(a)) for a in arms])
    start = int(np.argmin(np.abs(_wrap(directions - math.pi / 2))))
    order = [(start + k) % len(directions) for k in range(len(directions))]
    ccw = sorted(order, key=lambda k: (directions[k] - directions[start]) % (2 * math.pi))
    out = directions[ccw]
    out.setflags(write=False)
    return out


def _point_at(polyline: np.ndarray, distance: float) -> np.ndarray:
    """The point `distance` [m] along a polyline (its end if shorter)."""
    seg = np.hypot(*np.diff(polyline, axis=0).T)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    d = min(distance, float(cum[-1]))
    return np.array([np.interp(d, cum, polyline[:, 0]), np.interp(d, cum, polyline[:, 1])])


def _circular_mean(angles: np.ndarray) -> float:
    return float(np.arctan2(np.sin(angles).mean(), np.cos(angles).mean()))


def _wrap(angle: np.ndarray) -> np.ndarray:
    """Angles [rad] wrapped to [-pi, pi)."""
    return np.asarray((np.asarray(angle) + math.pi) % (2.0 * math.pi) - math.pi)


def side_index(xy: np.ndarray, centre: np.ndarray, arms: np.ndarray) -> np.ndarray:
    """The junction side of points: the index of the arm nearest in direction.

    Args:
        xy: (N, 2) points [m].
        centre: (N, 2) or (2,) junction centre [m].
        arms: (A,) arm directions [rad] (junction_arms).

    Returns:
        (N,) float side index in 0..A-1 (top 0, left 1, bottom 2 on the built-in map).
    """
    rel = np.asarray(xy, float) - centre
    angle = np.arctan2(rel[:, 1], rel[:, 0])
    diff = np.abs(_wrap(angle[:, None] - arms[None, :]))
    return np.argmin(diff, axis=1).astype(float)


def heading_bin(heading: np.ndarray) -> np.ndarray:
    """The paper's heading bins: 45-135 deg = 0, 135-225 = 1, 225-315 = 2, 315-45 = 3.

    Args:
        heading: (N,) [rad], 0 = +x, counter-clockwise.

    Returns:
        (N,) float bin index.
    """
    degrees = np.degrees(np.asarray(heading, float))
    return np.floor(((degrees - 45.0) % 360.0) / 90.0).clip(0, 3)


# ---------------------------------------------------------------------------------------------
# The paper's features


def paper_features(
    rows: ObjectRows, arms_by_junction: dict[str, np.ndarray]
) -> dict[str, np.ndarray]:
    """The paper's 12 features (PAPER_FEATURES).

    Args:
        rows: N pairs.
        arms_by_junction: Arm directions [rad] of every junction in rows.junction_id.

    Returns:
        {name: (N,) array}: distances [m] from the junction centre, sides (arm index), the
        four-bin headings, speeds [m/s]; 'final' is the last point of the predicted trajectory.
    """
    n = len(rows)
    arms = _arms_per_row(rows, arms_by_junction)
    c = rows.junction_xy
    final = rows.traj[:, -1, :] if n else np.zeros((0, 2))

    def dist(xy: np.ndarray) -> np.ndarray:
        return np.asarray(np.hypot(*(xy - c).T))

    def side(xy: np.ndarray) -> np.ndarray:
        out = np.zeros(n)
        for arm_set, index in arms:
            out[index] = side_index(xy[index], c[index], arm_set)
        return out

    return {
        "ego_distance": dist(rows.ego_xy),
        "ego_angle": side(rows.ego_xy),
        "ego_speed": rows.ego_speed.astype(float),
        "ego_orientation": heading_bin(rows.ego_heading),
        "goal_distance": dist(rows.goal_xy),
        "goal_angle": side(rows.goal_xy),
        "obj_initial_distance": dist(rows.obj_xy),
        "obj_initial_angle": side(rows.obj_xy),
        "obj_initial_orientation": heading_bin(rows.obj_heading),
        "obj_initial_speed": rows.obj_speed.astype(float),
        "obj_final_distance": dist(final),
        "obj_final_angle": side(final),
    }


def scene_paper_features(
    scenario: Scenario, junction_xy: np.ndarray, arms: np.ndarray
) -> np.ndarray:
    """The paper's features of one scene's objects, as paper_features gives them for the
    scene's rows (ObjectRows.from_scenario), in fewer steps: the per-frame call's form.

    Args:
        scenario: The scene (N objects).
        junction_xy: (2,) centre [m] of the junction the features are centred on.
        arms: Its arm directions [rad] (junction_arms).

    Returns:
        (N, 12) float64, columns PAPER_FEATURES.
    """
    ego, objs = scenario.ego, scenario.objects
    n = len(objs)
    t = np.array([TRAJ_STEPS * TRAJ_DT])  # the last point, 10 s
    dt = np.asarray(objs.traj_dt, float)
    if n and (dt == dt[0]).all():  # one step for all: positions_at's one interpolation
        final = interpolate_knots(objs.knots, float(dt[0]), t)[0][:, 0]
    else:
        final = objs.positions_at(t)[:, 0]  # (N, 2)
    points = np.empty((2 + 2 * n, 2))
    points[0] = ego.x, ego.y
    points[1] = ego.goal_x, ego.goal_y
    points[2 : 2 + n, 0] = objs.x
    points[2 : 2 + n, 1] = objs.y
    points[2 + n :] = final
    centre = np.asarray(junction_xy, float)
    dist = np.asarray(np.hypot(*(points - centre).T))
    side = side_index(points, centre, arms)
    bins = heading_bin(np.concatenate([[ego.heading], np.asarray(objs.heading, float)]))
    out = np.empty((n, len(PAPER_FEATURES)))
    out[:, :6] = (dist[0], side[0], float(ego.speed), bins[0], dist[1], side[1])
    out[:, 6] = dist[2 : 2 + n]
    out[:, 7] = side[2 : 2 + n]
    out[:, 8] = bins[1:]
    out[:, 9] = objs.speed
    out[:, 10] = dist[2 + n :]
    out[:, 11] = side[2 + n :]
    return out


def _arms_per_row(
    rows: ObjectRows, arms_by_junction: dict[str, np.ndarray]
) -> list[tuple[np.ndarray, np.ndarray]]:
    out = []
    for junction_id in np.unique(rows.junction_id.astype(str)):
        index = np.flatnonzero(rows.junction_id == junction_id)
        if junction_id not in arms_by_junction:
            raise FeatureError(f"unknown junction {junction_id!r}")
        out.append((arms_by_junction[junction_id], index))
    return out


# ---------------------------------------------------------------------------------------------
# The ego's route and free plan


@dataclass(frozen=True, eq=False)
class EgoMotion:
    """The ego's route and free plan (its plan in the empty scene) in S scenes.

    Attributes:
        paths: S reference paths (the planner's, along the route).
        s0: (S,) ego position along its path [m].
        t: (G,) time grid [s]: 0, 0.5, ..., 10 (the predicted trajectories' grid).
        s: (S, G) free-plan position along the path [m] (the plan reaches 5 s; beyond, the
            ego keeps its last planned speed).
        xy: (S, G, 2) free-plan centre positions [m].
        speed: (S, G) free-plan speed [m/s].
        junction_entry_s: (S,) path position where the route enters the scene's junction (the
            one its features are centred on) [m]; the path's end when it does not cross it.
        junction_exit_s: (S,) where it leaves that junction [m].
        turn: (S,) heading change [rad] across that junction, left positive (0 straight).
        minor: (S,) 1 when the ego's link through the junction must yield (SUMO link state
            other than 'M'), else 0.
    """

    paths: tuple[ReferencePath, ...]
    s0: np.ndarray
    t: np.ndarray
    s: np.ndarray
    xy: np.ndarray
    speed: np.ndarray
    junction_entry_s: np.ndarray
    junction_exit_s: np.ndarray
    turn: np.ndarray
    minor: np.ndarray


def motion_grid() -> np.ndarray:
    """(G,) the time grid [s] of positions: t = 0 and the predicted trajectories' points."""
    return np.arange(TRAJ_STEPS + 1) * TRAJ_DT


def ego_motion(
    map_name: str, egos: Sequence[EgoState], junctions: Sequence[str | None] | None = None
) -> EgoMotion:
    """Plans each ego in its empty scene (one planner call per scene, never per object).

    Args:
        map_name: The map.
        egos: S ego states with goals.
        junctions: S junction ids, the junction each scene's features are centred on (the
            rows' junction_id); None, or a None entry: the first junction on the route.

    Returns:
        Their routes and free plans.
    """
    if junctions is not None and len(junctions) != len(egos):
        raise FeatureError(f"need one junction per ego, got {len(junctions)} for {len(egos)}")
    lane_map = load_map(map_name)
    grid = motion_grid()
    count = len(egos)
    s = np.zeros((count, grid.size))
    xy = np.zeros((count, grid.size, 2))
    speed = np.zeros((count, grid.size))
    s0 = np.zeros(count)
    entry, exit_, turn, minor = (np.zeros(count) for _ in range(4))
    paths = []
    for k, ego in enumerate(egos):
        result = plan(Scenario(map=map_name, ego=ego))
        path = result.path
        tr = result.trajectory
        start, _ = path.to_frenet(ego.xy)
        s0[k] = float(start)
        planned_t = np.concatenate([[0.0], tr.t])
        planned_s = np.concatenate([[s0[k]], tr.s])
        planned_v = np.concatenate([[ego.speed], tr.speed])
        inside = grid <= planned_t[-1] + 1e-9
        s[k, inside] = np.interp(grid[inside], planned_t, planned_s)
        speed[k, inside] = np.interp(grid[inside], planned_t, planned_v)
        s[k, ~inside] = planned_s[-1] + planned_v[-1] * (grid[~inside] - planned_t[-1])
        speed[k, ~inside] = planned_v[-1]
        x, y, _ = path.to_cartesian(s[k])
        xy[k] = np.stack([x, y], axis=-1)
        junction = junctions[k] if junctions is not None else None
        entry[k], exit_[k], turn[k], minor[k] = _junction_crossing(lane_map, path, junction)
        paths.append(path)
    return EgoMotion(
        paths=tuple(paths),
        s0=s0,
        t=grid,
        s=s,
        xy=xy,
        speed=speed,
        junction_entry_s=entry,
        junction_exit_s=exit_,
        turn=turn,
        minor=minor,
    )


def _junction_crossing(
    lane_map: LaneMap, path: ReferencePath, junction_id: str | None = None
) -> tuple[float, float, float, float]:
    """(entry s [m], exit s [m], heading change [rad], minor 0/1) of the path's crossing of
    junction_id (None: its first junction); a path that does not cross it enters it at its
    end."""
    lanes = [lane_map.lanes[lid] for lid in path.lane_ids]
    internal = [
        i
        for i, lane in enumerate(lanes)
        if lane.is_internal and junction_id in (None, lane.junction_id)
    ]
    if not internal:
        end = float(path.s[-1])
        return end, end, 0.0, 0.0
    first = internal[0]
    last = first
    while last + 1 < len(lanes) and lanes[last + 1].is_internal:
        last += 1
    entry = float(path.lane_start_s[first])
    exit_ = float(path.lane_start_s[last + 1]) if last + 1 < len(lanes) else float(path.s[-1])
    h_in = float(path.sample(entry - 1.0, "heading"))
    h_out = float(path.sample(exit_ + 1.0, "heading"))
    states = {lanes[i].link_state for i in range(first, last + 1)}
    minor = 0.0 if states <= {"M"} else 1.0
    return entry, exit_, float(_wrap(np.asarray(h_out - h_in))), minor


def scene_index(rows: ObjectRows) -> tuple[np.ndarray, np.ndarray]:
    """(first row of each scene (S,), scene of each row (N,)): scenes are scenario ids."""
    _, first, inverse = np.unique(rows.scenario_id, return_index=True, return_inverse=True)
    return first, inverse.reshape(-1)


def egos_of(rows: ObjectRows, first: np.ndarray) -> list[EgoState]:
    """The ego state of each scene, from the scene's first row."""
    return [
        EgoState(
            x=float(rows.ego_xy[i, 0]),
            y=float(rows.ego_xy[i, 1]),
            heading=float(rows.ego_heading[i]),
            speed=float(rows.ego_speed[i]),
            goal_x=float(rows.goal_xy[i, 0]),
            goal_y=float(rows.goal_xy[i, 1]),
            length=float(rows.ego_length[i]),
            width=float(rows.ego_width[i]),
        )
        for i in first
    ]


# ---------------------------------------------------------------------------------------------
# Our features


@dataclass(frozen=True)
class ObjectFrenet:
    """The objects' predicted positions in their ego's Frenet frame, on the motion grid.

    Attributes:
        s: (N, G) position along the ego's path [m].
        d: (N, G) lateral offset [m], left positive.
        rel_heading: (N,) object heading minus the path heading at its projection now, in
            [-pi, pi) [rad].
        lat_gap: (N, G) lateral clearance between the object's box and the ego's box
            centred on the path [m] (negative: they overlap sideways).
        half_long: (N, G) the object's half extent along the path [m].
    """

    s: np.ndarray
    d: np.ndarray
    rel_heading: np.ndarray
    lat_gap: np.ndarray
    half_long: np.ndarray


# Projections of the same points onto the same path, most recent last: a heatmap for a new ego
# pose on the same route projects the same hypothetical objects onto the same path again. An
# entry keeps its points and is used only when they equal the query's exactly (the key, from a
# strided sample of the points, only narrows the search), so the cache cannot change a result.
_PROJECTIONS: OrderedDict[tuple[int, tuple[int, ...], bytes], tuple[Any, ...]] = OrderedDict()
_PROJECTION_CACHE_SIZE = 8
_PROJECTION_CACHE_MIN_POINTS = 5000  # smaller batches are projected again (cheaper than a look-up)
_PROJECTION_KEY_STRIDE = 61  # every 61st coordinate goes into the key


def _project_cached(path: Any, points: np.ndarray) -> tuple[np.ndarray, ...]:
    """(s, d, cos and sin of the path heading at s) of points (..., 2) on path, memoised for
    large batches."""
    if points.size < 2 * _PROJECTION_CACHE_MIN_POINTS:
        return _project(path, points)
    points = np.ascontiguousarray(points, dtype=np.float64)
    sample = points.reshape(-1)[::_PROJECTION_KEY_STRIDE].tobytes()
    key = (id(path), points.shape, hashlib.blake2b(sample, digest_size=16).digest())
    hit = _PROJECTIONS.get(key)
    if hit is not None and hit[0] is path and np.array_equal(hit[1], points):
        _PROJECTIONS.move_to_end(key)
        return hit[2:]
    out = _project(path, points)
    for shared in out:  # returned again on a hit: nobody may change them
        shared.setflags(write=False)
    # The path is kept, so its id stays unique while the entry lives.
    _PROJECTIONS[key] = (path, points.copy(), *out)
    while len(_PROJECTIONS) > _PROJECTION_CACHE_SIZE:
        _PROJECTIONS.popitem(last=False)
    return out


def _project(path: Any, points: np.ndarray) -> tuple[np.ndarray, ...]:
    s, d = path.to_frenet(points)
    heading = path.sample(s, "heading")
    return s, d, np.cos(heading), np.sin(heading)


def object_frenet(rows: ObjectRows, motion: EgoMotion, scene: np.ndarray) -> ObjectFrenet:
    """Projects every object's positions (t = 0, 0.5, ..., 10 s) onto its ego's path.

    Rows whose scenes share a path (same route) are projected in one vectorised call.
    """
    positions = rows.positions  # (N, G, 2)
    path_of_scene = np.array([id(p) for p in motion.paths], dtype=np.int64)
    by_id = {id(p): p for p in motion.paths}
    row_path = path_of_scene[scene]
    keys = np.unique(row_path)
    if len(keys) == 1:  # one path for every row (one scene): no gather and scatter
        s, d, tangent_x, tangent_y = _project_cached(by_id[int(keys[0])], positions)
    else:
        n, g = positions.shape[:2]
        s, d, tangent_x, tangent_y = (np.zeros((n, g)) for _ in range(4))
        for key in keys:
            index = np.flatnonzero(row_path == key)
            s[index], d[index], tangent_x[index], tangent_y[index] = _project_cached(
                by_id[int(key)], positions[index]
            )
    heading = np.asarray(rows.obj_heading, dtype=np.float64)
    lat_gap, half_long = box_along_path(
        positions,
        np.cos(heading),
        np.sin(heading),
        tangent_x,
        tangent_y,
        d,
        np.stack([rows.obj_length, rows.obj_width, rows.ego_width], axis=1).astype(np.float64),
    )
    rel = _wrap(heading - np.arctan2(tangent_y[:, 0], tangent_x[:, 0]))
    return ObjectFrenet(s=s, d=d, rel_heading=rel, lat_gap=lat_gap, half_long=half_long)


MOTION_MIN_STEP = 0.05  # [m] a grid step shorter than this keeps the last known heading


@njit(cache=True, error_model="numpy")
def box_along_path(
    positions: np.ndarray,
    heading_x: np.ndarray,
    heading_y: np.ndarray,
    tangent_x: np.ndarray,
    tangent_y: np.ndarray,
    d: np.ndarray,
    sizes: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Each object's box against the ego's path at every grid time, in one pass (compiled by
    numba: a fifth of the time of the same numpy expressions on 1,100 objects).

    The object's direction u at grid point k >= 1 is that of the step arriving there when it
    is longer than MOTION_MIN_STEP, else the last known one (at k = 0, its own heading). With
    the path's unit tangent t at the point's projection, |cos rel| = |u . t| and
    |sin rel| = |u x t| (rel: the object's heading relative to the path); the box's half
    extents across and along the path are h_lat = (|sin rel| L + |cos rel| W) / 2 and
    h_long = (|cos rel| L + |sin rel| W) / 2, and the lateral clearance to the ego's box
    centred on the path is |d| - h_lat - W_ego / 2.

    Args:
        positions: (N, G, 2) centres [m].
        heading_x, heading_y: (N,) cos and sin of the heading at t = 0.
        tangent_x, tangent_y: (N, G) the path's unit tangent at each projection.
        d: (N, G) lateral offsets [m].
        sizes: (N, 3) the object's length L, width W and the ego's width W_ego [m].

    Returns:
        lat_gap (N, G) [m], half_long (N, G) [m].
    """
    n, g = d.shape
    lat_gap = np.empty((n, g))
    half_long = np.empty((n, g))
    for i in range(n):
        ux, uy = heading_x[i], heading_y[i]
        length, width, half_ego = sizes[i, 0], sizes[i, 1], 0.5 * sizes[i, 2]
        for k in range(g):
            if k > 0:
                dx = positions[i, k, 0] - positions[i, k - 1, 0]
                dy = positions[i, k, 1] - positions[i, k - 1, 1]
                step = math.hypot(dx, dy)
                if step > MOTION_MIN_STEP:
                    ux, uy = dx / step, dy / step
            c = abs(ux * tangent_x[i, k] + uy * tangent_y[i, k])
            sn = abs(ux * tangent_y[i, k] - uy * tangent_x[i, k])
            lat_gap[i, k] = abs(d[i, k]) - 0.5 * (sn * length + c * width) - half_ego
            half_long[i, k] = 0.5 * (c * length + sn * width)
    return lat_gap, half_long


def _horizon_index(cfg: FeatureConfig) -> list[tuple[str, int]]:
    out = []
    for h in cfg.horizons:
        k = round(h / TRAJ_DT)
        if not (0 <= k <= TRAJ_STEPS and abs(k * TRAJ_DT - h) < 1e-9):
            raise FeatureError(f"horizon {h} s is not on the trajectories' 0.5 s grid")
        out.append((f"{h:g}s", k))
    return out


def ego_route_features(
    rows: ObjectRows, motion: EgoMotion, scene: np.ndarray, cfg: FeatureConfig
) -> dict[str, np.ndarray]:
    """The ego's route movement and free plan (the same for all objects of a scene).

    Returns:
        ego_to_junction_m: path distance from the ego to the junction entry [m] (< 0 inside);
        ego_through_junction_m: to the junction exit [m];
        ego_turn_rad: heading change across the junction, left positive;
        ego_link_minor: 1 when its link yields;
        ego_free_travel_5s_m, ego_free_speed_5s: free-plan distance [m] and speed [m/s] at 5 s;
        ego_time_to_junction_s: free-plan time to the junction entry [s] (never_time if later
        than 10 s).
    """
    s0 = motion.s0[scene]
    k5 = round(5.0 / TRAJ_DT)
    entry_time = _time_to_reach(motion.s, motion.t, motion.junction_entry_s, cfg.never_time)
    return {
        "ego_to_junction_m": motion.junction_entry_s[scene] - s0,
        "ego_through_junction_m": motion.junction_exit_s[scene] - s0,
        "ego_turn_rad": motion.turn[scene],
        "ego_link_minor": motion.minor[scene],
        "ego_free_travel_5s_m": motion.s[scene, k5] - s0,
        "ego_free_speed_5s": motion.speed[scene, k5],
        "ego_time_to_junction_s": entry_time[scene],
    }


def frenet_features(
    rows: ObjectRows, frenet: ObjectFrenet, motion: EgoMotion, scene: np.ndarray, cfg: FeatureConfig
) -> dict[str, np.ndarray]:
    """The object along the ego's path at the horizons.

    Returns:
        obj_s_{t}: position along the path relative to the ego now [m];
        obj_lat_gap_{t}: lateral clearance to the ego's box on the path [m];
        obj_rel_heading_cos, obj_rel_heading_sin: heading relative to the path now;
        obj_speed_along: speed along the path now [m/s] (negative: oncoming).
    """
    s0 = motion.s0[scene][:, None]
    out: dict[str, np.ndarray] = {}
    for name, k in _horizon_index(cfg):
        out[f"obj_s_{name}"] = frenet.s[:, k] - s0[:, 0]
    for name, k in _horizon_index(cfg):
        out[f"obj_lat_gap_{name}"] = frenet.lat_gap[:, k]
    rel = frenet.rel_heading
    out["obj_rel_heading_cos"] = np.cos(rel)
    out["obj_rel_heading_sin"] = np.sin(rel)
    out["obj_speed_along"] = rows.obj_speed * np.cos(rel)
    return out


# The columns following_ego reads (the extended set has them; the paper's does not).
FOLLOWING_COLUMNS = ("obj_s_0s", "obj_lat_gap_0s")


def following_ego(features: np.ndarray, names: Sequence[str]) -> np.ndarray | None:
    """(N,) whether each object of an (N, F) feature matrix (columns `names`) follows the
    ego: now, its centre at or behind the ego's along the ego's path (obj_s_0s <= 0) and its
    box across the ego's (obj_lat_gap_0s < 0). Its front is then behind the ego's rear (else
    the two boxes overlap now), so the planner ignores it (planner.rules.corridor
    .following_traffic, `obstacles.behind_tolerance` 0 m: traffic behind the ego) and its
    add-one label is exactly 0 (7,850 such rows of the 178,363 of `make closed-loop`'s
    dataset, every label 0). None for a feature set without those columns."""
    if not all(name in names for name in FOLLOWING_COLUMNS):
        return None
    along = features[:, list(names).index("obj_s_0s")]
    lateral = features[:, list(names).index("obj_lat_gap_0s")]
    return np.asarray((along <= 0.0) & (lateral < 0.0))


def scene_rows(array: np.ndarray, scene: np.ndarray) -> np.ndarray:
    """array[scene]: each row's scene's entry of a per-scene array (S, ...); where every row is
    of one scene (a heatmap's hypothetical objects) its one entry (1, ...), which broadcasts
    like the (N, ...) copy without making it."""
    if scene.size and (scene == scene[0]).all():
        return array[scene[:1]]
    return array[scene]


def free_plan_gap_features(
    rows: ObjectRows, frenet: ObjectFrenet, motion: EgoMotion, scene: np.ndarray, cfg: FeatureConfig
) -> dict[str, np.ndarray]:
    """The object against where the ego would be without it, at matched times.

    Returns:
        obj_gap_{t}: bumper-to-bumper gap along the path between the object and the ego's
            free-plan position at time t [m] (negative: the object is behind the ego);
        obj_min_distance_m: smallest centre distance to the free plan over 0-5 s [m];
        obj_min_distance_time_s: when [s].
    """
    ego_s = scene_rows(motion.s, scene)  # (N, G), or (1, G) for one scene
    reach = 0.5 * rows.ego_length[:, None] + frenet.half_long
    gap = frenet.s - ego_s - reach
    out: dict[str, np.ndarray] = {}
    for name, k in _horizon_index(cfg):
        out[f"obj_gap_{name}"] = gap[:, k]
    k5 = round(5.0 / TRAJ_DT) + 1
    delta = rows.positions[:, :k5] - scene_rows(motion.xy, scene)[:, :k5]
    dist = np.hypot(delta[..., 0], delta[..., 1])
    at = np.argmin(dist, axis=1)
    out["obj_min_distance_m"] = dist[np.arange(len(rows)), at]
    out["obj_min_distance_time_s"] = motion.t[at]
    return out


def conflict_features(
    rows: ObjectRows, frenet: ObjectFrenet, motion: EgoMotion, scene: np.ndarray, cfg: FeatureConfig
) -> dict[str, np.ndarray]:
    """The object's predicted presence in the ego's corridor ahead, and its timing.

    The corridor is the ego's path widened by its half width plus cfg.lateral_margin; an object
    is in it at time t when its box's lateral clearance is below the margin and its centre is
    ahead of the ego's current centre. On the 10,000-scenario dataset this scored better than
    measuring against the free-plan position (RMSE 0.178 m against 0.199 m) or both (0.185 m).

    Returns:
        conflict_enter_s, conflict_leave_s: first and last time in the corridor [s]
            (never_time when never);
        conflict_at_m: path position where it first is in it, relative to the ego [m]
            (far_distance when never);
        conflict_ego_arrival_s: when the ego's free plan reaches that point [s] (front bumper
            at the object's rear; never_time when not within 10 s);
        conflict_time_gap_s: enter time minus ego arrival [s] (> 0: the ego is there first);
        conflict_leave_gap_s: leave time minus ego arrival [s];
        conflict_min_gap_m: the smallest bumper gap to the free-plan ego while in the corridor
            [m] (far_distance when never);
        conflict_share: share of the grid times in the corridor.
    """
    n = len(rows)
    s0 = motion.s0[scene][:, None]
    inside = (frenet.lat_gap < cfg.lateral_margin) & (frenet.s > s0)
    ever = inside.any(axis=1)
    g = inside.shape[1]
    first = np.argmax(inside, axis=1)
    last = g - 1 - np.argmax(inside[:, ::-1], axis=1)
    t = motion.t
    enter = np.where(ever, t[first], cfg.never_time)
    leave = np.where(ever, t[last], cfg.never_time)
    at_s = frenet.s[np.arange(n), first]
    at = np.where(ever, at_s - s0[:, 0], cfg.far_distance)
    target = at_s - 0.5 * rows.ego_length - frenet.half_long[np.arange(n), first]
    ego_s = scene_rows(motion.s, scene)
    arrival = _time_to_reach(ego_s, t, target, cfg.never_time)
    arrival = np.where(ever, arrival, cfg.never_time)
    gap = frenet.s - ego_s - 0.5 * rows.ego_length[:, None] - frenet.half_long
    min_gap = np.where(inside, gap, np.inf).min(axis=1)
    return {
        "conflict_enter_s": enter,
        "conflict_leave_s": leave,
        "conflict_at_m": at,
        "conflict_ego_arrival_s": arrival,
        "conflict_time_gap_s": np.where(ever, enter - arrival, cfg.never_time),
        "conflict_leave_gap_s": np.where(ever, leave - arrival, cfg.never_time),
        "conflict_min_gap_m": np.where(ever, min_gap, cfg.far_distance),
        "conflict_share": inside.mean(axis=1),
    }


def _time_to_reach(s: np.ndarray, t: np.ndarray, target: np.ndarray, never: float) -> np.ndarray:
    """First time [s] each (non-decreasing) s-curve reaches its target, linear in between.

    Args:
        s: (M, G) positions on the grid t (G,), or (1, G): one curve for every target.
        t: (G,) times [s].
        target: (M,) positions to reach [m].
        never: Returned when a curve stays short of its target.

    Returns:
        (M,) times [s]; 0 for targets already behind.
    """
    s = np.broadcast_to(s, (len(target), s.shape[1]))
    below = s < target[:, None]
    count = below.sum(axis=1)  # grid points before reaching (s non-decreasing)
    m = len(target)
    out = np.full(m, never)
    out[count == 0] = 0.0
    mid = (count > 0) & (count < s.shape[1])
    rows = np.flatnonzero(mid)
    k = count[rows]
    s_a, s_b = s[rows, k - 1], s[rows, k]
    frac = np.clip((target[rows] - s_a) / np.maximum(s_b - s_a, 1e-9), 0.0, 1.0)
    out[rows] = t[k - 1] + frac * (t[k] - t[k - 1])
    return out


# ---------------------------------------------------------------------------------------------
# The feature matrix


def feature_names(
    feature_set: FeatureSet | str, cfg: FeatureConfig | None = None
) -> tuple[str, ...]:
    """The column names of a feature set, in matrix order."""
    cfg = cfg or FeatureConfig()
    if FeatureSet(feature_set) is FeatureSet.PAPER:
        return PAPER_FEATURES
    horizons = [name for name, _ in _horizon_index(cfg)]
    ours = [
        "ego_to_junction_m",
        "ego_through_junction_m",
        "ego_turn_rad",
        "ego_link_minor",
        "ego_free_travel_5s_m",
        "ego_free_speed_5s",
        "ego_time_to_junction_s",
        *(f"obj_s_{h}" for h in horizons),
        *(f"obj_lat_gap_{h}" for h in horizons),
        "obj_rel_heading_cos",
        "obj_rel_heading_sin",
        "obj_speed_along",
        *(f"obj_gap_{h}" for h in horizons),
        "obj_min_distance_m",
        "obj_min_distance_time_s",
        "conflict_enter_s",
        "conflict_leave_s",
        "conflict_at_m",
        "conflict_ego_arrival_s",
        "conflict_time_gap_s",
        "conflict_leave_gap_s",
        "conflict_min_gap_m",
        "conflict_share",
    ]
    return PAPER_FEATURES + tuple(ours)


def compute_features(
    rows: ObjectRows,
    feature_set: FeatureSet | str,
    cfg: FeatureConfig | None = None,
    motion: EgoMotion | None = None,
) -> np.ndarray:
    """The feature matrix of N pairs.

    Args:
        rows: The pairs.
        feature_set: paper or extended.
        cfg: Feature extraction settings.
        motion: The scenes' ego motion (ego_motion, scenes in ascending scenario id), when
            already computed; planned here otherwise (extended set only).

    Returns:
        (N, F) float64 matrix, columns as feature_names(feature_set, cfg).
    """
    cfg = cfg or FeatureConfig()
    kind = FeatureSet(feature_set)
    lane_map = load_map(rows.map)
    arms = {
        str(j): junction_arms(lane_map, str(j), cfg.arm_probe_distance)
        for j in np.unique(rows.junction_id.astype(str))
    }
    columns = paper_features(rows, arms)
    if kind is FeatureSet.EXTENDED and len(rows):
        columns |= route_features(rows, cfg, motion)
    names = feature_names(kind, cfg)
    if not len(rows):
        return np.zeros((0, len(names)))
    return feature_matrix(columns, names)


def route_features(
    rows: ObjectRows, cfg: FeatureConfig, motion: EgoMotion | None = None
) -> dict[str, np.ndarray]:
    """Our columns (the extended set less the paper's) of N >= 1 pairs, by name; `motion` as
    in compute_features."""
    first, scene = scene_index(rows)
    if motion is None:
        junctions = [str(rows.junction_id[i]) for i in first]
        motion = ego_motion(rows.map, egos_of(rows, first), junctions)
    frenet = object_frenet(rows, motion, scene)
    columns = ego_route_features(rows, motion, scene, cfg)
    columns |= frenet_features(rows, frenet, motion, scene, cfg)
    columns |= free_plan_gap_features(rows, frenet, motion, scene, cfg)
    columns |= conflict_features(rows, frenet, motion, scene, cfg)
    return columns


def feature_matrix(
    columns: dict[str, np.ndarray], names: Sequence[str], first: np.ndarray | None = None
) -> np.ndarray:
    """(N, F) float64 matrix of the named columns in order; `first`, when given, an (N, K)
    matrix of the first K columns already computed (columns then holds the others)."""
    k = 0 if first is None else first.shape[1]
    n = len(first) if first is not None else len(columns[names[0]])
    out = np.empty((n, len(names)))
    if first is not None:
        out[:, :k] = first
    for j, name in enumerate(names[k:], start=k):
        out[:, j] = columns[name]
    return out
