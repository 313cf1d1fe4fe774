"""The road map: lanes, junctions and their right of way, read from a SUMO ``.net.xml``.

This is the only planner module that talks to SUMO (through ``sumolib``). Everything it returns
is plain numpy and frozen dataclasses, so the rest of the planner never sees SUMO objects.

Coordinates are the network's Cartesian coordinates [m]; headings are radians, 0 along +x,
counter-clockwise positive.
"""

from __future__ import annotations

import functools
import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import numpy as np
import sumolib
from numpy.typing import ArrayLike

from planner import validation

# Edge functions that carry vehicle lanes; crossings, walking areas and macro connectors are
# pedestrian or macroscopic constructs and are left out of the map.
_NORMAL_FUNCTIONS = ("", "normal")
_INTERNAL_FUNCTION = "internal"


class MapError(ValueError):
    """A map cannot be found or read, or a lane id is unknown. The message is one line."""

    def __init__(self, message: str) -> None:
        super().__init__(" ".join(str(message).split()))


def _read_only(array: np.ndarray) -> np.ndarray:
    array.setflags(write=False)
    return array


@dataclass(frozen=True, eq=False)
class Lane:
    """A lane's centre line and attributes.

    Attributes:
        id: SUMO lane id, e.g. ``'top_in_0'`` or ``':C_1_0'``.
        edge_id: Id of the edge the lane belongs to.
        shape: (K, 2) centre line [m] in driving direction, K >= 2.
        width: Lane width [m].
        speed_limit: Speed limit [m/s].
        length: Length of the centre-line polyline [m] (may differ slightly from SUMO's
            ``length`` attribute, which can be set by hand).
        is_internal: Whether the lane lies inside a junction.
        junction_id: For internal lanes the id of the junction they cross (``'C'``), also for
            the second part of a connection split at an internal wait point; None for normal
            lanes.
        link_state: Right of way of the connection this internal lane belongs to (the ``state``
            of the connection row whose ``via`` is this lane: ``'M'`` major, ``'m'`` minor,
            ``'s'`` stop, ``'='`` all-way stop, ``'w'`` zipper, ...); None for normal lanes.
        link_index: Index of that link in its junction's request list, shared by all parts of
            a split connection; None for normal lanes or when the junction has no link list.
        foe_lanes: Internal lane ids of the links that are foes of this one, in file order:
            all parts of every link the junction's ``<request foes=...>`` or the ``intLanes``
            of an internal wait point on this link name, made symmetric (if A is a foe of B,
            B is a foe of A); all parts of a split link share them; empty for normal lanes.
        successors: Next lanes in driving direction: a normal lane leads to the internal lane
            of each of its connections (or straight to the target lane of a connection without
            an internal lane); an internal lane leads to the next internal part or to the
            destination normal lane.
        predecessors: Lanes that have this lane as a successor.
        drivable: Whether passenger cars may use the lane (SUMO vehicle class ``passenger``).
    """

    id: str
    edge_id: str
    shape: np.ndarray
    width: float
    speed_limit: float
    length: float
    is_internal: bool
    junction_id: str | None
    link_state: str | None
    link_index: int | None
    foe_lanes: tuple[str, ...]
    successors: tuple[str, ...]
    predecessors: tuple[str, ...]
    drivable: bool = True

    def __post_init__(self) -> None:
        shape = np.array(self.shape, dtype=float)
        if shape.ndim != 2 or shape.shape[1] != 2 or shape.shape[0] < 2:
            raise MapError(f"lane {self.id!r}: shape must be (K >= 2, 2), got {shape.shape}")
        if not np.all(np.abs(shape) <= validation.COORDINATE.high):  # False for NaN
            raise MapError(
                f"lane {self.id!r}: shape must be finite, in {validation.COORDINATE.describe()}"
            )
        for name, value, bound in (
            ("speed", self.speed_limit, validation.LANE_SPEED),
            ("width", self.width, validation.LANE_WIDTH),
        ):
            message = validation.out_of_range(value, bound)
            if message is not None:
                raise MapError(f"lane {self.id!r}: {name} {message}")
        object.__setattr__(self, "shape", _read_only(shape))


@dataclass(frozen=True, eq=False)
class Junction:
    """A junction (SUMO node) of the map.

    Attributes:
        id: SUMO junction id.
        center: (2,) junction position [m].
        shape: (M, 2) outline polygon [m]; M may be 0 when the net has no shape for it.
        type: SUMO junction type, e.g. ``'priority'``, ``'traffic_light'``, ``'dead_end'``.
        incoming_lanes: Ids of the lanes ending at the junction (SUMO ``incLanes``).
        internal_lanes: Ids of all internal lanes crossing the junction, including the
            second parts of connections split at an internal wait point, in file order.
    """

    id: str
    center: np.ndarray
    shape: np.ndarray
    type: str
    incoming_lanes: tuple[str, ...]
    internal_lanes: tuple[str, ...]

    def __post_init__(self) -> None:
        center = np.array(self.center, dtype=float).reshape(2)
        shape = np.array(self.shape, dtype=float).reshape(-1, 2)
        if not (
            np.all(np.abs(center) <= validation.COORDINATE.high)
            and np.all(np.abs(shape) <= validation.COORDINATE.high)
        ):  # False for NaN
            raise MapError(
                f"junction {self.id!r}: position and shape must be finite, in "
                f"{validation.COORDINATE.describe()}"
            )
        object.__setattr__(self, "center", _read_only(center))
        object.__setattr__(self, "shape", _read_only(shape))


@dataclass(frozen=True)
class LaneMatch:
    """A query point's projection onto one lane.

    Attributes:
        lane_id: Id of the lane.
        distance: Distance from the query point to the lane's centre line [m].
        s: Arc length of the projection along the lane [m], in [0, lane length].
        heading: Lane direction at the projection [rad].
    """

    lane_id: str
    distance: float
    s: float
    heading: float


@dataclass(frozen=True, eq=False)
class LaneMap:
    """A road network: lanes and junctions by id, with a vectorised nearest-lane query.

    Build it with :func:`load_map`. The lanes' centre-line segments are stacked once at
    construction so that :meth:`nearest_lanes` is one vectorised pass over all segments.

    Attributes:
        path: The ``.net.xml`` file the map was read from.
        lanes: Lanes by id, normal and internal, in file order.
        junctions: Real junctions by id (``'priority'``, ``'traffic_light'``, ``'dead_end'``,
            ...); SUMO's internal wait-point junctions are not included.
    """

    path: Path
    lanes: Mapping[str, Lane]
    junctions: Mapping[str, Junction]
    # Derived segment arrays, S segments over all lanes, grouped by lane in ``_lane_order``.
    _lane_order: tuple[str, ...] = field(init=False, repr=False)
    _lane_first_segment: np.ndarray = field(init=False, repr=False)  # (L,) int
    _segment_start: np.ndarray = field(init=False, repr=False)  # (S, 2) [m]
    _segment_vector: np.ndarray = field(init=False, repr=False)  # (S, 2) [m]
    _segment_length_sq: np.ndarray = field(init=False, repr=False)  # (S,) [m^2]
    _segment_length: np.ndarray = field(init=False, repr=False)  # (S,) [m]
    _segment_s0: np.ndarray = field(init=False, repr=False)  # (S,) [m] s at segment start
    _segment_heading: np.ndarray = field(init=False, repr=False)  # (S,) [rad]
    _segment_nonzero: np.ndarray = field(init=False, repr=False)  # (S,) bool: length > 0
    _lane_end_segment: np.ndarray = field(init=False, repr=False)  # (L,) int, exclusive

    def __post_init__(self) -> None:
        object.__setattr__(self, "lanes", MappingProxyType(dict(self.lanes)))
        object.__setattr__(self, "junctions", MappingProxyType(dict(self.junctions)))
        order = tuple(self.lanes)
        starts, vectors, s0s, first = [], [], [], []
        count = 0
        for lane_id in order:
            shape = self.lanes[lane_id].shape
            vec = np.diff(shape, axis=0)
            seg_len = np.hypot(vec[:, 0], vec[:, 1])
            keep = seg_len > 1e-9
            if not keep.any():  # a degenerate lane: keep one zero-length segment
                keep[0] = True
            cum = np.concatenate([[0.0], np.cumsum(seg_len)])[:-1]
            starts.append(shape[:-1][keep])
            vectors.append(vec[keep])
            s0s.append(cum[keep])
            first.append(count)
            count += int(keep.sum())
        if order:
            start = np.concatenate(starts)
            vector = np.concatenate(vectors)
            s0 = np.concatenate(s0s)
        else:
            start = vector = np.zeros((0, 2))
            s0 = np.zeros(0)
        length_sq = np.einsum("ij,ij->i", vector, vector)
        object.__setattr__(self, "_lane_order", order)
        object.__setattr__(self, "_lane_first_segment", np.asarray(first, dtype=np.intp))
        object.__setattr__(self, "_segment_start", start)
        object.__setattr__(self, "_segment_vector", vector)
        object.__setattr__(self, "_segment_length_sq", length_sq)
        object.__setattr__(self, "_segment_length", np.sqrt(length_sq))
        object.__setattr__(self, "_segment_s0", s0)
        object.__setattr__(self, "_segment_heading", np.arctan2(vector[:, 1], vector[:, 0]))
        object.__setattr__(self, "_segment_nonzero", length_sq > 0.0)
        ends = np.append(np.asarray(first, dtype=np.intp)[1:], len(length_sq))
        object.__setattr__(self, "_lane_end_segment", ends.astype(np.intp))

    def lane(self, lane_id: str) -> Lane:
        """Returns the lane with id ``lane_id``.

        Raises:
            MapError: If the map has no such lane.
        """
        try:
            return self.lanes[lane_id]
        except KeyError:
            raise MapError(f"unknown lane {lane_id!r} in map {self.path.name}") from None

    @property
    def bounds(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) [m] of all lane centre lines and junction outlines."""
        shapes = [lane.shape for lane in self.lanes.values()]
        shapes += [j.shape for j in self.junctions.values() if len(j.shape)]
        shapes += [j.center[None, :] for j in self.junctions.values()]
        if not shapes:
            raise MapError(f"map {self.path.name} is empty")
        points = np.concatenate(shapes)
        xmin, ymin = points.min(axis=0)
        xmax, ymax = points.max(axis=0)
        return float(xmin), float(ymin), float(xmax), float(ymax)

    def nearest_lanes(self, xy: ArrayLike, max_distance: float) -> list[LaneMatch]:
        """All lanes, normal and internal, whose centre line passes within ``max_distance``.

        Args:
            xy: (2,) query point [m].
            max_distance: Search radius [m].

        Returns:
            One match per lane, sorted by distance (ties in map order).
        """
        point = np.asarray(xy, dtype=float).reshape(2)
        if not self._lane_order:
            return []
        rel = point - self._segment_start  # (S, 2)
        dot = np.einsum("ij,ij->i", rel, self._segment_vector)
        # Zero-length segments (length_sq 0, dot 0) project to their start, t = 0.
        t = np.divide(
            dot, self._segment_length_sq, out=np.zeros_like(dot), where=self._segment_nonzero
        )
        np.minimum(np.maximum(t, 0.0, out=t), 1.0, out=t)
        offset = rel - t[:, None] * self._segment_vector
        dist = np.hypot(offset[:, 0], offset[:, 1])  # (S,)
        lane_dist = np.minimum.reduceat(dist, self._lane_first_segment)  # (L,)
        hits = np.flatnonzero(lane_dist <= max_distance)
        hits = hits[np.argsort(lane_dist[hits], kind="stable")]
        ends = self._lane_end_segment
        matches = []
        for i in hits:
            first, end = self._lane_first_segment[i], ends[i]
            k = first + int(np.argmin(dist[first:end]))
            matches.append(
                LaneMatch(
                    lane_id=self._lane_order[i],
                    distance=float(dist[k]),
                    s=float(self._segment_s0[k] + t[k] * self._segment_length[k]),
                    heading=float(self._segment_heading[k]),
                )
            )
        return matches


def nearest_junction(lane_map: LaneMap, xy: ArrayLike) -> Junction:
    """The junction whose centre is nearest to a point, dead ends left out.

    E.g. the relevance paper's T on CARLA's Town01, at (336.7, 197.0) in the authors' SUMO
    coordinates, is junction '278' (centre (331.3, 196.5)) of a netconvert import
    (planner.maps).

    Args:
        xy: (2,) point [m].

    Raises:
        MapError: the map has no junction other than dead ends.
    """
    point = np.asarray(xy, dtype=float).reshape(2)
    junctions = [j for j in lane_map.junctions.values() if j.type != "dead_end"]
    if not junctions:
        raise MapError(f"map {lane_map.path.name} has no junction")
    return min(junctions, key=lambda j: float(np.hypot(*(j.center - point))))


def _repo_root() -> Path:
    return Path(__file__).resolve().parents[2]


def _maps_dir() -> Path:
    override = os.environ.get("RELEVANCE_MAPS_DIR")
    return Path(override).expanduser() if override else _repo_root() / "maps"


def resolve_map_path(name_or_path: str | Path) -> Path:
    """Finds a map's ``.net.xml`` file.

    Args:
        name_or_path: Either a map name, i.e. a folder under the maps folder
            (``'town01_t'`` -> ``<maps>/town01_t/town01_t.net.xml``), or a path to a
            ``.net.xml`` file, or a path to a folder holding exactly one ``.net.xml``. The maps
            folder is ``<repo>/maps`` unless the environment variable ``RELEVANCE_MAPS_DIR``
            names another.

    Returns:
        The resolved, absolute path of the net file.

    Raises:
        MapError: ``unknown map '<name>': ...`` when no such file exists.
    """
    text = str(name_or_path)
    maps_dir = _maps_dir()
    looks_like_name = (
        not isinstance(name_or_path, Path)
        and text != ""
        and "/" not in text
        and os.sep not in text
        and not text.endswith(".xml")
    )
    if looks_like_name:
        candidate = maps_dir / text / f"{text}.net.xml"
        if candidate.is_file():
            return candidate.resolve()
    path = Path(text).expanduser()
    if path.is_file():
        return path.resolve()
    if path.is_dir() and text != "":
        nets = sorted(path.glob("*.net.xml"))
        if len(nets) == 1:
            return nets[0].resolve()
    available = sorted(p.name for p in maps_dir.glob("*/") if (p / f"{p.name}.net.xml").is_file())
    raise MapError(
        f"unknown map {text!r}: neither a map name in {maps_dir} "
        f"(available: {', '.join(available) or 'none'}) nor a .net.xml file"
    )


def load_map(name_or_path: str | Path) -> LaneMap:
    """Loads a map by name or path (see :func:`resolve_map_path`), once per process.

    Args:
        name_or_path: Map name or path to a ``.net.xml`` file.

    Returns:
        The map; the same object for every call that resolves to the same file.

    Raises:
        MapError: If the map cannot be found or read.
    """
    key = (str(name_or_path), os.environ.get("RELEVANCE_MAPS_DIR"), os.getcwd())
    cached = _by_name.get(key)
    if cached is None:
        cached = _load_map_cached(resolve_map_path(name_or_path))
        _by_name[key] = cached
    return cached


# (Name, maps folder, working directory) -> map: the planner asks for the same name every
# plan, and resolving it touches the file system.
_by_name: dict[tuple[str, str | None, str], LaneMap] = {}


@functools.cache
def _load_map_cached(path: Path) -> LaneMap:
    try:
        net = sumolib.net.readNet(str(path), withInternal=True)
        junction_rows = list(sumolib.xml.parse(str(path), "junction"))
    except Exception as exc:  # sumolib raises SAX/ElementTree errors, KeyError, ...
        raise MapError(f"cannot read map {path}: {type(exc).__name__}: {exc}") from exc
    try:
        return _build_map(path, net, junction_rows)
    except MapError:
        raise
    except (ValueError, TypeError, AttributeError, KeyError, IndexError) as exc:  # damaged rows
        raise MapError(f"cannot read map {path}: {type(exc).__name__}: {exc}") from exc


def _polyline_length(shape: np.ndarray) -> float:
    return float(np.hypot(*np.diff(shape, axis=0).T).sum())


def _words(value: Any) -> list[str]:
    return str(value).split() if value else []


def _dedupe(ids: Iterable[str]) -> tuple[str, ...]:
    return tuple(dict.fromkeys(ids))


def _foe_links(foes: str) -> list[int]:
    """Link indices marked in a SUMO ``foes``/``response`` bit string (link 0 is rightmost)."""
    return [j for j, bit in enumerate(reversed(foes)) if bit == "1"]


def _link_chains(
    sumo_lanes: Mapping[str, Any],
) -> tuple[dict[str, tuple[str, ...]], dict[str, str]]:
    """Each connection from a normal lane is one link through a junction.

    Returns:
        For every internal lane, the chain of internal lanes of its link (two parts when the
        connection is split at an internal wait point), and the id of the junction it crosses.
    """
    chain_of: dict[str, tuple[str, ...]] = {}
    junction_of: dict[str, str] = {}
    for sumo_lane in sumo_lanes.values():
        if sumo_lane.getEdge().getFunction() == _INTERNAL_FUNCTION:
            continue
        for conn in sumo_lane.getOutgoing():
            chain = [conn.getViaLaneID()]
            while chain[-1] in sumo_lanes:
                vias = [c.getViaLaneID() for c in sumo_lanes[chain[-1]].getOutgoing()]
                vias = [v for v in vias if v and v not in chain]
                if not vias:
                    break
                chain.append(vias[0])
            chain = [lane_id for lane_id in chain if lane_id in sumo_lanes]
            for lane_id in chain:
                chain_of[lane_id] = tuple(chain)
                junction_of[lane_id] = conn.getFrom().getToNode().getID()
    return chain_of, junction_of


def _links_and_foes(
    junction_rows: list[Any], chain_of: Mapping[str, tuple[str, ...]], lane_order: list[str]
) -> tuple[dict[str, int], dict[str, list[str]]]:
    """Link indices and foe lanes of the internal lanes.

    A junction's ``intLanes[i]`` is the internal lane (the last part, when split) of link i,
    and its ``<request index=i foes=...>`` marks the foe links. An internal wait point's
    ``intLanes`` are the lanes it must see clear. Foes are related link to link (a link is
    the tuple of its parts) and made symmetric, since a wait point may name lanes whose own
    request row does not name it back.

    Returns:
        Link index by internal lane id, and foe lane ids (in ``lane_order``) by lane id.
    """

    def link_of(lane_id: str) -> tuple[str, ...]:
        return chain_of.get(lane_id, (lane_id,))

    link_index: dict[str, int] = {}
    foe_links: dict[tuple[str, ...], set[tuple[str, ...]]] = {}

    def add_foes(link: tuple[str, ...], others: Iterable[tuple[str, ...]]) -> None:
        for other in others:
            if other != link:
                foe_links.setdefault(link, set()).add(other)
                foe_links.setdefault(other, set()).add(link)

    wait_points = {row.id: _words(row.intLanes) for row in junction_rows if row.type == "internal"}
    for row in junction_rows:
        if row.type == "internal":
            continue
        links = [link_of(lane_id) for lane_id in _words(row.intLanes)]
        for i, link in enumerate(links):
            for lane_id in link:
                link_index[lane_id] = i
        for request in row.request or []:
            i = int(request.index)
            if i < len(links):
                add_foes(links[i], [links[j] for j in _foe_links(request.foes) if j < len(links)])
    for link in set(chain_of.values()):
        for part in link:
            add_foes(link, [link_of(foe) for foe in wait_points.get(part, [])])

    order = {lane_id: k for k, lane_id in enumerate(lane_order)}
    foes: dict[str, list[str]] = {}
    for link, others in foe_links.items():
        ids = [lane_id for other in others for lane_id in other if lane_id in order]
        ids.sort(key=order.__getitem__)
        for lane_id in link:
            foes[lane_id] = ids
    return link_index, foes


def _build_map(path: Path, net: Any, junction_rows: list[Any]) -> LaneMap:
    """Turns a sumolib net and the raw ``<junction>`` rows into a :class:`LaneMap`."""
    sumo_lanes: dict[str, Any] = {}
    for edge in net.getEdges(withInternal=True):
        if edge.getFunction() in (*_NORMAL_FUNCTIONS, _INTERNAL_FUNCTION):
            for sumo_lane in edge.getLanes():
                sumo_lanes[sumo_lane.getID()] = sumo_lane

    # Successors, and the state of the connection that runs through each internal lane.
    successors: dict[str, list[str]] = {lane_id: [] for lane_id in sumo_lanes}
    via_state: dict[str, str] = {}
    for lane_id, sumo_lane in sumo_lanes.items():
        for conn in sumo_lane.getOutgoing():
            via = conn.getViaLaneID()
            nxt = via or conn.getToLane().getID()
            if nxt in sumo_lanes:
                successors[lane_id].append(nxt)
            if via:
                via_state[via] = conn.getState()

    chain_of, junction_of = _link_chains(sumo_lanes)
    real_rows = [row for row in junction_rows if row.type != "internal"]
    link_index, foes = _links_and_foes(junction_rows, chain_of, list(sumo_lanes))

    predecessors: dict[str, list[str]] = {lane_id: [] for lane_id in sumo_lanes}
    for lane_id, nexts in successors.items():
        for nxt in nexts:
            predecessors[nxt].append(lane_id)

    lanes: dict[str, Lane] = {}
    for lane_id, sumo_lane in sumo_lanes.items():
        edge = sumo_lane.getEdge()
        internal = edge.getFunction() == _INTERNAL_FUNCTION
        shape: np.ndarray = np.asarray([p[:2] for p in sumo_lane.getShape()], dtype=float)
        shape = shape.reshape(-1, 2)
        if len(shape) == 1:
            shape = np.repeat(shape, 2, axis=0)
        lanes[lane_id] = Lane(
            id=lane_id,
            edge_id=edge.getID(),
            shape=shape,
            width=float(sumo_lane.getWidth()),
            speed_limit=float(sumo_lane.getSpeed()),
            length=_polyline_length(shape),
            is_internal=internal,
            junction_id=(junction_of.get(lane_id) or edge.getToNode().getID())
            if internal
            else None,
            link_state=via_state.get(lane_id) if internal else None,
            link_index=link_index.get(lane_id) if internal else None,
            foe_lanes=_dedupe(foes.get(lane_id, [])) if internal else (),
            successors=_dedupe(successors[lane_id]),
            predecessors=_dedupe(predecessors[lane_id]),
            drivable=bool(sumo_lane.allows("passenger")),
        )

    junctions: dict[str, Junction] = {}
    for row in real_rows:
        coords = [tuple(map(float, p.split(",")))[:2] for p in _words(row.shape)]
        junctions[row.id] = Junction(
            id=row.id,
            center=np.array([float(row.x), float(row.y)]),
            shape=np.asarray(coords, dtype=float).reshape(-1, 2),
            type=str(row.type),
            incoming_lanes=tuple(_words(row.incLanes)),
            internal_lanes=tuple(
                lane.id
                for lane in lanes.values()
                if lane.is_internal and lane.junction_id == row.id
            ),
        )
    return LaneMap(path=path, lanes=lanes, junctions=junctions)
