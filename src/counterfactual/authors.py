"""The authors' released rows rebuilt as one-object scenes, and our labels' agreement with theirs.

A row of the paper's released causal dataset (LLusvarghi/relevance-model,
``data/Town01_intersection.csv``) describes the ego and one object at the paper's junction in
polar coordinates about the junction centre: a Euclidean distance [m] and a side (top 0,
left 1, bottom 2), with a four-way heading bin of SUMO's vehicle angle (degrees clockwise from
north: 45-135 = 0 heading east, 135-225 = 1 south, 225-315 = 2 west, 315-45 = 3 north).
``goal_*`` is where the ego is 10 s later and ``obj_final_*`` where the object is 10 s later.

:func:`rebuild_row` turns a row into a :class:`~planner.scenario.Scenario` on our netconvert
import of CARLA's Town01 (docs/counterfactual.md, "Relabelling the authors' rows", lists every
choice):

- a (distance, side[, bin]) is placed on the lane points at that distance from the authors'
  centre (336.7, 197.0), on that side of the junction, heading in that bin; among several,
  the one nearest the junction along the road;
- the ego is placed so, heading towards the junction, at its speed; its goal is the first
  point at (goal_distance, goal_angle) along its lanes ahead;
- the object is placed so at its speed; its future runs along its lanes to the first point at
  (obj_final_distance, obj_final_angle) ahead, driven as a SUMO car would (:func:`drive`).

:func:`agreement` compares the authors' labels with ours (relevant above 0.1 m).
"""

from __future__ import annotations

import functools
import heapq
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.csv as pcsv
from scipy.stats import spearmanr

from counterfactual.network import LanePoint, lane_point
from planner.frenet import ReferencePath, build_reference_path
from planner.lanemap import Lane, LaneMap
from planner.scenario import Scenario, ScenarioError, boxes_overlap

AUTHORS_CENTRE = (336.7, 197.0)  # [m] the authors' junction centre, in our import's frame
PAPER_JUNCTION = "278"  # the paper's junction in our netconvert import of Town01
COLUMNS = (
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
    "relevance",
)
SIDES = ("top", "left", "bottom", "right")  # right: the T's missing arm, opposite the stem
BINS = ("east", "south", "west", "north")  # the heading bins 0..3 (SUMO angle, clockwise)
RELEVANT = 0.1  # [m]
DISTANCE_BINS = (0.0, 20.0, 40.0, 80.0, math.inf)  # [m] object from the centre
NEAR_CENTRE = 12.5  # [m] inside this a side and a heading bin cannot show a car mid-turn


class AuthorsError(ValueError):
    """The authors' CSV cannot be read (a one-line message)."""


@dataclass(frozen=True)
class AuthorsRows:
    """N rows of the authors' CSV (COLUMNS); distances [m], speeds [m/s], sides and bins as
    integers.

    Attributes:
        values: {column: (N,) array}, COLUMNS as float64.
    """

    values: dict[str, np.ndarray]

    def __len__(self) -> int:
        return int(self.values["relevance"].size)

    def row(self, i: int) -> dict[str, float]:
        """Row i as {column: value}."""
        return {name: float(col[i]) for name, col in self.values.items()}


def read_authors_csv(path: str | Path) -> AuthorsRows:
    """Reads a CSV in the authors' format (COLUMNS, in any order; extra columns ignored).

    Raises:
        AuthorsError: unreadable file, a missing column, or a non-numeric value.
    """
    try:
        table = pcsv.read_csv(path)
    except (OSError, pa.ArrowInvalid) as e:
        raise AuthorsError(f"cannot read {path}: {' '.join(str(e).split())}") from None
    missing = [c for c in COLUMNS if c not in table.column_names]
    if missing:
        raise AuthorsError(f"{path}: missing column {missing[0]!r}")
    values = {}
    for name in COLUMNS:
        try:
            col = np.asarray(table.column(name).to_numpy(zero_copy_only=False), dtype=float)
        except (ValueError, TypeError, pa.ArrowInvalid):
            raise AuthorsError(f"{path}: column {name!r} is not numeric") from None
        if not np.all(np.isfinite(col)):
            raise AuthorsError(f"{path}: column {name!r} has an empty or non-finite value")
        values[name] = col
    return AuthorsRows(values)


@dataclass(frozen=True)
class RebuildConfig:
    """How rows are rebuilt (docs/counterfactual.md, "Relabelling the authors' rows").

    Attributes:
        map: The map (name under maps/ or a .net.xml path).
        junction: The paper's junction on it; its arms define the sides.
        centre: (x, y) of the polar origin [m] (the authors' centre).
        horizon: Length of the rows' futures [s] (goal_* and obj_final_* are 10 s ahead).
        future_dt: Step of the rebuilt predicted trajectories [s] (the released data: 0.5 s).
        sim_dt: Step of the speed-profile integration [s] (SUMO's step in our traffic).
        accel: Acceleration [m/s^2] (SUMO's passenger-car default).
        decel: Comfortable deceleration [m/s^2] (SUMO's default).
        lateral_accel: Curve speed sqrt(a / |kappa|) [m/s^2] (netconvert's
            --junctions.limit-turn-speed default, 5.5).
        max_speed_factor: A future needing a larger speed factor (the multiple of the path's
            limits the car aims for) is rejected.
        tolerance: A placed point lies within this of the row's distance [m].
        max_path: Longest path searched for a final point or goal [m].
        goal_beyond: The goal lies this far [m] past the row's goal point along the lanes
            (the straightest way on at a junction). The row's goal point is where the ego was
            10 s later, still driving at its speed (issue #20), so the authors' planning goal
            lay beyond it: 200 m, the least goal distance of our own egos
            (EgoConfig.goal_distance_range); 0 puts the goal there and the ego stops at it.
        length: Box length of ego and object [m] (the paper's one car, 5 x 2.1 m).
        width: Box width [m].
    """

    map: str = "town01"
    junction: str = PAPER_JUNCTION
    centre: tuple[float, float] = AUTHORS_CENTRE
    horizon: float = 10.0
    future_dt: float = 0.5
    sim_dt: float = 0.1
    accel: float = 2.6
    decel: float = 4.5
    lateral_accel: float = 5.5
    max_speed_factor: float = 3.0
    tolerance: float = 0.25
    max_path: float = 400.0
    goal_beyond: float = 200.0
    length: float = 5.0
    width: float = 2.1


# ---------------------------------------------------------------------------------------------
# Polar coordinates, sides and bins


def sumo_heading_bin(heading: np.ndarray | float) -> np.ndarray:
    """The authors' heading bin of headings [rad] (0 = +x, counter-clockwise): SUMO's angle
    (degrees clockwise from north) binned 45-135 = 0, 135-225 = 1, 225-315 = 2, 315-45 = 3."""
    angle = (90.0 - np.degrees(np.asarray(heading, dtype=float))) % 360.0
    return np.floor(((angle - 45.0) % 360.0) / 90.0).astype(int).clip(0, 3)


def bin_heading(bin_index: int) -> float:
    """The centre of a heading bin as a heading [rad] (0 = +x, counter-clockwise)."""
    return math.radians(90.0 - 90.0 * (bin_index + 1))


@functools.cache
def junction_sides(lane_map: LaneMap, junction: str) -> np.ndarray:
    """(4,) directions [rad] of the sides top, left, bottom (the T's arms, model.features) and
    right (opposite the stem): a point's side is the one nearest in direction, i.e. four
    sectors of about 90 degrees (the authors' rows hold side 3 for points just east of their
    centre, on the through lanes)."""
    from model.features import junction_arms

    arms = junction_arms(lane_map, junction)
    if arms.size != 3:
        raise AuthorsError(f"junction {junction} has {arms.size} arms, the rows need a T")
    right = (arms[1] + 2.0 * math.pi) % (2.0 * math.pi) - math.pi
    return np.append(arms, right)


def polar(xy: np.ndarray, centre: Sequence[float], arms: np.ndarray) -> tuple[np.ndarray, ...]:
    """Distances [m] from the centre and sides (arm nearest in direction) of points (N, 2)."""
    rel = np.asarray(xy, dtype=float).reshape(-1, 2) - np.asarray(centre, dtype=float)
    angle = np.arctan2(rel[:, 1], rel[:, 0])
    diff = np.abs((angle[:, None] - arms[None, :] + math.pi) % (2.0 * math.pi) - math.pi)
    return np.hypot(rel[:, 0], rel[:, 1]), np.argmin(diff, axis=1)


@dataclass(frozen=True, eq=False)
class LaneSamples:
    """Every drivable lane sampled densely, M samples.

    Attributes:
        lane_ids: (L,) the lanes.
        lane: (M,) index into lane_ids.
        s: (M,) arc length along the lane [m].
        xy: (M, 2) [m].
        heading: (M,) lane direction [rad].
        distance: (M,) from the polar centre [m].
        side: (M,) junction side.
        bin: (M,) heading bin.
        road: (M,) driving distance to the junction (before or after it) [m], inf beyond.
    """

    lane_ids: tuple[str, ...]
    lane: np.ndarray
    s: np.ndarray
    xy: np.ndarray
    heading: np.ndarray
    distance: np.ndarray
    side: np.ndarray
    bin: np.ndarray
    road: np.ndarray


@functools.cache
def lane_samples(lane_map: LaneMap, config: RebuildConfig, step: float = 0.1) -> LaneSamples:
    """Samples every `step` [m] of every drivable lane (normal and internal)."""
    ids = tuple(lid for lid, lane in lane_map.lanes.items() if lane.drivable)
    up, down = road_distances(lane_map, config.junction)
    parts: list[tuple[int, np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []
    for k, lid in enumerate(ids):
        lane = lane_map.lanes[lid]
        s = np.linspace(0.0, lane.length, max(2, math.ceil(lane.length / step) + 1))
        xy, heading = polyline_points(lane, s)
        road = np.minimum(up.get(lid, math.inf) + lane.length - s, down.get(lid, math.inf) + s)
        parts.append((k, s, xy, heading, road))
    lane = np.concatenate([np.full(p[1].size, p[0]) for p in parts])
    s = np.concatenate([p[1] for p in parts])
    xy = np.concatenate([p[2] for p in parts])
    heading = np.concatenate([p[3] for p in parts])
    road = np.concatenate([p[4] for p in parts])
    distance, side = polar(xy, config.centre, junction_sides(lane_map, config.junction))
    return LaneSamples(ids, lane, s, xy, heading, distance, side, sumo_heading_bin(heading), road)


def polyline_points(lane: Lane, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Points (M, 2) [m] and headings (M,) [rad] at arc lengths s (M,) along a lane."""
    shape = lane.shape
    seg = np.hypot(*np.diff(shape, axis=0).T)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    k = np.clip(np.searchsorted(cum, s, side="right") - 1, 0, len(seg) - 1)
    u = np.where(seg[k] > 1.0e-9, (s - cum[k]) / np.maximum(seg[k], 1.0e-9), 0.0)
    d = shape[k + 1] - shape[k]
    xy = shape[k] + u[:, None] * d
    return xy, np.arctan2(d[:, 1], d[:, 0])


def road_distances(lane_map: LaneMap, junction: str) -> tuple[dict[str, float], dict[str, float]]:
    """Driving distances [m] between the junction and the lanes around it: (from each lane's
    end to the junction, for the lanes that lead into it; from the junction to each lane's
    start, for the lanes that lead out of it); the junction's internal lanes are 0 in both."""
    inside = set(lane_map.junctions[junction].internal_lanes)

    def search(forward: bool) -> dict[str, float]:
        best: dict[str, float] = {}
        for lid in sorted(inside):
            lane = lane_map.lanes[lid]
            for n in lane.successors if forward else lane.predecessors:
                if n not in inside and lane_map.lanes[n].drivable:
                    best[n] = 0.0
        heap = [(0.0, lid) for lid in sorted(best)]
        while heap:
            cost, lid = heapq.heappop(heap)
            if cost > best[lid]:
                continue
            lane = lane_map.lanes[lid]
            for n in lane.successors if forward else lane.predecessors:
                if n in inside or not lane_map.lanes[n].drivable:
                    continue
                new = cost + lane.length  # over this lane to the next (or previous) one
                if new < best.get(n, math.inf):
                    best[n] = new
                    heapq.heappush(heap, (new, n))
        best.update(dict.fromkeys(inside, 0.0))
        return best

    return search(False), search(True)


def place(
    lane_map: LaneMap, config: RebuildConfig, distance: float, side: int, bin_index: int
) -> LanePoint | None:
    """The lane point at `distance` [m] from the centre on `side` heading in `bin_index`
    nearest the junction along the road; None when there is none."""
    samples = lane_samples(lane_map, config)
    ok = (
        (samples.side == side)
        & (samples.bin == bin_index)
        & (np.abs(samples.distance - distance) <= config.tolerance)
        & np.isfinite(samples.road)
    )
    idx = np.flatnonzero(ok)
    if idx.size == 0:
        return None
    # Nearest the junction along the road; then, on that stretch of its lane, nearest the
    # distance.
    first = idx[np.argmin(samples.road[idx])]
    near = idx[
        (samples.lane[idx] == samples.lane[first])
        & (np.abs(samples.s[idx] - samples.s[first]) <= 4.0 * config.tolerance)
    ]
    best = near[np.argmin(np.abs(samples.distance[near] - distance))]
    lane = lane_map.lanes[samples.lane_ids[samples.lane[best]]]
    return lane_point(lane, float(samples.s[best]))


@dataclass(frozen=True)
class LanePath:
    """A drive along lanes from a start point to an end point.

    Attributes:
        lane_ids: The lanes in driving order, internal lanes included.
        start: The start point (on the first lane).
        end: The end point (on the last lane).
        length: Driving distance from start to end [m], >= 0.
    """

    lane_ids: tuple[str, ...]
    start: LanePoint
    end: LanePoint
    length: float


def path_to(
    lane_map: LaneMap, config: RebuildConfig, start: LanePoint, distance: float, side: int
) -> LanePath | None:
    """The shortest drive from `start` along its lanes to a point at `distance` [m] from the
    centre on `side` (a point behind the start by less than the tolerance counts as the
    start); None when there is none within config.max_path."""
    samples = lane_samples(lane_map, config)
    index = {lid: k for k, lid in enumerate(samples.lane_ids)}
    at = (samples.side == side) & (np.abs(samples.distance - distance) <= config.tolerance)
    hits: dict[int, np.ndarray] = {}
    for k in np.unique(samples.lane[at]):
        hits[int(k)] = samples.s[at & (samples.lane == k)]
    # Dijkstra over lanes; offset = driving distance from the start to the lane's start.
    offsets = {start.lane_id: -start.s}
    parents: dict[str, str] = {}
    heap = [(-start.s, start.lane_id)]
    found: tuple[float, str, float] | None = None
    while heap:
        offset, lid = heapq.heappop(heap)
        if offset > offsets.get(lid, math.inf) or offset > config.max_path:
            continue
        if found is not None and offset >= found[0]:
            break
        s_hits = hits.get(index.get(lid, -1))
        if s_hits is not None:
            lo = start.s - config.tolerance if lid == start.lane_id else 0.0
            ahead = s_hits[s_hits >= lo]
            if ahead.size:
                s_end = float(ahead.min())
                total = max(offset + s_end, 0.0)
                if found is None or total < found[0]:
                    found = (total, lid, max(s_end, start.s) if lid == start.lane_id else s_end)
        lane = lane_map.lanes[lid]
        for nxt in lane.successors:
            if not lane_map.lanes[nxt].drivable:
                continue
            new = offset + lane.length
            if new < offsets.get(nxt, math.inf):
                offsets[nxt] = new
                parents[nxt] = lid
                heapq.heappush(heap, (new, nxt))
    if found is None or found[0] > config.max_path:
        return None
    total, last, s_end = found
    chain = [last]
    while chain[-1] != start.lane_id:
        chain.append(parents[chain[-1]])
    end = lane_point(lane_map.lanes[last], s_end)
    return LanePath(tuple(reversed(chain)), start, end, total)


def point_beyond(lane_map: LaneMap, point: LanePoint, distance: float) -> LanePoint:
    """The point `distance` [m] further along the lanes from `point`, taking at each lane end
    the successor whose direction changes least; the end of the last lane at a dead end."""
    lane = lane_map.lanes[point.lane_id]
    s = point.s + distance
    while s > lane.length:
        nexts = [lane_map.lanes[n] for n in lane.successors if lane_map.lanes[n].drivable]
        if not nexts:
            return lane_point(lane, lane.length)
        end = lane.shape[-1] - lane.shape[-2]
        here = math.atan2(end[1], end[0])

        def turn(n: Lane, here: float = here) -> float:
            d = n.shape[1] - n.shape[0]
            return abs((math.atan2(d[1], d[0]) - here + math.pi) % (2.0 * math.pi) - math.pi)

        s -= lane.length
        lane = min(nexts, key=turn)
    return lane_point(lane, s)


# ---------------------------------------------------------------------------------------------
# Speed along a path


@dataclass(frozen=True)
class Drive:
    """A drive along a path sampled every sim_dt, T samples.

    Attributes:
        t: (T,) time [s] from 0.
        s: (T,) distance driven [m].
        v: (T,) speed [m/s].
        speed_factor: The speed factor of the drive.
        held: Whether the car brakes to a stop at its final point (even factor 0 would pass
            it).
    """

    t: np.ndarray
    s: np.ndarray
    v: np.ndarray
    speed_factor: float
    held: bool = field(default=False)


def curve_limits(path: ReferencePath, config: RebuildConfig) -> np.ndarray:
    """(K,) speed limit along a path [m/s]: the lane's limit, capped by the curve speed
    sqrt(lateral_accel / |kappa|)."""
    kappa = np.maximum(np.abs(path.curvature), 1.0e-9)
    return np.minimum(path.speed_limit, np.sqrt(config.lateral_accel / kappa))


def braking_envelope(s: np.ndarray, limit: np.ndarray, decel: float) -> np.ndarray:
    """(K,) the largest speed at s (K,) [m] from which every later limit (K,) [m/s] can be
    kept braking at `decel` [m/s^2]."""
    cap = np.array(limit, dtype=float)
    for i in range(cap.size - 2, -1, -1):
        cap[i] = min(cap[i], math.sqrt(cap[i + 1] ** 2 + 2.0 * decel * (s[i + 1] - s[i])))
    return cap


def drive(
    s_path: np.ndarray, limit: np.ndarray, v0: float, factor: float, config: RebuildConfig
) -> Drive:
    """A SUMO-like car on a path from s = 0 at speed v0 [m/s]: it accelerates at config.accel
    towards `factor` times the limit (K,) [m/s] at s_path (K,) [m] and brakes at config.decel
    ahead of lower limits (and down to a lower target no harder)."""
    cap = braking_envelope(s_path, factor * np.asarray(limit, dtype=float), config.decel)
    steps = round(config.horizon / config.sim_dt)
    dt = config.sim_dt
    s = np.zeros(steps + 1)
    v = np.zeros(steps + 1)
    v[0] = v0
    for k in range(steps):
        allowed = float(np.interp(s[k] + v[k] * dt, s_path, cap))
        v_next = max(min(v[k] + config.accel * dt, allowed), v[k] - config.decel * dt, 0.0)
        s[k + 1] = s[k] + 0.5 * (v[k] + v_next) * dt
        v[k + 1] = v_next
    return Drive(np.arange(steps + 1) * dt, s, v, factor)


def braking_stop(v0: float, length: float, config: RebuildConfig) -> Drive:
    """A car braking from v0 [m/s] at the constant deceleration v0^2 / (2 length) that stops
    it after `length` [m], then standing (held)."""
    t = np.arange(round(config.horizon / config.sim_dt) + 1) * config.sim_dt
    decel = v0 * v0 / (2.0 * length) if length > 0.0 else math.inf
    stop = v0 / decel if decel > 0.0 else 0.0
    moving = np.minimum(t, stop)
    s = np.minimum(v0 * moving - 0.5 * decel * moving**2, length) if decel < math.inf else 0 * t
    v = np.maximum(v0 - decel * t, 0.0) if decel < math.inf else 0 * t
    return Drive(t, s, v, 0.0, True)


def drive_to(
    s_path: np.ndarray, limit: np.ndarray, v0: float, length: float, config: RebuildConfig
) -> Drive | None:
    """The drive that covers `length` [m] in config.horizon from v0 [m/s]: the speed factor
    in [0, config.max_speed_factor] that does (bisection; the distance grows with it). When
    even factor 0 (braking at config.decel from the start) goes farther, the car brakes
    harder, to a stop at `length` (braking_stop). None when config.max_speed_factor is too slow."""
    if length <= 1.0e-3 and v0 <= 1.0e-3:
        return braking_stop(0.0, 0.0, config)

    def reach(f: float) -> float:
        return float(drive(s_path, limit, v0, f, config).s[-1])

    if reach(0.0) >= length:
        return braking_stop(v0, length, config)
    low, high = 0.0, config.max_speed_factor
    if reach(high) < length:
        return None
    for _ in range(30):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if reach(mid) < length else (low, mid)
    motion = drive(s_path, limit, v0, 0.5 * (low + high), config)
    return replace(motion, s=np.minimum(motion.s, length))


def future_points(
    lane_map: LaneMap, lane_path: LanePath, v0: float, config: RebuildConfig
) -> np.ndarray | None:
    """Centre positions (horizon / future_dt, 2) [m] at t = future_dt, 2 future_dt, ... of a
    car driving lane_path in config.horizon from speed v0 [m/s]; None when it cannot."""
    steps = round(config.horizon / config.future_dt)
    start = np.array([lane_path.start.x, lane_path.start.y])
    if lane_path.length <= 1.0e-3:
        if v0 > 1.0e-3:
            return None
        return np.repeat(start[None], steps, axis=0)
    path = build_reference_path(lane_map, lane_path.lane_ids)
    s0 = float(path.to_frenet(start)[0])
    ahead = path.s >= s0
    s_path = path.s[ahead] - s0
    limits = curve_limits(path, config)[ahead]
    if s_path.size < 2:
        return None
    motion = drive_to(s_path, limits, v0, lane_path.length, config)
    if motion is None:
        return None
    t = np.arange(1, steps + 1) * config.future_dt
    s = np.interp(t, motion.t, motion.s)
    x, y, _ = path.to_cartesian(s0 + s)
    return np.stack([x, y], axis=-1)


# ---------------------------------------------------------------------------------------------
# Rows to scenes


@dataclass(frozen=True)
class Rebuilt:
    """One row rebuilt: the scenario, or why not.

    Attributes:
        scenario: The one-object scene (object id "o"), None when skipped.
        reason: Why the row was skipped ('' when rebuilt).
    """

    scenario: Scenario | None
    reason: str = ""


def rebuild_row(row: dict[str, float], lane_map: LaneMap, config: RebuildConfig) -> Rebuilt:
    """A row of the authors' CSV (COLUMNS) as a one-object scene (module docstring)."""
    ego_side, ego_bin = int(row["ego_angle"]), int(row["ego_orientation"])
    obj_side, obj_bin = int(row["obj_initial_angle"]), int(row["obj_initial_orientation"])
    sides = {ego_side, obj_side, int(row["goal_angle"]), int(row["obj_final_angle"])}
    if not sides <= set(range(len(SIDES))) or not {ego_bin, obj_bin} <= set(range(4)):
        return Rebuilt(None, "side or heading bin out of range")
    ego = place(lane_map, config, row["ego_distance"], ego_side, ego_bin)
    if ego is None:
        return Rebuilt(None, "ego: no lane at its distance and side")
    goal = path_to(lane_map, config, ego, row["goal_distance"], int(row["goal_angle"]))
    if goal is None or goal.length < 1.0:
        return Rebuilt(None, "goal: not ahead of the ego along its lanes")
    goal_point = point_beyond(lane_map, goal.end, config.goal_beyond)
    obj = place(lane_map, config, row["obj_initial_distance"], obj_side, obj_bin)
    if obj is None:
        return Rebuilt(None, "object: no lane at its distance, side and heading")
    final = path_to(lane_map, config, obj, row["obj_final_distance"], int(row["obj_final_angle"]))
    if final is None:
        return Rebuilt(None, "object: final position not ahead along its lanes")
    points = future_points(lane_map, final, row["obj_initial_speed"], config)
    if points is None:
        return Rebuilt(None, "object: final position out of a car's reach in 10 s")
    ego_box = (np.array(ego.x), np.array(ego.y), np.array(ego.heading), config.length, config.width)
    size = (np.array(config.length), np.array(config.width))
    if bool(
        boxes_overlap(ego_box, (np.array(obj.x), np.array(obj.y), np.array(obj.heading), *size))
    ):
        return Rebuilt(None, "object overlaps the ego")
    data = {
        "map": config.map,
        "ego": {
            "x": ego.x,
            "y": ego.y,
            "heading": ego.heading,
            "speed": row["ego_speed"],
            "goal": {"x": goal_point.x, "y": goal_point.y},
            "length": config.length,
            "width": config.width,
        },
        "objects": [
            {
                "id": "o",
                "class": "vehicle",
                "length": config.length,
                "width": config.width,
                "x": obj.x,
                "y": obj.y,
                "heading": obj.heading,
                "speed": row["obj_initial_speed"],
                "predicted_trajectory": {"dt": config.future_dt, "points": points.tolist()},
            }
        ],
    }
    try:
        return Rebuilt(Scenario.from_dict(data))
    except ScenarioError as e:
        return Rebuilt(None, f"scenario: {e}")


# ---------------------------------------------------------------------------------------------
# Agreement


@dataclass(frozen=True)
class Agreement:
    """How far our labels agree with the authors' on n rows.

    Attributes:
        n: Rows compared.
        relevant_theirs: Rows relevant (> RELEVANT) for the authors.
        relevant_ours: Rows relevant for us.
        relevant_both: Rows relevant for both.
        precision: relevant_both / relevant_ours (NaN when 0/0).
        recall: relevant_both / relevant_theirs.
        f1: Harmonic mean of precision and recall.
        spearman: Spearman rank correlation of the two labels (NaN when one is constant).
        rmse: Root mean square difference [m].
    """

    n: int
    relevant_theirs: int
    relevant_ours: int
    relevant_both: int
    precision: float
    recall: float
    f1: float
    spearman: float
    rmse: float


def agreement(theirs: np.ndarray, ours: np.ndarray) -> Agreement:
    """The agreement of two label vectors (N,) [m]."""
    a = np.asarray(theirs, dtype=float)
    b = np.asarray(ours, dtype=float)
    ra, rb = a > RELEVANT, b > RELEVANT
    both = int(np.sum(ra & rb))
    precision = both / int(rb.sum()) if rb.any() else math.nan
    recall = both / int(ra.sum()) if ra.any() else math.nan
    f1 = 2.0 * both / int(ra.sum() + rb.sum()) if (ra.any() or rb.any()) else math.nan
    if a.size > 1 and np.ptp(a) > 0.0 and np.ptp(b) > 0.0:
        spearman = float(spearmanr(a, b).statistic)
    else:
        spearman = math.nan
    rmse = float(np.sqrt(np.mean((a - b) ** 2))) if a.size else math.nan
    return Agreement(
        int(a.size), int(ra.sum()), int(rb.sum()), both, precision, recall, f1, spearman, rmse
    )


@dataclass(frozen=True)
class Relabelled:
    """The rows of an authors' CSV relabelled, N rows.

    Attributes:
        rows: The rows.
        ours: (N,) our add-one relevance [m], NaN where skipped.
        reasons: (N,) why each row was skipped ('' when rebuilt).
    """

    rows: AuthorsRows
    ours: np.ndarray
    reasons: tuple[str, ...]

    @property
    def rebuilt(self) -> np.ndarray:
        """(N,) whether each row was rebuilt."""
        return np.array([r == "" for r in self.reasons], dtype=bool)


def relabel(rows: AuthorsRows, config: RebuildConfig, progress: bool = False) -> Relabelled:
    """Rebuilds and labels every row (counterfactual.relevance, mode add).

    Raises:
        planner.lanemap.MapError: the map cannot be loaded.
        AuthorsError: the junction is not a three-arm junction of the map.
    """
    from tqdm import tqdm

    from counterfactual.labels import relevance
    from planner.lanemap import load_map

    lane_map = load_map(config.map)
    if config.junction not in lane_map.junctions:
        raise AuthorsError(f"{config.junction!r} is not a junction of map {config.map}")
    junction_sides(lane_map, config.junction)
    ours = np.full(len(rows), math.nan)
    reasons = []
    for i in tqdm(range(len(rows)), disable=not progress, desc="relabel", unit="row"):
        rebuilt = rebuild_row(rows.row(i), lane_map, config)
        reasons.append(rebuilt.reason)
        if rebuilt.scenario is not None:
            ours[i] = relevance(rebuilt.scenario, mode="add")["o"]
    return Relabelled(rows, ours, tuple(reasons))


def agreement_groups(result: Relabelled) -> dict[str, Agreement]:
    """The agreement over all rebuilt rows ("all"), beyond NEAR_CENTRE of the centre, per ego
    side, per object side and heading bin, and per object distance bin (DISTANCE_BINS)."""
    ok = result.rebuilt
    values = result.rows.values
    theirs, ours = values["relevance"], result.ours
    distance = values["obj_initial_distance"]
    groups: dict[str, np.ndarray] = {"all": ok, f"object beyond {NEAR_CENTRE:g} m": ok}
    groups[f"object beyond {NEAR_CENTRE:g} m"] = ok & (distance > NEAR_CENTRE)
    for k, name in enumerate(SIDES):
        groups[f"ego {name}"] = ok & (values["ego_angle"] == k)
    for k, name in enumerate(SIDES):
        for b, heading in enumerate(BINS):
            mask = (
                ok & (values["obj_initial_angle"] == k) & (values["obj_initial_orientation"] == b)
            )
            if mask.any():
                groups[f"object {name}, heading {heading}"] = mask
    for lo, hi in itertools.pairwise(DISTANCE_BINS):
        name = f"object {lo:g}-{hi:g} m" if math.isfinite(hi) else f"object {lo:g}+ m"
        groups[name] = ok & (distance >= lo) & (distance < hi)
    return {name: agreement(theirs[m], ours[m]) for name, m in groups.items()}
