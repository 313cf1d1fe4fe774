"""A route's reference path and the Frenet frame along it.

The reference path is the route's lane centre lines joined and resampled at a uniform arc-length
step. Its frame has a continuous normal: the heading is interpolated linearly between samples,
and :meth:`ReferencePath.to_frenet` projects along that interpolated normal, so that
``to_cartesian(*to_frenet(p))`` returns ``p`` to rounding error also on curves.

Numpy plus scipy (a distance transform for the nearest-sample lookup grid); the
per-point projection runs in the compiled ``planner._kernels`` (a loop of a few hundred points,
which numpy ran as some 60 calls). The map is only read in :func:`build_reference_path`, which
imports no SUMO code.
"""

from __future__ import annotations

import bisect
import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike
from scipy.ndimage import distance_transform_edt

from planner import _kernels

if TYPE_CHECKING:
    from planner.lanemap import LaneMap

_GRID_MARGIN = 50.0  # [m] the lookup grid covers the path's bounding box plus this margin
_GRID_MAX_CELLS = 250_000  # the cell size grows beyond 1 m when the grid would be larger


def _wrap(angle: np.ndarray) -> np.ndarray:
    """Angles [rad] wrapped to [-pi, pi)."""
    return np.asarray((angle + math.pi) % (2.0 * math.pi) - math.pi)


def _read_only(array: np.ndarray) -> np.ndarray:
    array.setflags(write=False)
    return array


class _NearestSample:
    """Approximate nearest path sample for query points, built on first use.

    Near the path a grid lookup (each cell holds the sample of the nearest occupied cell, by a
    Euclidean distance transform); points outside the grid get -1, for which
    :meth:`ReferencePath.to_frenet` finds the nearest sample exactly (a scan of the blocks of
    samples whose bounding box is near enough). The result is only the starting guess of
    the projection, which then walks to the exact segment.
    """

    def __init__(self, points: np.ndarray, ds: float) -> None:
        self._points = points  # (K, 2) [m]
        self._ds = ds
        self._grid: np.ndarray | None = None  # (NX, NY) int32 sample index per cell
        self._origin = np.zeros(2)  # [m] lower-left corner of the grid
        self._cell = 1.0  # [m]

    def _build_grid(self) -> np.ndarray:
        low = self._points.min(axis=0) - _GRID_MARGIN
        extent = self._points.max(axis=0) + _GRID_MARGIN - low
        cell = max(1.0, 2.0 * self._ds, math.sqrt(extent[0] * extent[1] / _GRID_MAX_CELLS))
        size = np.floor(extent / cell).astype(np.intp) + 1
        cells = np.floor((self._points - low) / cell).astype(np.intp)
        owner = np.zeros(tuple(size), dtype=np.int32)
        owner[cells[:, 0], cells[:, 1]] = np.arange(len(self._points), dtype=np.int32)
        empty = np.ones(tuple(size), dtype=bool)
        empty[cells[:, 0], cells[:, 1]] = False
        nearest = distance_transform_edt(empty, return_distances=False, return_indices=True)
        self._origin, self._cell = low, cell
        return np.ascontiguousarray(owner[nearest[0], nearest[1]], dtype=np.int32)

    def _grid_args(self) -> tuple[np.ndarray, int, int, float, float, float]:
        """The lookup grid (built on first use) as the kernels take it: the (NX, NY) int32
        array, NX, NY, the origin x, y [m] and the cell size [m]."""
        if self._grid is None:
            self._grid = self._build_grid()
        nx, ny = self._grid.shape
        return self._grid, nx, ny, float(self._origin[0]), float(self._origin[1]), self._cell

    def samples(self, px: np.ndarray, py: np.ndarray) -> np.ndarray:
        """(N,) int64 sample index of each point's grid cell, -1 outside the grid, for
        contiguous float64 coordinates px, py (N,) [m]."""
        out = np.empty(px.size, dtype=np.int64)
        _kernels.grid_samples(*self._grid_args(), px, py, out)
        return out


@dataclass(frozen=True, eq=False)
class ReferencePath:
    """The route's centre line resampled at a uniform arc-length step.

    Build it with :func:`build_reference_path`. Arrays are read-only (paths are cached and
    shared). The frame between samples interpolates position and heading linearly, so the
    normal turns continuously and every point within the turn radius has one (s, d). The
    first :meth:`to_frenet` call builds a lookup grid (at most 1 MB) kept with the path.

    Attributes:
        s: (K,) arc length from the start of the first route lane [m], uniform step ``ds``,
            K >= 2.
        x: (K,) x [m].
        y: (K,) y [m].
        heading: (K,) path direction [rad] in [-pi, pi), from central differences of the
            resampled points.
        curvature: (K,) signed curvature [1/m], left positive: d(heading)/ds smoothed with a
            Gaussian (the lanes' polylines have kinks at every vertex).
        speed_limit: (K,) speed limit of the lane each sample lies on [m/s].
        lane_index: (K,) int index into ``lane_ids`` of the lane each sample lies on.
        lane_ids: The route's lane ids, L of them.
        lane_start_s: (L,) s where each route lane starts [m].
        lane_speed_limit: (L,) speed limit of each route lane [m/s] (also of lanes shorter
            than ``ds`` that hold no sample).
        ds: Sample spacing [m] (the requested step, shrunk so the samples span the path).
    """

    s: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    curvature: np.ndarray
    speed_limit: np.ndarray
    lane_index: np.ndarray
    lane_ids: tuple[str, ...]
    lane_start_s: np.ndarray
    lane_speed_limit: np.ndarray
    ds: float
    # Derived: unwrapped heading (K,) [rad]; per segment (K-1,): chord vector [m], its inverse
    # squared length [1/m^2] and heading change [rad]; the nearest-sample lookup; the lanes'
    # start s as floats (for bisect).
    _heading_unwrapped: np.ndarray = field(init=False, repr=False)
    _chord_x: np.ndarray = field(init=False, repr=False)
    _chord_y: np.ndarray = field(init=False, repr=False)
    _chord_inv_sq: np.ndarray = field(init=False, repr=False)
    _turn: np.ndarray = field(init=False, repr=False)
    _nearest: _NearestSample = field(init=False, repr=False)
    _lane_starts: tuple[float, ...] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        arrays = {
            name: np.array(getattr(self, name), dtype=float)
            for name in ("s", "x", "y", "heading", "curvature", "speed_limit")
        }
        lane_index = np.array(self.lane_index, dtype=np.int64)
        lane_start_s = np.array(self.lane_start_s, dtype=float).reshape(-1)
        lane_speed_limit = np.array(self.lane_speed_limit, dtype=float).reshape(-1)
        k = arrays["s"].shape
        if len(k) != 1 or k[0] < 2:
            raise ValueError(f"reference path needs (K >= 2,) samples, got s of shape {k}")
        for name, array in [*arrays.items(), ("lane_index", lane_index)]:
            if array.shape != k:
                raise ValueError(f"reference path: {name} has shape {array.shape}, expected {k}")
        step = np.diff(arrays["s"])
        if not (self.ds > 0.0 and np.allclose(step, self.ds, rtol=1e-9, atol=1e-9)):
            raise ValueError(f"reference path: s must increase in uniform steps of ds={self.ds}")
        if lane_start_s.shape != (len(self.lane_ids),) or lane_speed_limit.shape != (
            len(self.lane_ids),
        ):
            raise ValueError(
                "reference path: lane_start_s and lane_speed_limit need one entry per lane id"
            )
        arrays["heading"] = _wrap(arrays["heading"])
        for name, array in arrays.items():
            object.__setattr__(self, name, _read_only(array))
        object.__setattr__(self, "lane_index", _read_only(lane_index))
        object.__setattr__(self, "lane_start_s", _read_only(lane_start_s))
        object.__setattr__(self, "lane_speed_limit", _read_only(lane_speed_limit))
        object.__setattr__(self, "lane_ids", tuple(self.lane_ids))
        object.__setattr__(self, "ds", float(self.ds))
        heading = np.unwrap(arrays["heading"])
        points = np.stack([arrays["x"], arrays["y"]], axis=-1)
        chord = np.diff(points, axis=0)
        object.__setattr__(self, "_heading_unwrapped", _read_only(heading))
        object.__setattr__(self, "_chord_x", _read_only(chord[:, 0].copy()))
        object.__setattr__(self, "_chord_y", _read_only(chord[:, 1].copy()))
        object.__setattr__(self, "_chord_inv_sq", _read_only(1.0 / np.sum(chord**2, axis=1)))
        object.__setattr__(self, "_turn", _read_only(np.diff(heading)))
        object.__setattr__(self, "_nearest", _NearestSample(points, self.ds))
        object.__setattr__(self, "_lane_starts", tuple(lane_start_s.tolist()))

    @property
    def unwrapped_heading(self) -> np.ndarray:
        """(K,) the heading [rad] unwrapped along the path (continuous; what the frame
        interpolates)."""
        return self._heading_unwrapped

    def lane_at(self, s: float) -> int:
        """Index into ``lane_ids`` of the route lane containing arc length ``s`` [m] (the
        first lane before the path, the last after it)."""
        index = bisect.bisect_right(self._lane_starts, s) - 1
        return min(max(index, 0), len(self.lane_ids) - 1)

    @property
    def length(self) -> float:
        """Path length [m]."""
        return float(self.s[-1] - self.s[0])

    def to_cartesian(
        self, s: ArrayLike, d: ArrayLike = 0.0
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Cartesian position and path heading at Frenet coordinates.

        Position and heading are interpolated linearly between samples (heading unwrapped);
        beyond the ends the path continues straight along its end tangents; NaN gives NaN.
        (The loop runs in the compiled ``planner._kernels``.)

        Args:
            s: (...) arc length [m].
            d: (...) lateral offset [m], positive to the left; broadcast against ``s``.

        Returns:
            x (...) [m], y (...) [m], and the path heading at ``s`` (...) [rad] in [-pi, pi).
        """
        s_in, d_in = np.broadcast_arrays(np.asarray(s, dtype=float), np.asarray(d, dtype=float))
        shape = s_in.shape
        s_arr = np.ascontiguousarray(s_in).reshape(-1)
        d_arr = np.ascontiguousarray(d_in).reshape(-1)
        x, y, heading = np.empty(s_arr.size), np.empty(s_arr.size), np.empty(s_arr.size)
        _kernels.path_points(*self.cartesian_arrays(), s_arr, d_arr, x, y, heading)
        return x.reshape(shape), y.reshape(shape), heading.reshape(shape)

    def cartesian_arrays(
        self,
    ) -> tuple[
        np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, float
    ]:
        """What the compiled kernels that map Frenet coordinates back read of the path
        (planner._kernels.path_points, trajectory_points): s, x, y and the unwrapped heading
        (K,), the chords and the heading's turn (K-1,), the spacing ds."""
        return (
            self.s,
            self.x,
            self.y,
            self._heading_unwrapped,
            self._chord_x,
            self._chord_y,
            self._turn,
            self.ds,
        )

    def _frenet_arrays(
        self,
    ) -> tuple[
        np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray,
        np.ndarray, float,
    ]:  # fmt: skip
        """What the compiled projection reads of the path: the samples' x, y, chords, inverse
        squared chord lengths, unwrapped heading, turns and s, and the step ds."""
        return (
            self.x,
            self.y,
            self._chord_x,
            self._chord_y,
            self._chord_inv_sq,
            self._heading_unwrapped,
            self._turn,
            self.s,
            self.ds,
        )

    def projection_arrays(
        self,
    ) -> tuple[
        np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray,
        np.ndarray, float, np.ndarray, int, int, float, float, float, float,
    ]:  # fmt: skip
        """What planner._kernels.object_occupancy reads of the path: the projection's arrays
        (as to_frenet passes them), the lookup grid (NX, NY, origin, cell) and its margin [m]."""
        return (*self._frenet_arrays(), *self._nearest._grid_args(), _GRID_MARGIN)

    def to_frenet(self, xy: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """Frenet coordinates of Cartesian points.

        A grid lookup (far from the path, the exactly nearest sample) gives a nearby sample; the
        point then jumps (at most 3 times) along chord projections to its segment, and 3
        Newton steps project it along the path's interpolated normal (moving at most 3 times
        to a neighbouring segment if the foot falls outside). Newton solves f(t) = 0 for the
        parameter t of segment k (0 at sample k, 1 at the next):
        f(t) = (p - c(t)) . tau(t), c(t) = P_k + t (P_k+1 - P_k), tau(t) the unit tangent at
        h(t) = h_k + t (h_k+1 - h_k), f'(t) = -(P_k+1 - P_k) . tau(t) + (h_k+1 - h_k)
        (p - c(t)) . n(t), from the chord projection; quadratic convergence reaches 1e-13 m.
        Points before the start or after the end are projected onto the straight
        continuations of the end tangents.

        Args:
            xy: (..., 2) points [m].

        Returns:
            s (...) arc length [m] (negative before the start, beyond ``length`` after the end)
            and d (...) lateral offset [m], positive to the left of the path.
        """
        points = np.asarray(xy, dtype=float)
        if points.shape[-1:] != (2,):
            raise ValueError(f"to_frenet expects (..., 2) points, got shape {points.shape}")
        batch = points.shape[:-1]
        p = points.reshape(-1, 2)
        px, py = np.ascontiguousarray(p[:, 0]), np.ascontiguousarray(p[:, 1])
        seg = self._nearest.samples(px, py)
        s, d = np.empty(len(p)), np.empty(len(p))
        _kernels.frenet_refine(*self._frenet_arrays(), px, py, seg, s, d)
        return s.reshape(batch), d.reshape(batch)

    def sample(self, s: ArrayLike, field: str) -> np.ndarray:
        """A path attribute at arc lengths ``s``.

        Args:
            s: (...) arc length [m]; clamped to the path.
            field: ``'x'``, ``'y'``, ``'heading'`` or ``'curvature'`` (linear interpolation;
                heading unwrapped, returned in [-pi, pi)), or ``'speed_limit'`` or
                ``'lane_index'`` (the value of the lane that contains ``s``).

        Returns:
            (...) the attribute at ``s``.

        Raises:
            ValueError: For an unknown field.
        """
        s_arr = np.clip(np.asarray(s, dtype=float), self.s[0], self.s[-1])
        if field in ("x", "y", "curvature"):
            return np.asarray(np.interp(s_arr, self.s, getattr(self, field)))
        if field == "heading":
            return _wrap(np.interp(s_arr, self.s, self._heading_unwrapped))
        if field in ("speed_limit", "lane_index"):
            lane = np.clip(
                np.searchsorted(self.lane_start_s, s_arr, side="right") - 1,
                0,
                len(self.lane_ids) - 1,
            )
            if field == "lane_index":
                return np.asarray(lane)
            return np.asarray(self.lane_speed_limit[lane])
        raise ValueError(f"unknown reference path field {field!r}")


def build_reference_path(
    lane_map: LaneMap,
    lane_ids: Sequence[str],
    ds: float = 0.5,
    smoothing: float = 1.0,
) -> ReferencePath:
    """The reference path of a lane sequence, cached per (map, lane ids, ds, smoothing).

    The lanes' centre lines are joined (a lane's first point is dropped when it repeats the
    previous lane's last point) and resampled at a uniform step no larger than ``ds``.

    Args:
        lane_map: The map holding the lanes.
        lane_ids: Lane ids in driving order, e.g. ``Route.lane_ids``.
        ds: Largest sample spacing [m], > 0.
        smoothing: Standard deviation of the Gaussian that smooths the curvature [m], >= 0
            (the kernel spans +-3 standard deviations).

    Returns:
        The reference path; the same object for repeated calls with the same arguments.

    Raises:
        ValueError: For an empty lane sequence, a non-positive ``ds`` or a zero-length path.
        MapError: For an unknown lane id.
    """
    return _build_cached(lane_map, tuple(lane_ids), float(ds), float(smoothing))


@functools.lru_cache(maxsize=64)
def _build_cached(
    lane_map: LaneMap, lane_ids: tuple[str, ...], ds: float, smoothing: float
) -> ReferencePath:
    if not lane_ids:
        raise ValueError("reference path needs at least one lane")
    if not ds > 0.0 or not smoothing >= 0.0:
        raise ValueError(f"need ds > 0 and smoothing >= 0, got ds={ds}, smoothing={smoothing}")
    lanes = [lane_map.lane(lane_id) for lane_id in lane_ids]

    # Join the centre lines, remembering where each lane starts in the joined polyline.
    pieces: list[np.ndarray] = []
    first_point: list[int] = []
    count = 0
    for lane in lanes:
        shape = lane.shape
        if pieces and np.allclose(shape[0], pieces[-1][-1], rtol=0.0, atol=1e-6):
            shape = shape[1:]
            first_point.append(count - 1)  # the lane starts at the shared point
        else:
            first_point.append(count)
        pieces.append(shape)
        count += len(shape)
    joined = np.concatenate(pieces)
    step = np.hypot(*np.diff(joined, axis=0).T)
    keep = np.concatenate([[True], step > 1e-9])
    point_s = np.concatenate([[0.0], np.cumsum(step)])
    lane_start_s = point_s[np.asarray(first_point)]
    lane_start_s[0] = 0.0
    joined, point_s = joined[keep], point_s[keep]
    total = float(point_s[-1])
    if total <= 0.0:
        raise ValueError(f"reference path through {lane_ids} has zero length")

    n = max(2, math.ceil(total / ds - 1e-9) + 1)
    s = np.linspace(0.0, total, n)
    x = np.interp(s, point_s, joined[:, 0])
    y = np.interp(s, point_s, joined[:, 1])
    spacing = total / (n - 1)

    # Heading from central differences (one-sided at the ends) of the resampled points.
    dx = np.empty(n)
    dy = np.empty(n)
    dx[1:-1], dy[1:-1] = x[2:] - x[:-2], y[2:] - y[:-2]
    dx[0], dy[0] = x[1] - x[0], y[1] - y[0]
    dx[-1], dy[-1] = x[-1] - x[-2], y[-1] - y[-2]
    heading = np.unwrap(np.arctan2(dy, dx))
    curvature = _gaussian_smooth(np.gradient(heading, spacing), smoothing / spacing)

    lane_index = np.clip(np.searchsorted(lane_start_s, s, side="right") - 1, 0, len(lanes) - 1)
    lane_speed_limit = np.array([lane.speed_limit for lane in lanes])
    return ReferencePath(
        s=s,
        x=x,
        y=y,
        heading=heading,
        curvature=curvature,
        speed_limit=lane_speed_limit[lane_index],
        lane_index=lane_index,
        lane_ids=lane_ids,
        lane_start_s=lane_start_s,
        lane_speed_limit=lane_speed_limit,
        ds=spacing,
    )


def _gaussian_smooth(values: np.ndarray, sigma_samples: float) -> np.ndarray:
    """Gaussian filter with edge padding; a constant signal passes unchanged.

    Args:
        values: (K,) signal.
        sigma_samples: Standard deviation in samples, >= 0.

    Returns:
        (K,) smoothed signal.
    """
    half = math.ceil(3.0 * sigma_samples)
    if half == 0:
        return values.copy()
    offsets = np.arange(-half, half + 1)
    kernel = np.exp(-0.5 * (offsets / sigma_samples) ** 2)
    kernel /= kernel.sum()
    padded = np.pad(values, half, mode="edge")
    return np.convolve(padded, kernel, mode="valid")
