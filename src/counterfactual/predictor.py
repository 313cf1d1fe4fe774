"""A map-based prediction of the other vehicles for closed loop: constant speed along the lane
and the route each is on (pure numpy on a planner ``LaneMap``; no SUMO).

In closed loop the true future is unknown, so each perceived vehicle is predicted the simplest
way the map allows: it keeps its current speed v [m/s] along the centre lines of its lane and
the lanes its route continues on (through the junctions' internal lanes), so its centre at
t = (k + 1) dt is the point at arc length v t along that path, measured from its current
centre. The path starts at the centre itself and joins the lane's centre line at the first
vertex ahead, so a vehicle slightly off its lane's line starts where it is. Where the route ends
(the vehicle leaves the network at a dead end) it holds the path's last point and its points
are marked invalid from there, as counterfactual.traffic marks the ground truth. A vehicle on a
lane the map does not have keeps its heading in a straight line.

The grid is the dataset's (PredictorConfig: 20 points at 0.5 s, 10 s), so the relevance model
sees the features it was trained on.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from counterfactual.snapshot import VehicleStates
from planner.lanemap import LaneMap
from planner.scenario import ObjectTracks

# A route path is built at least this far past the distance the vehicle can cover [m].
_PATH_MARGIN = 5.0


@dataclass(frozen=True)
class PredictorConfig:
    """The predicted trajectories' grid.

    Attributes:
        dt: Step [s] (the dataset's 0.5 s).
        steps: Points (20: 10 s, the dataset's).
    """

    dt: float = 0.5
    steps: int = 20

    @property
    def horizon(self) -> float:
        """[s]."""
        return self.dt * self.steps


def lanes_along_route(lane_map: LaneMap, lane_id: str, route_ahead: tuple[str, ...]) -> list[str]:
    """The lanes a vehicle on `lane_id` drives along its route: that lane, then for each next
    route edge the internal lanes and the edge's lane it leads to (the first such chain in map
    order); it stops where no successor leads to the next edge or the route ends."""
    lanes = [lane_id]
    current = lane_id
    for edge in route_ahead:
        chain = _chain_to_edge(lane_map, current, edge)
        if not chain:
            break
        lanes.extend(chain)
        current = chain[-1]
    return lanes


def _chain_to_edge(lane_map: LaneMap, lane_id: str, edge: str) -> list[str]:
    """Internal lanes from lane_id's end to a lane of `edge`, that lane last; [] if none."""
    stack: list[tuple[str, list[str]]] = [
        (n, [n]) for n in reversed(lane_map.lanes[lane_id].successors)
    ]
    seen: set[str] = set()
    while stack:
        lid, chain = stack.pop()
        lane = lane_map.lanes.get(lid)
        if lane is None or lid in seen or not lane.drivable:
            continue
        seen.add(lid)
        if lane.edge_id == edge and not lane.is_internal:
            return chain
        if lane.is_internal:
            stack.extend((n, [*chain, n]) for n in reversed(lane.successors))
    return []


@functools.lru_cache(maxsize=4096)
def _route_polyline(
    lane_map: LaneMap, lane_id: str, route_ahead: tuple[str, ...]
) -> tuple[np.ndarray, np.ndarray]:
    """The centre line (P, 2) [m] of lanes_along_route and its arc length (P,) [m] from the
    start of `lane_id` (cached: a vehicle keeps its lane for many steps)."""
    points: list[np.ndarray] = []
    for lid in lanes_along_route(lane_map, lane_id, route_ahead):
        shape = np.asarray(lane_map.lanes[lid].shape, dtype=float)
        if points and np.hypot(*(points[-1][-1] - shape[0])) < 1.0e-6:
            shape = shape[1:]
        points.append(shape)
    line = np.concatenate(points)
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(line, axis=0).T))])
    keep = np.concatenate([[True], np.diff(arc) > 1.0e-9])
    line, arc = line[keep], arc[keep]
    line.setflags(write=False)
    arc.setflags(write=False)
    return line, arc


def along_lanes(
    line: np.ndarray, arc: np.ndarray, xy: np.ndarray, s0: float, travel: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Points at distances `travel` (K,) [m] along a path that starts at xy (2,) [m] and joins
    the polyline `line` (P, 2) with arc lengths `arc` (P,) at its first vertex beyond s0 [m].

    Returns:
        (K, 2) points [m] and (K,) whether each lies within the path (else its end, held).
    """
    ahead = arc > s0
    if not ahead.any():
        return np.repeat(xy[None], travel.size, axis=0), np.zeros(travel.size, dtype=bool)
    first = int(np.argmax(ahead))
    pts = np.concatenate([xy[None], line[first:]])
    cum = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(pts, axis=0).T))])
    inside = travel <= cum[-1] + 1.0e-9
    d = np.clip(travel, 0.0, cum[-1])
    out = np.stack([np.interp(d, cum, pts[:, 0]), np.interp(d, cum, pts[:, 1])], axis=-1)
    return out, inside


def predict(lane_map: LaneMap, vehicles: VehicleStates, config: PredictorConfig) -> ObjectTracks:
    """Every vehicle's predicted trajectory (module docstring), as the planner's objects.

    Args:
        lane_map: The map the vehicles drive on.
        vehicles: N vehicles.
        config: The grid.

    Returns:
        ObjectTracks of the N vehicles in their order, class 'vehicle', traj (N, steps, 2) at
        t = dt ... steps dt, valid (N, steps) a prefix of each row.
    """
    n = len(vehicles.ids)
    t = np.arange(1, config.steps + 1) * config.dt
    traj = np.empty((n, config.steps, 2))
    valid = np.ones((n, config.steps), dtype=bool)
    for i in range(n):
        xy = np.array([vehicles.x[i], vehicles.y[i]])
        travel = float(vehicles.speed[i]) * t
        lane = vehicles.lane_ids[i]
        if lane not in lane_map.lanes:
            h = float(vehicles.heading[i])
            traj[i] = xy + travel[:, None] * np.array([np.cos(h), np.sin(h)])
            continue
        line, arc = _route_polyline(lane_map, lane, vehicles.route_ahead[i])
        traj[i], inside = along_lanes(line, arc, xy, float(vehicles.lane_s[i]), travel)
        # A prefix: once outside the path, every later point is too.
        valid[i] = np.logical_and.accumulate(inside)
    return ObjectTracks(
        ids=vehicles.ids,
        classes=("vehicle",) * n,
        length=np.asarray(vehicles.length, dtype=float),
        width=np.asarray(vehicles.width, dtype=float),
        x=np.asarray(vehicles.x, dtype=float),
        y=np.asarray(vehicles.y, dtype=float),
        heading=np.asarray(vehicles.heading, dtype=float),
        speed=np.asarray(vehicles.speed, dtype=float),
        traj_dt=np.full(n, config.dt),
        traj=traj,
        valid=valid,
    )
