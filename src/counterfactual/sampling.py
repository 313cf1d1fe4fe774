"""The ego and its objects in a traffic snapshot (pure numpy; the randomness is an argument).

The ego is sampled as the paper and its released data do:

- a junction of the map: EgoConfig.junction when given (e.g. the paper's T on CARLA's Town01),
  else uniform among those that are not dead ends; then one of its incoming lanes (uniform);
  positions on that lane are drawn again while they overlap traffic
  (EgoConfig.attempts_per_lane times) before another lane is drawn, so that lanes with queues
  keep their share;
- a driving distance d to the junction centre, uniform in EgoConfig.distance_range (15-50 m):
  the rest of the lane to its stop line plus the stop line's distance from the junction centre;
  on lanes shorter than that the ego is placed on a random predecessor;
- the lane's centre line and direction there, a speed uniform in [0, the lane's speed limit];
- a goal at a driving distance uniform in EgoConfig.goal_distance_range (200-250 m) along a
  random route (each next lane uniform among the successors). A route that ends at a dead end
  first places the goal at the end of its last lane, i.e. on the exit arm; on the built-in
  map every exit arm is long enough. The planner's own route to that goal must be at least the
  range's lower end, else the goal is drawn again;
- drawn again when its box would overlap a vehicle's (EgoConfig.clearance): the ego is not a
  SUMO vehicle and traffic does not see it, but it does not sit on a car; with
  EgoConfig.headway (the closed loop's), also when a vehicle in its lane is closer than that
  time gap at the speed of the one behind (headway_short).

Its objects are the vehicles within EgoConfig.object_range (D_max = 300 m) of road distance
(counterfactual.network) of the ego.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from counterfactual.config import ConfigError, EgoConfig
from counterfactual.network import (
    LanePoint,
    RoadGraph,
    drivable,
    lane_point,
    next_normal_lanes,
    previous_normal_lanes,
)
from counterfactual.snapshot import Snapshot
from planner.lanemap import LaneMap
from planner.route import RouteError, find_route
from planner.scenario import EgoState, ObjectTracks, Scenario

# A goal at a dead end keeps this far from the lane's end [m].
_DEAD_END_MARGIN = 1.0


class SamplingError(RuntimeError):
    """No valid ego could be placed in a snapshot."""


@dataclass(frozen=True)
class EgoSample:
    """A sampled ego, its goal and the map context.

    Attributes:
        junction_id: The junction the ego approaches.
        junction_xy: (2,) its centre [m].
        start: The ego's point on its lane (centre position and heading).
        speed: [m/s].
        distance_to_junction: Driving distance from the ego's centre to the junction centre [m].
        goal: The goal's point on its lane.
        goal_distance: The planner's route length from the ego to the goal [m].
        route: The planner's route, lane ids (internal lanes included).
        length: Ego box length [m].
        width: Ego box width [m].
    """

    junction_id: str
    junction_xy: np.ndarray
    start: LanePoint
    speed: float
    distance_to_junction: float
    goal: LanePoint
    goal_distance: float
    route: tuple[str, ...]
    length: float
    width: float

    def state(self) -> EgoState:
        """The planner's ego state."""
        return EgoState(
            x=self.start.x,
            y=self.start.y,
            heading=self.start.heading,
            speed=self.speed,
            goal_x=self.goal.x,
            goal_y=self.goal.y,
            length=self.length,
            width=self.width,
        )


def approach_junctions(lane_map: LaneMap) -> list[str]:
    """Junctions an ego can approach: not dead ends, with a drivable incoming normal lane."""
    return [
        j.id
        for j in lane_map.junctions.values()
        if j.type != "dead_end" and approach_lanes(lane_map, j.id)
    ]


def approach_lanes(lane_map: LaneMap, junction_id: str) -> list[str]:
    """The junction's incoming normal lanes that passenger cars may use and that lead on."""
    junction = lane_map.junctions[junction_id]
    return [
        lid
        for lid in junction.incoming_lanes
        if lid in lane_map.lanes
        and drivable(lane_map.lanes[lid])
        and next_normal_lanes(lane_map, lid)
    ]


def ego_junctions(lane_map: LaneMap, map_name: str, config: EgoConfig) -> list[str]:
    """The junctions egos are sampled at: [config.junction] when given, else every junction
    an ego can approach (approach_junctions).

    Raises:
        ConfigError: config.junction is not a junction of the map, or has no drivable
            incoming lane that leads on (a dead end, say).
    """
    if config.junction is None:
        return approach_junctions(lane_map)
    if config.junction not in lane_map.junctions:
        raise ConfigError(
            f"ego.junction {config.junction!r} is not a junction of map {map_name} "
            f"(junctions egos can approach: {', '.join(approach_junctions(lane_map)) or 'none'})"
        )
    junction = lane_map.junctions[config.junction]
    if junction.type == "dead_end" or not approach_lanes(lane_map, junction.id):
        raise ConfigError(
            f"ego.junction {junction.id!r} of map {map_name} has no drivable approach "
            f"(a {junction.type} junction without an incoming car lane that leads on)"
        )
    return [junction.id]


def stop_line_offset(lane_map: LaneMap, lane_id: str, junction_id: str) -> float:
    """Distance [m] from the end of an incoming lane to the junction centre."""
    end = lane_map.lanes[lane_id].shape[-1]
    return float(np.hypot(*(end - lane_map.junctions[junction_id].center)))


def place_before_junction(
    lane_map: LaneMap, lane_id: str, junction_id: str, distance: float, rng: np.random.Generator
) -> LanePoint | None:
    """The point at a driving distance [m] before the centre of the junction that lane_id
    enters, walking back over random predecessors when the lane is too short; None when the
    distance is shorter than the stop line's offset or the network ends first."""
    remaining = distance - stop_line_offset(lane_map, lane_id, junction_id)
    if remaining < 0.0:
        return None
    lane = lane_map.lanes[lane_id]
    while remaining > lane.length:
        before = previous_normal_lanes(lane_map, lane.id)
        if not before:
            return None
        prev, gap = before[int(rng.integers(len(before)))]
        remaining -= lane.length + gap
        lane = lane_map.lanes[prev]
    return lane_point(lane, lane.length - remaining)


def place_goal(
    lane_map: LaneMap, start: LanePoint, distance: float, rng: np.random.Generator
) -> LanePoint:
    """The point a driving distance [m] ahead of `start` along a random route (next lanes
    uniform among the successors); at a dead end, the end of the last lane."""
    lane = lane_map.lanes[start.lane_id]
    s = start.s
    remaining = distance
    while remaining > lane.length - s:
        nexts = next_normal_lanes(lane_map, lane.id)
        if not nexts:
            return lane_point(lane, max(lane.length - _DEAD_END_MARGIN, s))
        nxt, gap = nexts[int(rng.integers(len(nexts)))]
        remaining -= lane.length - s + gap
        lane, s = lane_map.lanes[nxt], 0.0
        remaining = max(remaining, 0.0)
    return lane_point(lane, s + remaining)


def within_clearance(
    box: tuple[float, float, float, float, float],
    x: np.ndarray,
    y: np.ndarray,
    length: np.ndarray | float,
    width: np.ndarray | float,
    clearance: np.ndarray | float,
) -> np.ndarray:
    """(M,) whether boxes centred at (x, y) (M,) [m] come within `clearance` [m] (lengthwise;
    one for all, or (M,) one each) of the ego's box = (x, y, heading, length, width) [m, rad],
    all boxes taken as aligned with the ego (good enough on lanes)."""
    bx, by, heading, b_length, b_width = box
    c, s = math.cos(heading), math.sin(heading)
    dx, dy = x - bx, y - by
    near = np.abs(dx * c + dy * s) < 0.5 * (b_length + length) + clearance
    side = np.abs(-dx * s + dy * c) < 0.5 * (b_width + width)
    return np.asarray(near & side)


def overlaps(
    point: LanePoint, length: float, width: float, snapshot: Snapshot, clearance: float
) -> bool:
    """Whether a box at `point` comes within `clearance` [m] (lengthwise) of a vehicle's box
    (within_clearance)."""
    if not len(snapshot):
        return False
    box = (point.x, point.y, point.heading, length, width)
    hits = within_clearance(box, snapshot.x, snapshot.y, snapshot.length, snapshot.width, clearance)
    return bool(np.any(hits))


def headway_short(
    point: LanePoint,
    speed: float,
    size: tuple[float, float],
    snapshot: Snapshot,
    gap: tuple[float, float],
) -> bool:
    """Whether a vehicle in the lane of an ego at `point` with `speed` [m/s] and size (length,
    width) [m] is closer, box to box lengthwise, than clearance + headway * the speed of the
    one behind, gap = (clearance [m], headway [s]): the ego's speed to a car ahead, the car's
    to one behind (boxes taken as aligned with the ego, as within_clearance does)."""
    if not len(snapshot):
        return False
    clearance, headway = gap
    ahead = (snapshot.x - point.x) * math.cos(point.heading) + (snapshot.y - point.y) * math.sin(
        point.heading
    ) > 0.0
    follower_speed = np.where(ahead, speed, snapshot.speed)
    box = (point.x, point.y, point.heading, *size)
    hits = within_clearance(
        box,
        snapshot.x,
        snapshot.y,
        snapshot.length,
        snapshot.width,
        clearance + headway * follower_speed,
    )
    return bool(np.any(hits))


def sample_ego(
    lane_map: LaneMap,
    map_name: str,
    snapshot: Snapshot,
    config: EgoConfig,
    rng: np.random.Generator,
) -> EgoSample:
    """Draws the ego, its speed and its goal (module docstring).

    Args:
        lane_map: The map.
        map_name: Its name (for the planner's routing).
        snapshot: The traffic the ego must not overlap.
        config: Ranges and sizes.
        rng: The only source of randomness.

    Raises:
        SamplingError: after config.max_attempts failed draws.
        ConfigError: config.junction is not a junction an ego can approach (ego_junctions).
    """
    junctions = ego_junctions(lane_map, map_name, config)
    if not junctions:
        raise SamplingError(f"map {map_name} has no junction with a drivable incoming lane")
    junction_id, lane_id = "", ""
    for attempt in range(config.max_attempts):
        if attempt % config.attempts_per_lane == 0:
            # A new lane only when the last one had no room (see EgoConfig.attempts_per_lane).
            junction_id = junctions[int(rng.integers(len(junctions)))]
            lanes = approach_lanes(lane_map, junction_id)
            lane_id = lanes[int(rng.integers(len(lanes)))]
        distance = float(rng.uniform(*config.distance_range))
        start = place_before_junction(lane_map, lane_id, junction_id, distance, rng)
        speed_fraction = float(rng.uniform(0.0, 1.0))
        goal_distance = float(rng.uniform(*config.goal_distance_range))
        if start is None or overlaps(
            start, config.length, config.width, snapshot, config.clearance
        ):
            continue
        speed = speed_fraction * lane_map.lanes[start.lane_id].speed_limit
        if config.headway > 0.0 and headway_short(
            start,
            speed,
            (config.length, config.width),
            snapshot,
            gap=(config.clearance, config.headway),
        ):
            continue
        goal = place_goal(lane_map, start, goal_distance, rng)
        try:
            route = find_route(
                lane_map,
                np.array([start.x, start.y]),
                start.heading,
                np.array([goal.x, goal.y]),
            )
        except RouteError:
            continue
        if route.length < config.goal_distance_range[0] - 1.0e-6:
            continue
        return EgoSample(
            junction_id=junction_id,
            junction_xy=np.array(lane_map.junctions[junction_id].center, dtype=float),
            start=start,
            speed=speed,
            distance_to_junction=distance,
            goal=goal,
            goal_distance=float(route.length),
            route=route.lane_ids,
            length=config.length,
            width=config.width,
        )
    raise SamplingError(f"no free ego position in {config.max_attempts} attempts")


def select_objects(
    graph: RoadGraph, ego: EgoSample, snapshot: Snapshot, max_distance: float
) -> tuple[np.ndarray, np.ndarray]:
    """The vehicles within max_distance [m] of road distance of the ego.

    Returns:
        Indices into the snapshot (M,), ordered by vehicle id, and their road distances
        (M,) [m].
    """
    here = graph.point(ego.start.lane_id, ego.start.s, (ego.start.x, ego.start.y))
    distances = np.array(
        [
            graph.between(
                here,
                graph.point(
                    snapshot.lane_ids[i],
                    float(snapshot.lane_s[i]),
                    (float(snapshot.x[i]), float(snapshot.y[i])),
                ),
            )
            for i in range(len(snapshot))
        ]
    )
    order = sorted(range(len(snapshot)), key=lambda i: snapshot.ids[i])
    keep = np.array([i for i in order if distances[i] <= max_distance], dtype=int)
    return keep, distances[keep] if keep.size else np.zeros(0)


def build_scenario(
    map_name: str, ego: EgoSample, snapshot: Snapshot, indices: np.ndarray
) -> Scenario:
    """The planner's scenario: the ego and the selected vehicles with their ground-truth
    futures as predicted trajectories (after a vehicle has left the network it stays where it
    was last, which is what the planner does after a trajectory's last valid point)."""
    idx = np.asarray(indices, dtype=int)
    objects = ObjectTracks(
        ids=tuple(snapshot.ids[i] for i in idx),
        classes=tuple(snapshot.classes[i] for i in idx),
        length=snapshot.length[idx].astype(float),
        width=snapshot.width[idx].astype(float),
        x=snapshot.x[idx].astype(float),
        y=snapshot.y[idx].astype(float),
        heading=snapshot.heading[idx].astype(float),
        speed=snapshot.speed[idx].astype(float),
        traj_dt=np.full(idx.size, snapshot.future_dt),
        traj=snapshot.future_xy[idx].astype(float),
        valid=snapshot.future_valid[idx].astype(bool),
    )
    return Scenario(map=map_name, ego=ego.state(), objects=objects)
