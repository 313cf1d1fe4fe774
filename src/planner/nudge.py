"""Lateral nudge: pass a static object that blocks only part of the lane (pure numpy + OSQP).

A piecewise-jerk path QP in s (the lateral counterpart of the speed QP, as in Apollo's
piecewise-jerk path optimiser): offsets d_i at s_i = s0 + i ds, i = 0..M, with

    cost  sum_i w_d d_i^2 + w_1 ((d_{i+1} - d_i) / ds)^2 + w_2 (second difference / ds^2)^2
          + w_3 (third difference / ds^3)^2
    s.t.  d_0 = d_1 = d0 (the ego starts parallel to the path), d_min_i <= d_i <= d_max_i

where the bounds keep the ego's box inside its lane and `clearance` away from each nudged
object along [s_rear - L/2 - buffer, s_front + L/2 + buffer].
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from scipy import sparse

from planner.config import NudgeConfig, SolverConfig
from planner.qp import QuadraticProgram, solve


@dataclass(frozen=True)
class NudgeObstacle:
    """A static object's extent in the Frenet frame.

    Attributes:
        s_lo: Rear end along the path [m].
        s_hi: Front end [m].
        d_lo: Right edge [m] (d positive to the left).
        d_hi: Left edge [m].
    """

    s_lo: float
    s_hi: float
    d_lo: float
    d_hi: float


@dataclass(frozen=True)
class LateralPlan:
    """A lateral offset profile d(s).

    Attributes:
        s: (M+1,) positions along the path [m].
        d: (M+1,) offsets [m], left positive.
    """

    s: np.ndarray
    d: np.ndarray

    def at(self, s: np.ndarray) -> np.ndarray:
        """d at s [m] (held at the ends)."""
        return np.interp(s, self.s, self.d)


def ego_offset_range(
    obstacle: NudgeObstacle, lane_half_width: float, ego_width: float, config: NudgeConfig
) -> tuple[float, float] | None:
    """The interval of ego centre offsets [m] that passes the obstacle within the lane, on the
    side with more room, or None when neither side has room."""
    edge = lane_half_width - 0.5 * ego_width - config.lane_margin
    half = 0.5 * ego_width + config.clearance
    left = (obstacle.d_hi + half, edge)  # pass on the left of it
    right = (-edge, obstacle.d_lo - half)  # pass on its right
    best = max((left, right), key=lambda r: r[1] - r[0])
    if best[1] - best[0] < 0.0:
        return None
    return best


@functools.lru_cache(maxsize=8)
def _path_matrices(points: int, ds: float, config: NudgeConfig) -> tuple[sparse.csc_matrix, ...]:
    """Cost Hessian (upper triangle) and constraint matrix of the path QP (cached)."""
    eye = sparse.eye(points, format="csr")
    d1 = sparse.diags([-1.0, 1.0], [0, 1], shape=(points - 1, points)) / ds
    d2 = sparse.diags([1.0, -2.0, 1.0], [0, 1, 2], shape=(points - 2, points)) / ds**2
    d3 = sparse.diags([-1.0, 3.0, -3.0, 1.0], [0, 1, 2, 3], shape=(points - 3, points)) / ds**3
    hessian = 2.0 * (
        config.offset_weight * eye
        + config.slope_weight * (d1.T @ d1)
        + config.curvature_weight * (d2.T @ d2)
        + config.jerk_weight * (d3.T @ d3)
    )
    first_two = sparse.csr_matrix(([1.0, 1.0], ([0, 1], [0, 1])), shape=(2, points))
    A = sparse.vstack([eye, first_two], format="csc")
    return sparse.triu(hessian, format="csc"), A


def plan_lateral(
    s0: float,
    d0: float,
    obstacles: list[NudgeObstacle],
    ranges: list[tuple[float, float]],
    lane_half_width: float,
    ego_size: tuple[float, float],
    config: NudgeConfig,
    solver: SolverConfig,
) -> LateralPlan | None:
    """The smooth lateral profile that passes each obstacle in its offset range, for the ego
    of ego_size (length, width) [m] from (s0, d0) [m]; None if the QP fails (the caller then
    stops behind the obstacles instead)."""
    ego_length, ego_width = ego_size
    ds = config.resolution
    points = round(config.length / ds) + 1
    s = s0 + ds * np.arange(points)
    edge = lane_half_width - 0.5 * ego_width - config.lane_margin
    lower: np.ndarray = np.full(points, -max(edge, abs(d0)))
    upper: np.ndarray = np.full(points, max(edge, abs(d0)))
    for ob, (lo, hi) in zip(obstacles, ranges, strict=True):
        span = (s >= ob.s_lo - 0.5 * ego_length - config.buffer) & (
            s <= ob.s_hi + 0.5 * ego_length + config.buffer
        )
        lower = np.where(span, np.maximum(lower, lo), lower)
        upper = np.where(span, np.minimum(upper, hi), upper)
    if np.any(lower > upper + 1.0e-9):
        return None
    P, A = _path_matrices(points, ds, config)
    qp = QuadraticProgram(
        P=P,
        q=np.zeros(points),
        A=A,
        l=np.concatenate([lower, [d0, d0]]),
        u=np.concatenate([upper, [d0, d0]]),
    )
    guess = np.clip(np.full(points, d0), lower, upper)
    result = solve(qp, guess, solver)
    if not result.ok:
        return None
    d = np.clip(result.x, lower, upper)
    return LateralPlan(s=s, d=d)
