"""Scenarios: the ego state, its goal and the surrounding objects with predicted trajectories.

The JSON format (positions are bounding-box centres [m], headings [rad] with 0 = +x and
counter-clockwise positive, speeds [m/s]):

    {"map": "town01_t",
     "ego": {"x": -2.0, "y": 40.0, "heading": -1.5708, "speed": 13.89,
             "goal": {"x": -2.0, "y": -250.0}, "length": 5.0, "width": 2.1},
     "objects": [{"id": "o1", "class": "vehicle", "length": 5.0, "width": 2.1,
                  "x": -35.0, "y": -2.0, "heading": 0.0, "speed": 8.0,
                  "predicted_trajectory": {"dt": 0.5, "points": [[x, y], ...]}}]}

A predicted trajectory lists future centre positions at t = dt, 2 dt, ...; after its last point
the object stays there. Counterfactual scenes are masked copies (`Scenario.with_objects`).
"""

from __future__ import annotations

import functools
import json
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from planner import _kernels, validation
from planner.validation import Bound

DEFAULT_EGO_LENGTH = 5.0  # [m] the paper's passenger car
DEFAULT_EGO_WIDTH = 2.1  # [m]


def box_corners(x: float, y: float, heading: float, length: float, width: float) -> np.ndarray:
    """(4, 2) corners [m] of an oriented box centred at (x, y) with heading [rad]."""
    c, s = np.cos(heading), np.sin(heading)
    half = np.array([[1, 1], [1, -1], [-1, -1], [-1, 1]]) * [length / 2.0, width / 2.0]
    rot = np.array([[c, -s], [s, c]])
    return half @ rot.T + [x, y]


def boxes_overlap(
    a: tuple[np.ndarray, np.ndarray, np.ndarray, float, float],
    b: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray],
) -> np.ndarray:
    """Whether oriented boxes overlap or touch, element-wise (separating axis theorem, in the
    compiled planner._kernels, the same test as the planner's collision check).

    Args:
        a, b: (x, y, heading, length, width) of the boxes [m, rad], broadcast against each
            other.

    Returns:
        Bool array of the broadcast shape.
    """
    values = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (*a, *b)))
    ax, ay, ah, al, aw, bx, by, bh, bl, bw = (np.ascontiguousarray(v).reshape(-1) for v in values)
    out = np.empty(ax.size, dtype=bool)
    _kernels.overlapping_boxes(ax, ay, ah, al, aw, bx, by, bh, bl, bw, out)
    return out.reshape(values[0].shape)


def interpolate_knots(
    values: np.ndarray, dt: float, t: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Linear interpolation of knot values (N, K+1, ...) at knot times k dt [s], sampled at
    t >= 0 (T,) [s] and holding the last knot; also the segment index (T,) of each sample.

    Returns:
        (N, T, ...) values and (T,) segment indices.
    """
    segments = values.shape[1] - 1
    if segments == 0:
        return np.repeat(values, t.size, axis=1), np.zeros(t.size, dtype=np.intp)
    u = t / dt
    seg = np.minimum(np.floor(u).astype(np.intp), segments - 1)
    w = np.clip(u - seg, 0.0, 1.0).reshape((t.size,) + (1,) * (values.ndim - 2))
    return values[:, seg] * (1.0 - w) + values[:, seg + 1] * w, seg


def segment_headings(knots: np.ndarray, heading0: np.ndarray) -> np.ndarray:
    """Heading (N, K) [rad] of each predicted segment (knot k to k + 1) of knots (N, K+1, 2).

    A segment shorter than 1 cm keeps the previous segment's heading (the first keeps
    heading0 (N,)): objects standing still, and the padding after the last predicted point.
    """
    delta = np.diff(knots, axis=1)
    moving = np.hypot(delta[..., 0], delta[..., 1]) > 1.0e-2
    tangent = np.arctan2(delta[..., 1], delta[..., 0])
    if tangent.shape[1] == 0:
        return tangent
    idx = np.where(moving, np.arange(moving.shape[1]), -1)
    idx = np.maximum.accumulate(idx, axis=1)
    picked = np.take_along_axis(tangent, np.maximum(idx, 0), axis=1)
    return np.where(idx >= 0, picked, heading0[:, None])


OBJECT_CLASSES: tuple[str, ...] = ("vehicle", "truck", "bus", "motorcycle", "bicycle", "pedestrian")
"""The object classes a scenario may name (default 'vehicle'). Every class is planned alike
for now: only an object's box size and predicted trajectory matter."""


class ScenarioError(ValueError):
    """Invalid scenario input; `field` names the offending field (e.g. 'ego.speed')."""

    def __init__(self, field: str, message: str) -> None:
        self.field = field
        super().__init__(f"{field}: {message}")


@dataclass(frozen=True)
class EgoState:
    """The ego vehicle at t = 0 and its goal.

    Attributes:
        x: Centre x [m].
        y: Centre y [m].
        heading: [rad], 0 = +x, counter-clockwise.
        speed: [m/s] >= 0.
        goal_x: Goal x [m].
        goal_y: Goal y [m].
        length: Box length [m].
        width: Box width [m].
        acceleration: Longitudinal acceleration at t = 0 [m/s^2] (0: a fresh plan, as every
            labelled scene has it; in closed loop the previous plan's at the stitching point,
            as Autoware's motion_velocity_smoother takes its initial motion). Every plan starts
            from it; the planner clamps it to the hard limits (LimitsConfig.hard_min_accel,
            hard_max_accel) and skips a limit tier whose limits exclude it.
    """

    x: float
    y: float
    heading: float
    speed: float
    goal_x: float
    goal_y: float
    length: float = DEFAULT_EGO_LENGTH
    width: float = DEFAULT_EGO_WIDTH
    acceleration: float = 0.0

    @property
    def xy(self) -> np.ndarray:
        """(2,) centre [m]."""
        return np.array([self.x, self.y])

    @property
    def goal_xy(self) -> np.ndarray:
        """(2,) goal [m]."""
        return np.array([self.goal_x, self.goal_y])


@dataclass(frozen=True)
class ObjectTracks:
    """Surrounding objects as a struct of arrays, N objects, K predicted points at most.

    Attributes:
        ids: (N,) unique object ids.
        classes: (N,) object classes (e.g. 'vehicle').
        length: (N,) box length [m].
        width: (N,) box width [m].
        x: (N,) centre x at t = 0 [m].
        y: (N,) centre y at t = 0 [m].
        heading: (N,) [rad].
        speed: (N,) [m/s].
        traj_dt: (N,) step of each predicted trajectory [s].
        traj: (N, K, 2) predicted centre positions at t = (k + 1) traj_dt [m]; padded.
        valid: (N, K) which predicted points exist.
    """

    ids: tuple[str, ...] = ()
    classes: tuple[str, ...] = ()
    length: np.ndarray = field(default_factory=lambda: np.zeros(0))
    width: np.ndarray = field(default_factory=lambda: np.zeros(0))
    x: np.ndarray = field(default_factory=lambda: np.zeros(0))
    y: np.ndarray = field(default_factory=lambda: np.zeros(0))
    heading: np.ndarray = field(default_factory=lambda: np.zeros(0))
    speed: np.ndarray = field(default_factory=lambda: np.zeros(0))
    traj_dt: np.ndarray = field(default_factory=lambda: np.zeros(0))
    traj: np.ndarray = field(default_factory=lambda: np.zeros((0, 0, 2)))
    valid: np.ndarray = field(default_factory=lambda: np.zeros((0, 0), dtype=bool))

    def __len__(self) -> int:
        return len(self.ids)

    def subset(self, mask: np.ndarray | Sequence[bool] | Sequence[int]) -> ObjectTracks:
        """A masked copy holding the selected objects (boolean mask or indices)."""
        arr = np.asarray(mask)
        if arr.dtype == bool:
            if arr.shape != (len(self),):
                raise ValueError(f"a mask of {len(self)} booleans expected, got {arr.shape}")
            idx = np.flatnonzero(arr)
        else:
            idx = arr.astype(np.intp).reshape(-1)
        return ObjectTracks(
            ids=tuple(self.ids[i] for i in idx),
            classes=tuple(self.classes[i] for i in idx),
            length=self.length[idx],
            width=self.width[idx],
            x=self.x[idx],
            y=self.y[idx],
            heading=self.heading[idx],
            speed=self.speed[idx],
            traj_dt=self.traj_dt[idx],
            traj=self.traj[idx],
            valid=self.valid[idx],
        )

    def positions_at(self, t: np.ndarray) -> np.ndarray:
        """Centre positions (N, T, 2) [m] at times t (T,) [s], linear between predicted points.

        t = 0 is the current position; after the last valid point an object stays there
        (the valid points are a prefix of each row, as Scenario.from_dict builds them).
        """
        t = np.maximum(np.asarray(t, dtype=float).reshape(-1), 0.0)
        knots = self.knots
        if len(self) and (self.traj_dt == self.traj_dt[0]).all():  # one step for all rows
            return interpolate_knots(knots, float(self.traj_dt[0]), t)[0]
        out = np.empty((len(self), t.size, 2))
        for dt in np.unique(self.traj_dt):
            rows = np.flatnonzero(self.traj_dt == dt)
            out[rows] = interpolate_knots(knots[rows], float(dt), t)[0]
        return out

    @functools.cached_property
    def knots(self) -> np.ndarray:
        """(N, K+1, 2) the current centre, then the predicted points [m], the last valid one
        repeated where a row has fewer (the valid points are a prefix of each row); computed
        once per tracks object, read-only."""
        n = len(self)
        knots = np.concatenate([np.stack([self.x, self.y], axis=-1)[:, None], self.traj], 1)
        count = self.valid.sum(axis=1) if self.valid.size else np.zeros(n, dtype=np.intp)
        held = np.minimum(np.arange(knots.shape[1])[None, :], count[:, None])
        out = np.ascontiguousarray(knots[np.arange(n)[:, None], held])
        out.setflags(write=False)
        return out

    @functools.cached_property
    def kernel_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """knots, heading, length, width and traj_dt as contiguous float64 arrays, as the
        compiled kernels read them (planner.obstacles.occupancy, the planner's collision
        check); computed once per tracks object."""
        arrays = (self.knots, self.heading, self.length, self.width, self.traj_dt)
        knots, heading, length, width, traj_dt = (
            np.ascontiguousarray(a, dtype=float) for a in arrays
        )
        return knots, heading, length, width, traj_dt

    def headings_at(self, positions: np.ndarray) -> np.ndarray:
        """Headings (N, T) [rad] from the tangent of positions (N, T, 2): sample k takes the
        heading of the step k -> k + 1 (the last sample that of the step before it); where an
        object does not move (< 1 cm a step) it keeps its previous heading, starting from
        `heading`."""
        steps = positions.shape[1]
        if steps < 2:
            return np.repeat(np.asarray(self.heading, float)[:, None], steps, axis=1)
        heads = segment_headings(positions, np.asarray(self.heading, float))
        return np.concatenate([heads, heads[:, -1:]], axis=1)


@dataclass(frozen=True)
class Scenario:
    """One scene: a map, the ego and the objects.

    Attributes:
        map: Map name under maps/ or a path to a SUMO .net.xml.
        ego: The ego state and goal.
        objects: The surrounding objects.
    """

    map: str
    ego: EgoState
    objects: ObjectTracks = field(default_factory=ObjectTracks)

    def with_objects(self, mask: np.ndarray | Sequence[bool] | Sequence[int]) -> Scenario:
        """A masked copy keeping only the selected objects (the scene itself is unchanged)."""
        return replace(self, objects=self.objects.subset(mask))

    def empty(self) -> Scenario:
        """The same ego in an empty scene (the counterfactual reference)."""
        return replace(self, objects=ObjectTracks())

    @classmethod
    def load(cls, path: str | Path, check_map: bool = True) -> Scenario:
        """Reads a JSON scenario (ScenarioError on unreadable or invalid input: a file larger
        than validation.MAX_SCENARIO_BYTES, bytes that are not UTF-8, malformed or too deeply
        nested JSON, and everything from_dict rejects)."""
        try:
            with open(path, "rb") as f:
                raw = f.read(validation.MAX_SCENARIO_BYTES + 1)
        except OSError as e:
            raise ScenarioError("file", f"cannot read {path}: {e.strerror}") from None
        except ValueError as e:  # an embedded NUL byte in the path
            raise ScenarioError("file", f"cannot read {path!r}: {e}") from None
        if len(raw) > validation.MAX_SCENARIO_BYTES:
            raise ScenarioError("file", f"larger than {validation.MAX_SCENARIO_BYTES // 2**20} MiB")
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError as e:
            raise ScenarioError("file", f"not UTF-8 text (byte {e.start})") from None
        try:
            data = json.loads(text)
        except json.JSONDecodeError as e:
            raise ScenarioError("json", f"malformed JSON at line {e.lineno}: {e.msg}") from None
        except RecursionError:
            raise ScenarioError("json", "nested too deeply") from None
        except ValueError as e:  # an integer of more than sys.get_int_max_str_digits() digits
            raise ScenarioError("json", " ".join(str(e).split())) from None
        return cls.from_dict(data, check_map=check_map)

    @classmethod
    def from_dict(cls, data: Any, check_map: bool = True) -> Scenario:
        """Parses and validates a scenario dict.

        Args:
            data: The decoded JSON.
            check_map: Also check the map exists, the ego is on a lane along traffic and the
                goal is reachable (needs the map; on by default).

        Raises:
            ScenarioError: naming the first invalid field.
        """
        if not isinstance(data, Mapping):
            raise ScenarioError("scenario", "must be a JSON object")
        _reject_unknown(data, {"map", "ego", "objects"}, "scenario")
        map_name = data.get("map")
        if not isinstance(map_name, str) or not map_name:
            raise ScenarioError("map", "must be a non-empty string")
        if len(map_name) > validation.MAX_MAP_NAME or "\0" in map_name:
            raise ScenarioError(
                "map", f"must be at most {validation.MAX_MAP_NAME} characters, without NUL"
            )
        ego = _parse_ego(_require(data, "ego", "ego"))
        objects = _parse_objects(data.get("objects", []))
        scenario = cls(map=map_name, ego=ego, objects=objects)
        if check_map:
            scenario.check_map()
        return scenario

    def check_map(self) -> None:
        """Checks the map, the ego's lane and the goal's reachability (ScenarioError)."""
        from planner.lanemap import MapError, load_map
        from planner.route import RouteError, find_route

        try:
            lane_map = load_map(self.map)
        except MapError as e:
            raise ScenarioError("map", str(e)) from None
        except OSError as e:  # e.g. a name too long for the file system
            raise ScenarioError("map", f"cannot open {self.map[:80]!r}: {e.strerror}") from None
        check_within(self, lane_map.bounds)
        try:
            find_route(lane_map, self.ego.xy, self.ego.heading, self.ego.goal_xy)
        except RouteError as e:
            raise ScenarioError(e.field, e.message) from None

    def to_dict(self) -> dict[str, Any]:
        """The JSON-ready dict (inverse of from_dict)."""
        ego = self.ego
        objs = []
        o = self.objects
        for i, oid in enumerate(o.ids):
            pts = o.traj[i][o.valid[i]]
            objs.append(
                {
                    "id": oid,
                    "class": o.classes[i],
                    "length": float(o.length[i]),
                    "width": float(o.width[i]),
                    "x": float(o.x[i]),
                    "y": float(o.y[i]),
                    "heading": float(o.heading[i]),
                    "speed": float(o.speed[i]),
                    "predicted_trajectory": {
                        "dt": float(o.traj_dt[i]),
                        "points": [[float(p[0]), float(p[1])] for p in pts],
                    },
                }
            )
        return {
            "map": self.map,
            "ego": {
                "x": ego.x,
                "y": ego.y,
                "heading": ego.heading,
                "speed": ego.speed,
                "goal": {"x": ego.goal_x, "y": ego.goal_y},
                "length": ego.length,
                "width": ego.width,
                # Written only where it is not 0, so that the files of fresh plans stay as
                # they were.
                **({"acceleration": ego.acceleration} if ego.acceleration != 0.0 else {}),
            },
            "objects": objs,
        }


def _require(data: Mapping[str, Any], key: str, name: str) -> Any:
    if key not in data:
        raise ScenarioError(name, "is missing")
    return data[key]


def _reject_unknown(data: Mapping[str, Any], allowed: set[str], name: str) -> None:
    unknown = sorted(set(data) - allowed)
    if unknown:
        raise ScenarioError(f"{name}.{unknown[0]}", "unknown field")


def _number(
    data: Mapping[str, Any], key: str, name: str, bound: Bound, default: float | None = None
) -> float:
    """data[key] as a float within `bound` (planner.validation), else ScenarioError."""
    if key not in data:
        if default is not None:
            return default
        raise ScenarioError(name, "is missing")
    value = data[key]
    message = validation.out_of_range(value, bound)
    if message is not None:
        raise ScenarioError(name, message)
    return float(value)


def check_within(scenario: Scenario, bounds: tuple[float, float, float, float]) -> None:
    """Raises ScenarioError naming the first position (the ego, its goal, an object or a
    predicted point) farther than validation.MAP_MARGIN outside the map's bounds
    (xmin, ymin, xmax, ymax) [m]."""
    margin = validation.MAP_MARGIN
    xmin, ymin, xmax, ymax = bounds
    box = Bound(xmin - margin, xmax + margin, "m", ""), Bound(ymin - margin, ymax + margin, "m", "")

    def check(name: str, x: float, y: float) -> None:
        for axis, value, bound in (("x", x, box[0]), ("y", y, box[1])):
            if validation.out_of_range(value, bound) is not None:
                raise ScenarioError(
                    name,
                    f"{axis} = {value:g} m is more than {margin:g} m outside the map's bounds "
                    f"(allowed {bound.describe()})",
                )

    ego, o = scenario.ego, scenario.objects
    check("ego", ego.x, ego.y)
    check("ego.goal", ego.goal_x, ego.goal_y)
    for i in range(len(o)):
        check(f"objects[{i}]", float(o.x[i]), float(o.y[i]))
    low = np.array([box[0].low, box[1].low])
    high = np.array([box[0].high, box[1].high])
    outside = o.valid & np.any((o.traj < low) | (o.traj > high), axis=-1)
    if outside.any():  # the first in file order, as the loop above
        i, j = (int(k) for k in np.argwhere(outside)[0])
        name = f"objects[{i}].predicted_trajectory.points[{j}]"
        check(name, float(o.traj[i, j, 0]), float(o.traj[i, j, 1]))


def _parse_ego(data: Any) -> EgoState:
    if not isinstance(data, Mapping):
        raise ScenarioError("ego", "must be an object")
    _reject_unknown(
        data, {"x", "y", "heading", "speed", "goal", "length", "width", "acceleration"}, "ego"
    )
    goal = _require(data, "goal", "ego.goal")
    if not isinstance(goal, Mapping):
        raise ScenarioError("ego.goal", "must be an object with x and y")
    _reject_unknown(goal, {"x", "y"}, "ego.goal")
    xy, size = validation.COORDINATE, validation.BOX_SIZE
    return EgoState(
        x=_number(data, "x", "ego.x", xy),
        y=_number(data, "y", "ego.y", xy),
        heading=_number(data, "heading", "ego.heading", validation.HEADING),
        speed=_number(data, "speed", "ego.speed", validation.SPEED),
        goal_x=_number(goal, "x", "ego.goal.x", xy),
        goal_y=_number(goal, "y", "ego.goal.y", xy),
        length=_number(data, "length", "ego.length", size, DEFAULT_EGO_LENGTH),
        width=_number(data, "width", "ego.width", size, DEFAULT_EGO_WIDTH),
        acceleration=_number(
            data, "acceleration", "ego.acceleration", validation.ACCELERATION, 0.0
        ),
    )


_OBJECT_FIELDS = {
    "id",
    "class",
    "length",
    "width",
    "x",
    "y",
    "heading",
    "speed",
    "predicted_trajectory",
}


_OBJECT_BOUNDS = {
    "x": validation.COORDINATE,
    "y": validation.COORDINATE,
    "heading": validation.HEADING,
    "length": validation.BOX_SIZE,
    "width": validation.BOX_SIZE,
    "speed": validation.SPEED,
}


def _parse_objects(data: Any) -> ObjectTracks:
    if not isinstance(data, list):
        raise ScenarioError("objects", "must be a list")
    if len(data) > validation.MAX_OBJECTS:
        raise ScenarioError(
            "objects", f"{len(data)} objects, at most {validation.MAX_OBJECTS} are accepted"
        )
    ids: list[str] = []
    classes: list[str] = []
    scalars: dict[str, list[float]] = {
        k: [] for k in ("length", "width", "x", "y", "heading", "speed", "dt")
    }
    trajs: list[np.ndarray] = []
    for i, obj in enumerate(data):
        name = f"objects[{i}]"
        if not isinstance(obj, Mapping):
            raise ScenarioError(name, "must be an object")
        _reject_unknown(obj, _OBJECT_FIELDS, name)
        oid = _require(obj, "id", f"{name}.id")
        if not isinstance(oid, str) or not oid or len(oid) > validation.MAX_ID_LENGTH:
            raise ScenarioError(
                f"{name}.id",
                f"must be a non-empty string of at most {validation.MAX_ID_LENGTH} characters",
            )
        if oid in ids:
            raise ScenarioError(f"{name}.id", f"duplicate id '{oid}'")
        cls = obj.get("class", "vehicle")
        if cls not in OBJECT_CLASSES:
            raise ScenarioError(
                f"{name}.class", f"must be one of {', '.join(OBJECT_CLASSES)}, got {cls!r}"
            )
        ids.append(oid)
        classes.append(cls)
        for key, bound in _OBJECT_BOUNDS.items():
            scalars[key].append(_number(obj, key, f"{name}.{key}", bound))
        dt, pts = _parse_trajectory(obj.get("predicted_trajectory"), f"{name}.predicted_trajectory")
        scalars["dt"].append(dt)
        trajs.append(pts)
    n = len(ids)
    k = max((t.shape[0] for t in trajs), default=0)
    traj = np.zeros((n, k, 2))
    valid = np.zeros((n, k), dtype=bool)
    for i, pts in enumerate(trajs):
        m = pts.shape[0]
        traj[i, :m] = pts
        traj[i, m:] = pts[-1] if m else 0.0
        valid[i, :m] = True
    arr = {key: np.asarray(v, dtype=float) for key, v in scalars.items()}
    return ObjectTracks(
        ids=tuple(ids),
        classes=tuple(classes),
        length=arr["length"],
        width=arr["width"],
        x=arr["x"],
        y=arr["y"],
        heading=arr["heading"],
        speed=arr["speed"],
        traj_dt=arr["dt"],
        traj=traj,
        valid=valid,
    )


def _parse_trajectory(data: Any, name: str) -> tuple[float, np.ndarray]:
    if data is None:
        raise ScenarioError(name, "is missing")
    if not isinstance(data, Mapping):
        raise ScenarioError(name, "must be an object with dt and points")
    _reject_unknown(data, {"dt", "points"}, name)
    dt = _number(data, "dt", f"{name}.dt", validation.TRAJECTORY_DT)
    points = _require(data, "points", f"{name}.points")
    if not isinstance(points, list):
        raise ScenarioError(f"{name}.points", "must be a list of [x, y] pairs")
    if len(points) > validation.MAX_POINTS:
        raise ScenarioError(
            f"{name}.points", f"{len(points)} points, at most {validation.MAX_POINTS}"
        )
    out = np.empty((len(points), 2))
    xy = validation.COORDINATE
    for j, p in enumerate(points):
        ok = (
            isinstance(p, list | tuple)
            and len(p) == 2
            and all(validation.out_of_range(c, xy) is None for c in p)
        )
        if not ok:
            raise ScenarioError(
                f"{name}.points[{j}]", f"must be a pair of finite numbers [x, y] in {xy.describe()}"
            )
        out[j] = p
    return dt, out
