"""Road geometry for scenario generation (pure numpy on a planner ``LaneMap``; no SUMO).

- Points on lanes: a position s along a lane's centre line as (x, y, heading).
- The edge graph SUMO routes are built from (normal edges and their successors).
- Road distance: how far apart two points on the network are, along the lane centre lines.
  The network is a graph whose nodes are the junctions (dead ends included); a road between two
  junctions is as long as its lane plus the stretches from the lane's ends to the junctions'
  centres. A point on a normal lane at s is s + |start - centre(from)| from its lane's start
  junction and the rest from its end junction; a point inside a junction is its Euclidean
  distance from the junction's centre. The road distance of two points is the shortest way
  through the junctions, or straight along the road when both lie on the same road (either
  direction). Direction of travel is ignored: a car behind the ego is as near as one ahead.
- The map's area: its bounding box, for the traffic density.
"""

from __future__ import annotations

import functools
import heapq
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from planner.lanemap import Lane, LaneMap, load_map


@dataclass(frozen=True)
class LanePoint:
    """A point on a lane's centre line.

    Attributes:
        lane_id: The lane.
        s: Arc length along the lane [m], in [0, lane length].
        x: [m].
        y: [m].
        heading: Lane direction there [rad], 0 = +x, counter-clockwise.
    """

    lane_id: str
    s: float
    x: float
    y: float
    heading: float


def lane_point(lane: Lane, s: float) -> LanePoint:
    """The point at arc length s [m] along a lane (clipped to the lane)."""
    shape = lane.shape
    seg = np.hypot(*np.diff(shape, axis=0).T)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    s = float(np.clip(s, 0.0, cum[-1]))
    k = int(np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(seg) - 1))
    while seg[k] <= 1.0e-9 and k > 0:
        k -= 1
    u = (s - cum[k]) / seg[k] if seg[k] > 1.0e-9 else 0.0
    xy = shape[k] + u * (shape[k + 1] - shape[k])
    d = shape[k + 1] - shape[k]
    return LanePoint(lane.id, s, float(xy[0]), float(xy[1]), math.atan2(d[1], d[0]))


def map_area_km2(lane_map: LaneMap) -> float:
    """Area [km^2] of the map's bounding box (lane centre lines and junction outlines)."""
    xmin, ymin, xmax, ymax = lane_map.bounds
    return (xmax - xmin) * (ymax - ymin) * 1.0e-6


def drivable(lane: Lane) -> bool:
    """Whether a lane is a normal lane passenger cars may use."""
    return lane.drivable and not lane.is_internal


def _normal_neighbours(lane_map: LaneMap, lane_id: str, forward: bool) -> list[tuple[str, float]]:
    """Normal drivable lanes reached from a lane through internal lanes, forward (successors)
    or backward (predecessors), each with the length of the internal lanes in between [m], in
    map order."""

    def links(lane: Lane) -> tuple[str, ...]:
        return lane.successors if forward else lane.predecessors

    out: list[tuple[str, float]] = []
    stack: list[tuple[str, float]] = [(n, 0.0) for n in reversed(links(lane_map.lanes[lane_id]))]
    seen: set[str] = set()
    while stack:
        lid, gap = stack.pop()
        lane = lane_map.lanes[lid]
        if not lane.drivable or lid in seen:
            continue
        seen.add(lid)
        if lane.is_internal:
            stack.extend((n, gap + lane.length) for n in reversed(links(lane)))
        else:
            out.append((lid, gap))
    return out


def next_normal_lanes(lane_map: LaneMap, lane_id: str) -> list[tuple[str, float]]:
    """Normal drivable lanes reachable from the end of a lane through internal lanes, each with
    the length of the internal lanes in between [m], in map order."""
    return _normal_neighbours(lane_map, lane_id, forward=True)


def previous_normal_lanes(lane_map: LaneMap, lane_id: str) -> list[tuple[str, float]]:
    """Normal drivable lanes leading into a lane through internal lanes, each with the length
    of the internal lanes in between [m], in map order."""
    return _normal_neighbours(lane_map, lane_id, forward=False)


@dataclass(frozen=True, eq=False)
class EdgeGraph:
    """The normal edges of a map and how they connect, for SUMO routes.

    Attributes:
        edges: Edge ids of drivable normal lanes, in map order.
        length: (E,) edge length [m] (its first lane's).
        successors: Per edge, the edges a route may continue on.
        sources: Edges no route can reach (entries of the network, e.g. from a dead end).
    """

    edges: tuple[str, ...]
    length: np.ndarray
    successors: tuple[tuple[str, ...], ...]
    sources: tuple[str, ...]

    def index(self, edge_id: str) -> int:
        """Position of an edge in `edges`."""
        return self.edges.index(edge_id)

    def random_route(
        self, start: str, rng: np.random.Generator, max_length: float
    ) -> tuple[str, ...]:
        """A random walk over the edges from `start`: the next edge is uniform among the
        successors; the walk ends at an edge without successors or once longer than
        max_length [m]."""
        route = [start]
        total = float(self.length[self.index(start)])
        while total < max_length:
            nexts = self.successors[self.index(route[-1])]
            if not nexts:
                break
            route.append(nexts[int(rng.integers(len(nexts)))])
            total += float(self.length[self.index(route[-1])])
        return tuple(route)


@functools.cache
def edge_graph(map_name: str) -> EdgeGraph:
    """The edge graph of a map (cached per map)."""
    lane_map = load_map(map_name)
    edges: dict[str, float] = {}
    succ: dict[str, list[str]] = {}
    for lane in lane_map.lanes.values():
        if not drivable(lane):
            continue
        edges.setdefault(lane.edge_id, lane.length)
        nexts = succ.setdefault(lane.edge_id, [])
        for lid, _ in next_normal_lanes(lane_map, lane.id):
            edge = lane_map.lanes[lid].edge_id
            if edge not in nexts:
                nexts.append(edge)
    order = tuple(edges)
    reached = {e for nexts in succ.values() for e in nexts}
    return EdgeGraph(
        edges=order,
        length=np.array([edges[e] for e in order]),
        successors=tuple(tuple(succ[e]) for e in order),
        sources=tuple(e for e in order if e not in reached),
    )


@dataclass(frozen=True)
class RoadPoint:
    """A point on the network as distances to the junctions it lies between.

    Attributes:
        anchors: ((junction index, distance [m]), ...): one anchor for a point inside a
            junction, two for a point on a normal lane (its start and end junction).
        road: The unordered junction pair of the point's road, or None inside a junction.
    """

    anchors: tuple[tuple[int, float], ...]
    road: frozenset[int] | None


@dataclass(frozen=True, eq=False)
class RoadGraph:
    """Road distances on a map (see the module docstring).

    Attributes:
        lane_map: The map.
        junction_ids: (J,) junction ids, in map order.
        centers: (J, 2) junction centres [m].
        lane_ends: Normal lane id -> (start junction, end junction) indices.
        distance: (J, J) shortest road distances between junction centres [m].
    """

    lane_map: LaneMap
    junction_ids: tuple[str, ...]
    centers: np.ndarray
    lane_ends: dict[str, tuple[int, int]]
    distance: np.ndarray

    def point(self, lane_id: str, s: float, xy: Sequence[float]) -> RoadPoint:
        """A point at arc length s [m] along lane_id, at xy [m] (used inside junctions)."""
        lane = self.lane_map.lanes[lane_id]
        if lane.is_internal or lane_id not in self.lane_ends:
            if lane.junction_id in self.junction_ids:
                j = self.junction_ids.index(lane.junction_id)
            else:
                j = int(np.argmin(np.hypot(*(self.centers - np.asarray(xy)).T)))
            return RoadPoint(((j, float(np.hypot(*(self.centers[j] - np.asarray(xy))))),), None)
        a, b = self.lane_ends[lane_id]
        s = min(max(float(s), 0.0), lane.length)
        to_a = s + float(np.hypot(*(lane.shape[0] - self.centers[a])))
        to_b = lane.length - s + float(np.hypot(*(lane.shape[-1] - self.centers[b])))
        return RoadPoint(((a, to_a), (b, to_b)), frozenset((a, b)))

    def between(self, p: RoadPoint, q: RoadPoint) -> float:
        """Road distance [m] between two points."""
        best = math.inf
        for i, di in p.anchors:
            for j, dj in q.anchors:
                best = min(best, di + float(self.distance[i, j]) + dj)
        if p.road is not None and p.road == q.road:
            # Same road: straight along it, measured from one of its junctions.
            i, di = p.anchors[0]
            dj = next(d for j, d in q.anchors if j == i)
            best = min(best, abs(di - dj))
        return best


@functools.cache
def road_graph(map_name: str) -> RoadGraph:
    """The road graph of a map (cached per map)."""
    lane_map = load_map(map_name)
    ids = tuple(lane_map.junctions)
    centers = np.array([lane_map.junctions[j].center for j in ids]).reshape(-1, 2)
    n = len(ids)

    def nearest(xy: np.ndarray) -> int:
        return int(np.argmin(np.hypot(*(centers - xy).T)))

    ends: dict[str, tuple[int, int]] = {}
    adjacency: list[dict[int, float]] = [{} for _ in range(n)]
    for lane in lane_map.lanes.values():
        if lane.is_internal or n == 0:
            continue
        a, b = nearest(lane.shape[0]), nearest(lane.shape[-1])
        ends[lane.id] = (a, b)
        length = (
            lane.length
            + float(np.hypot(*(lane.shape[0] - centers[a])))
            + float(np.hypot(*(lane.shape[-1] - centers[b])))
        )
        for u, v in ((a, b), (b, a)):
            adjacency[u][v] = min(adjacency[u].get(v, math.inf), length)
    distance = np.full((n, n), np.inf)
    for source in range(n):
        distance[source] = _dijkstra(adjacency, source)
    return RoadGraph(lane_map, ids, centers, ends, distance)


def _dijkstra(adjacency: list[dict[int, float]], source: int) -> np.ndarray:
    out = np.full(len(adjacency), np.inf)
    out[source] = 0.0
    heap = [(0.0, source)]
    while heap:
        d, u = heapq.heappop(heap)
        if d > out[u]:
            continue
        for v, w in adjacency[u].items():
            if d + w < out[v]:
                out[v] = d + w
                heapq.heappush(heap, (d + w, v))
    return out
