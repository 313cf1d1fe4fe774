"""The ego's route: the lane sequence from the ego's position to its goal.

Routing is a Dijkstra search over the lane graph of a :class:`~planner.lanemap.LaneMap`
(successor links only: no lane changes and no U-turns beyond those the net itself contains).
"""

from __future__ import annotations

import functools
import heapq
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from planner.lanemap import Lane, LaneMap, LaneMatch

_MAX_HEADING_ERROR = math.pi / 4.0  # [rad] a lane "agrees" with the ego's heading within this
_ROAD_MARGIN = 1.0  # [m] a point is on a lane within half its width plus this margin
# A route that comes back within _LOOP_RADIUS of the ego after _LOOP_MIN_DRIVE of driving
# loops (around a block, to a goal behind the ego): positions on its path are ambiguous.
_LOOP_RADIUS = 3.0  # [m]
_LOOP_MIN_DRIVE = 30.0  # [m]


class RouteError(ValueError):
    """The ego's start or goal cannot be placed on the map, or no route joins them.

    Attributes:
        field: The scenario field at fault: ``'ego'`` or ``'ego.goal'``.
        message: What is wrong, one line.
    """

    def __init__(self, field: str, message: str) -> None:
        self.field = field
        self.message = " ".join(str(message).split())
        super().__init__(f"{field}: {self.message}")


@dataclass(frozen=True, eq=False)
class Route:
    """A drivable lane sequence from the ego to its goal.

    Attributes:
        lane_ids: Lane ids in driving order, internal lanes included.
        start_s: Ego's projection along the first lane [m].
        goal_s: Goal's projection along the last lane [m].
        length: Driving distance from the ego to the goal along the lanes [m].
        goal_xy: (2,) goal position as given [m].
    """

    lane_ids: tuple[str, ...]
    start_s: float
    goal_s: float
    length: float
    goal_xy: np.ndarray

    def __post_init__(self) -> None:
        goal_xy = np.array(self.goal_xy, dtype=float).reshape(2)
        goal_xy.setflags(write=False)
        object.__setattr__(self, "goal_xy", goal_xy)


def _heading_error(a: float, b: float) -> float:
    """|a - b| wrapped to [0, pi] [rad]."""
    return abs((a - b + math.pi) % (2.0 * math.pi) - math.pi)


def _point(xy: ArrayLike, field: str, name: str) -> np.ndarray:
    point = np.asarray(xy, dtype=float)
    if point.shape != (2,) or not np.all(np.isfinite(point)):
        raise RouteError(field, f"{name} position must be two finite numbers, got {xy!r}")
    return point


def _close_matches(lane_map: LaneMap, point: np.ndarray) -> list[LaneMatch]:
    """Drivable lanes whose centre line is within half the lane width plus the margin."""
    drivable = [lane for lane in lane_map.lanes.values() if lane.drivable]
    if not drivable:
        return []
    radius = max(lane.width for lane in drivable) / 2.0 + _ROAD_MARGIN
    return [
        m
        for m in lane_map.nearest_lanes(point, radius)
        if lane_map.lanes[m.lane_id].drivable
        and m.distance <= lane_map.lanes[m.lane_id].width / 2.0 + _ROAD_MARGIN
    ]


def _nearest_description(lane_map: LaneMap, point: np.ndarray) -> str:
    matches = [
        m for m in lane_map.nearest_lanes(point, math.inf) if lane_map.lanes[m.lane_id].drivable
    ]
    if not matches:
        return "the map has no drivable lanes"
    m = matches[0]
    limit = lane_map.lanes[m.lane_id].width / 2.0 + _ROAD_MARGIN
    return f"nearest lane {m.lane_id} is {m.distance:.1f} m away (limit {limit:.1f} m)"


def _start_matches(lane_map: LaneMap, xy: ArrayLike, heading: float) -> list[LaneMatch]:
    """All close lanes that agree with ``heading``, nearest first."""
    point = _point(xy, "ego", "ego")
    if not math.isfinite(heading):
        raise RouteError("ego", f"ego heading must be finite, got {heading!r}")
    close = _close_matches(lane_map, point)
    where = f"at ({point[0]:.1f}, {point[1]:.1f})"
    if not close:
        raise RouteError(
            "ego", f"ego is off the road {where}: {_nearest_description(lane_map, point)}"
        )
    agreeing = [m for m in close if _heading_error(heading, m.heading) <= _MAX_HEADING_ERROR]
    if not agreeing:
        m = close[0]
        raise RouteError(
            "ego",
            f"ego heading is against traffic {where}: heading {math.degrees(heading):.0f} deg, "
            f"lane {m.lane_id} runs at {math.degrees(m.heading):.0f} deg "
            f"(tolerance {math.degrees(_MAX_HEADING_ERROR):.0f} deg)",
        )
    return agreeing


def start_lane(lane_map: LaneMap, xy: ArrayLike, heading: float) -> LaneMatch:
    """The lane the ego is driving on.

    Args:
        lane_map: The map.
        xy: (2,) ego position [m].
        heading: Ego heading [rad].

    Returns:
        The nearest lane within half its width + 1 m whose direction at the projection agrees
        with ``heading`` within 45 deg.

    Raises:
        RouteError: Field ``'ego'``: off the road when no lane is that close; against traffic
            when lanes are close but none agrees with the heading.
    """
    return _start_matches(lane_map, xy, heading)[0]


def _goal_matches(lane_map: LaneMap, xy: ArrayLike) -> list[LaneMatch]:
    """Close lanes for the goal, nearest first; only normal lanes if any normal lane is close."""
    point = _point(xy, "ego.goal", "goal")
    close = _close_matches(lane_map, point)
    if not close:
        raise RouteError(
            "ego.goal",
            f"goal is off the road at ({point[0]:.1f}, {point[1]:.1f}): "
            f"{_nearest_description(lane_map, point)}",
        )
    normal = [m for m in close if not lane_map.lanes[m.lane_id].is_internal]
    return normal or close


def goal_lane(lane_map: LaneMap, xy: ArrayLike) -> LaneMatch:
    """The lane the goal lies on.

    Args:
        lane_map: The map.
        xy: (2,) goal position [m].

    Returns:
        The nearest lane within half its width + 1 m; normal lanes are preferred over
        internal lanes when both are that close.

    Raises:
        RouteError: Field ``'ego.goal'`` when the goal is that far from every lane.
    """
    return _goal_matches(lane_map, xy)[0]


def _goal_targets(lane_map: LaneMap, xy: ArrayLike) -> list[LaneMatch]:
    """Goal lanes to search for: the close lanes plus the other lanes of the nearest lane's
    edge (so a goal on a multi-lane road is reached from whichever lane leads there)."""
    matches = _goal_matches(lane_map, xy)
    edge_id = lane_map.lanes[matches[0].lane_id].edge_id
    edge_lanes = [lane for lane in lane_map.lanes.values() if lane.edge_id == edge_id]
    known = {m.lane_id for m in matches}
    # No lane of the edge is farther from the goal than the edge is wide, plus the margin.
    radius = sum(lane.width for lane in edge_lanes) + _ROAD_MARGIN
    siblings = [
        m
        for m in lane_map.nearest_lanes(np.asarray(xy, dtype=float), radius)
        if m.lane_id not in known
        and lane_map.lanes[m.lane_id].edge_id == edge_id
        and lane_map.lanes[m.lane_id].drivable
    ]
    return matches + siblings


@functools.lru_cache(maxsize=64)
def _goal_targets_of(lane_map: LaneMap, x: float, y: float) -> tuple[LaneMatch, ...]:
    """_goal_targets of the goal (x, y) [m], memoised: an ego's route is searched again for
    the same goal at every plan and every frame (a pure function of the map and the goal;
    errors are raised each time, never kept)."""
    return tuple(_goal_targets(lane_map, np.array([x, y])))


def find_route(
    lane_map: LaneMap,
    xy: ArrayLike,
    heading: float,
    goal_xy: ArrayLike,
    offset_penalty: float = 10.0,
) -> Route:
    """The shortest drivable route from the ego to the goal.

    The search starts from every close lane that agrees with the ego's heading (inside a
    junction several internal lanes overlap) and ends on any close goal lane. It minimises the
    driving distance plus ``offset_penalty`` times the ego's and the goal's distance from the
    chosen lanes' centre lines, so the lanes the points actually lie on win ties.

    Args:
        lane_map: The map.
        xy: (2,) ego position [m].
        heading: Ego heading [rad].
        goal_xy: (2,) goal position [m].
        offset_penalty: Cost per metre off a start or goal lane's centre line [m/m], >= 0.

    Returns:
        The route; a single lane when start and goal lie on the same lane with the goal ahead.

    Raises:
        RouteError: Field ``'ego'`` when the ego is off the road or against traffic; field
            ``'ego.goal'`` when the goal is off the road, cannot be reached, or only around a
            loop (a lane passed twice).
    """
    starts = _start_matches(lane_map, xy, heading)
    goal_point = _point(goal_xy, "ego.goal", "goal")
    goals = list(_goal_targets_of(lane_map, float(goal_point[0]), float(goal_point[1])))
    goals_on: dict[str, list[int]] = {}
    for j, goal in enumerate(goals):
        goals_on.setdefault(goal.lane_id, []).append(j)

    # Heap entries: (cost, tie-breaker, node). A node is ("lane", lane_id) reached at the
    # lane's start, or ("goal", start index, goal index) for a complete route.
    heap: list[tuple[float, int, tuple[str, str | int, int]]] = []
    counter = 0
    best: dict[str, float] = {}
    parent: dict[str, str | int] = {}  # lane -> previous lane id, or the start index

    def push(cost: float, node: tuple[str, str | int, int]) -> None:
        nonlocal counter
        heapq.heappush(heap, (cost, counter, node))
        counter += 1

    def relax(lane: Lane, cost_at_end: float, origin: str | int) -> None:
        for nxt in lane.successors:
            if lane_map.lanes[nxt].drivable and cost_at_end < best.get(nxt, math.inf):
                best[nxt] = cost_at_end
                parent[nxt] = origin
                push(cost_at_end, ("lane", nxt, -1))

    for i, m in enumerate(starts):
        lane = lane_map.lanes[m.lane_id]
        penalty = offset_penalty * m.distance
        for j in goals_on.get(m.lane_id, []):
            if goals[j].s >= m.s:
                cost = goals[j].s - m.s + penalty + offset_penalty * goals[j].distance
                push(cost, ("goal", i, j))
        relax(lane, lane.length - m.s + penalty, i)

    while heap:
        cost, _, node = heapq.heappop(heap)
        kind, key, goal_index = node
        if kind == "goal":
            return _make_route(lane_map, starts, goals, parent, key, goal_index, xy, goal_xy)
        lane_id = str(key)
        if cost > best.get(lane_id, math.inf):
            continue  # a stale entry
        for j in goals_on.get(lane_id, []):
            push(cost + goals[j].s + offset_penalty * goals[j].distance, ("goal", lane_id, j))
        relax(lane_map.lanes[lane_id], cost + lane_map.lanes[lane_id].length, lane_id)

    start = starts[0]
    raise RouteError(
        "ego.goal",
        f"goal is unreachable from the ego's lane {start.lane_id} (goal on lane "
        f"{goals[0].lane_id}); no U-turns or lane changes are planned",
    )


def _comes_back(
    lane_map: LaneMap, lane_ids: list[str], start_s: float, xy: np.ndarray
) -> str | None:
    """The first lane of the route (after _LOOP_MIN_DRIVE [m] of driving from start_s [m] on
    the first lane) whose centre line passes within _LOOP_RADIUS [m] of xy (2,), else None."""
    drive = lane_map.lanes[lane_ids[0]].length - start_s
    for lane_id in lane_ids[1:]:
        shape = np.asarray(lane_map.lanes[lane_id].shape, dtype=float)
        a, b = shape[:-1], shape[1:]
        seg = b - a
        seg_len = np.hypot(seg[:, 0], seg[:, 1])
        at = drive + np.concatenate([[0.0], np.cumsum(seg_len)[:-1]])
        u = np.clip(((xy - a) * seg).sum(axis=1) / np.maximum(seg_len**2, 1.0e-12), 0.0, 1.0)
        gap = np.hypot(*(a + u[:, None] * seg - xy).T)
        if ((at >= _LOOP_MIN_DRIVE) & (gap < _LOOP_RADIUS)).any():
            return lane_id
        drive += float(seg_len.sum())
    return None


def _make_route(
    lane_map: LaneMap,
    starts: list[LaneMatch],
    goals: list[LaneMatch],
    parent: dict[str, str | int],
    key: str | int,
    goal_index: int,
    xy: ArrayLike,
    goal_xy: ArrayLike,
) -> Route:
    """Walks the parent links back from the goal's lane to the start candidate."""
    goal = goals[goal_index]
    if isinstance(key, int):  # start and goal on the same lane
        start = starts[key]
        lane_ids: list[str] = [start.lane_id]
    else:
        lane_ids = [key]
        origin = parent[key]
        while isinstance(origin, str):
            lane_ids.append(origin)
            origin = parent[origin]
        start = starts[origin]
        lane_ids.append(start.lane_id)
        lane_ids.reverse()
    back = _comes_back(lane_map, lane_ids, start.s, np.asarray(xy, dtype=float))
    if back is not None:
        # The reference path would pass the ego's position twice, and positions on it (the
        # ego's, the objects') would be ambiguous.
        raise RouteError(
            "ego.goal",
            f"the route to the goal comes back to the ego's position on lane {back} (a loop: "
            "the goal is behind the ego, reached around a block); loops are not planned",
        )
    if len(lane_ids) == 1:
        length = goal.s - start.s
    else:
        length = sum(lane_map.lanes[lane_id].length for lane_id in lane_ids[:-1])
        length += goal.s - start.s
    return Route(
        lane_ids=tuple(lane_ids),
        start_s=start.s,
        goal_s=goal.s,
        length=float(length),
        goal_xy=np.asarray(goal_xy, dtype=float),
    )
