"""The closed loop's safety and comfort measures (pure numpy).

- Collision: the ego's box overlaps or touches a vehicle's box (the separating axis test of
  planner.scenario.boxes_overlap, the planner's own).
- Gap: the distance between the ego's box and a vehicle's box [m], 0 when they overlap: the
  shortest of the distances from each box's corners to the other box's sides (exact for two
  disjoint convex polygons).
- Time to collision: gap / closing speed [s], the closing speed being the rate at which the two
  centres approach each other with their current velocities (speed along heading); infinite
  when they do not approach.
- Comfort: the executed speeds' finite differences at the step dt: acceleration
  (v_k - v_{k-1}) / dt [m/s^2] and jerk (a_k - a_{k-1}) / dt [m/s^3].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from planner.scenario import boxes_overlap

_CORNERS = np.array([[1.0, 1.0], [1.0, -1.0], [-1.0, -1.0], [-1.0, 1.0]])


@dataclass(frozen=True)
class Boxes:
    """N oriented boxes (centres, radians) with their velocities.

    Attributes:
        x: (N,) centre x [m].
        y: (N,) centre y [m].
        heading: (N,) [rad].
        length: (N,) [m].
        width: (N,) [m].
        speed: (N,) along the heading [m/s].
    """

    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    length: np.ndarray
    width: np.ndarray
    speed: np.ndarray

    def __len__(self) -> int:
        return int(np.asarray(self.x).size)

    def corners(self) -> np.ndarray:
        """(N, 4, 2) corners [m]: front left, front right, rear right, rear left."""
        c, s = np.cos(self.heading), np.sin(self.heading)
        half = _CORNERS[None] * np.stack([self.length, self.width], axis=-1)[:, None] / 2.0
        x = half[..., 0] * c[:, None] - half[..., 1] * s[:, None] + self.x[:, None]
        y = half[..., 0] * s[:, None] + half[..., 1] * c[:, None] + self.y[:, None]
        return np.stack([x, y], axis=-1)

    def velocity(self) -> np.ndarray:
        """(N, 2) [m/s]."""
        return np.stack([self.speed * np.cos(self.heading), self.speed * np.sin(self.heading)], -1)


def one_box(x: float, y: float, heading: float, length: float, width: float, speed: float) -> Boxes:
    """A single box (the ego)."""
    return Boxes(*(np.array([v], dtype=float) for v in (x, y, heading, length, width, speed)))


def overlapping(ego: Boxes, others: Boxes) -> np.ndarray:
    """(N,) whether the one ego box overlaps or touches each of the others."""
    if not len(others):
        return np.zeros(0, dtype=bool)
    a = (ego.x[0], ego.y[0], ego.heading[0], float(ego.length[0]), float(ego.width[0]))
    b = (others.x, others.y, others.heading, others.length, others.width)
    return boxes_overlap(a, b)


def _point_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distances [m] of points p (..., 2) from segments a-b (..., 2), broadcast."""
    ab = b - a
    u = np.clip(np.sum((p - a) * ab, -1) / np.maximum(np.sum(ab * ab, -1), 1e-12), 0.0, 1.0)
    foot = a + u[..., None] * ab
    return np.asarray(np.hypot(*np.moveaxis(p - foot, -1, 0)))


def box_gaps(ego: Boxes, others: Boxes) -> np.ndarray:
    """(N,) gaps [m] between the one ego box and each other box, 0 where they overlap."""
    if not len(others):
        return np.zeros(0)
    e = ego.corners()[0]  # (4, 2)
    o = others.corners()  # (N, 4, 2)
    e_next, o_next = np.roll(e, -1, axis=0), np.roll(o, -1, axis=1)
    # Ego corners against the others' sides: (N, 4 corners, 4 sides).
    d1 = _point_segment(e[None, :, None], o[:, None], o_next[:, None])
    # Their corners against the ego's sides.
    d2 = _point_segment(o[:, :, None], e[None, None], e_next[None, None])
    gaps = np.minimum(d1.min(axis=(1, 2)), d2.min(axis=(1, 2)))
    return np.where(overlapping(ego, others), 0.0, gaps)


def times_to_collision(ego: Boxes, others: Boxes, gaps: np.ndarray) -> np.ndarray:
    """(N,) gap / closing speed [s] (module docstring); inf where not closing, 0 at contact."""
    if not len(others):
        return np.zeros(0)
    rel = np.stack([others.x - ego.x[0], others.y - ego.y[0]], -1)
    rel_v = others.velocity() - ego.velocity()[0]
    dist = np.maximum(np.hypot(rel[:, 0], rel[:, 1]), 1e-9)
    closing = -np.sum(rel * rel_v, -1) / dist
    with np.errstate(divide="ignore"):
        ttc = np.where(closing > 1e-6, gaps / np.maximum(closing, 1e-6), np.inf)
    return np.where(gaps <= 0.0, 0.0, ttc)


def behind(ego: Boxes, x: float, y: float) -> bool:
    """Whether the point (x, y) [m] lies behind the ego's centre along its heading."""
    h = float(ego.heading[0])
    return (x - float(ego.x[0])) * math.cos(h) + (y - float(ego.y[0])) * math.sin(h) < 0.0


@dataclass(frozen=True)
class Comfort:
    """Comfort of an executed speed profile.

    Attributes:
        max_decel: Largest deceleration [m/s^2] >= 0.
        max_jerk: Largest absolute jerk [m/s^3].
    """

    max_decel: float
    max_jerk: float


def comfort(speeds: np.ndarray, dt: float) -> Comfort:
    """Comfort of the speeds (T,) [m/s] executed at steps dt [s], the first the start's."""
    v = np.asarray(speeds, dtype=float)
    accel = np.diff(v) / dt
    jerk = np.diff(accel) / dt
    return Comfort(
        max_decel=float(max(0.0, -accel.min())) if accel.size else 0.0,
        max_jerk=float(np.abs(jerk).max()) if jerk.size else 0.0,
    )
