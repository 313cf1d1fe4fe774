"""A plan's result: its trajectory (the speed plan and the lateral offset mapped back to x, y,
heading), its status and timing, the decisions, and the objects its boxes still overlap."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planner import _kernels
from planner.config import NumericsConfig
from planner.frenet import ReferencePath
from planner.obstacles import (
    ObjectDecision,
)
from planner.scenario import EgoState, ObjectTracks
from planner.speed_solve import (
    PlanStatus,
)


@dataclass(frozen=True)
class Trajectory:
    """A planned ego trajectory at t = dt, 2 dt, ..., N dt (t = 0 excluded).

    Attributes:
        t: (T,) time [s].
        x: (T,) ego centre x [m].
        y: (T,) ego centre y [m].
        heading: (T,) [rad].
        speed: (T,) [m/s].
        accel: (T,) longitudinal acceleration [m/s^2].
        s: (T,) arc length along the reference path [m].
        d: (T,) lateral offset from the reference path [m], left positive.
    """

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    speed: np.ndarray
    accel: np.ndarray
    s: np.ndarray
    d: np.ndarray

    @property
    def xy(self) -> np.ndarray:
        """(T, 2) positions [m]."""
        return np.stack([self.x, self.y], axis=-1)


@dataclass(frozen=True)
class PlanResult:
    """What `plan` returns; never None, never NaN.

    Attributes:
        status: ok, or fallback when no QP solution existed.
        trajectory: The planned trajectory.
        solve_time_s: Time the QP solves of this plan's speed profile took [s].
        iterations: QP solver iterations, summed over those solves.
        relaxed: Which comfortable limits were given up: 'accel_jerk' (hard limits used),
            'speed_limit' (the speed bound was raised to what a stop from the initial speed can
            reach), 'rss' (a lead is closer than the RSS distance and cannot be let go far
            enough: the ego brakes with the hard limits), 'qp' (no QP solution: emergency
            stop).
        plan_time_s: Wall time of the whole plan [s].
        path: The reference path the plan follows.
        decisions: What the planner decided about each object (planner.obstacles).
        collisions: Objects whose predicted boxes the plan still overlaps (unavoidable:
            e.g. an object driving into the ego from behind or cutting in too close).
        speed_reused: Whether the speed profile is the empty-scene plan's, reused as it is
            (the objects leave it unchanged): it is solved once per ego state and cached, so
            solve_time_s and iterations are that earlier solve's.
    """

    status: PlanStatus
    trajectory: Trajectory
    solve_time_s: float
    iterations: int
    relaxed: tuple[str, ...]
    plan_time_s: float
    path: ReferencePath
    decisions: tuple[ObjectDecision, ...] = ()
    collisions: tuple[str, ...] = ()
    speed_reused: bool = False


def _lateral_offsets(
    s: np.ndarray, s0: float, d0: float, v0: float, numerics: NumericsConfig
) -> np.ndarray:
    """Returns an initial lateral offset d0 [m] smoothly to the lane centre (quintic smoothstep)
    over max(lateral_return_min, lateral_return_time v0) [m]."""
    if d0 == 0.0:
        return np.zeros_like(s)
    length = max(numerics.lateral_return_min, numerics.lateral_return_time * v0)
    u = np.clip((s - s0) / length, 0.0, 1.0)
    return d0 * (1.0 - u**3 * (10.0 - 15.0 * u + 6.0 * u**2))


def _trajectory(
    path: ReferencePath, t: np.ndarray, s: np.ndarray, v: np.ndarray, a: np.ndarray, d: np.ndarray
) -> Trajectory:
    """Maps (s, d)(t) (N+1,) to the Cartesian trajectory, dropping the t = 0 sample: each
    heading the path's plus the slope of the step to the next sample where s rises by more
    than 1e-6 m (in the compiled planner._kernels.trajectory_points)."""
    n = s.size - 1
    x, y, heading = np.empty(n), np.empty(n), np.empty(n)
    _kernels.trajectory_points(
        *path.cartesian_arrays(),
        np.ascontiguousarray(s, dtype=float),
        np.ascontiguousarray(d, dtype=float),
        x,
        y,
        heading,
    )
    return Trajectory(
        t=t[1:], x=x, y=y, heading=heading, speed=v[1:], accel=a[1:], s=s[1:], d=d[1:]
    )


def _box_collisions(
    trajectory: Trajectory, ego: EgoState, objects: ObjectTracks
) -> tuple[str, ...]:
    """Objects whose predicted box overlaps the ego's planned box at a planned step (exact
    oriented boxes, the separating axis test: in curves the ego's box leaves the corridor the
    analysis clips to). The objects are sampled as ObjectTracks.positions_at and headings_at
    give them, in the compiled planner._kernels."""
    if not len(objects):
        return ()
    hit = np.empty(len(objects), dtype=bool)
    knots, heading, length, width, traj_dt = objects.kernel_arrays
    _kernels.box_collisions(
        knots,
        traj_dt,
        heading,
        length,
        width,
        np.ascontiguousarray(trajectory.t, dtype=float),
        np.ascontiguousarray(trajectory.x, dtype=float),
        np.ascontiguousarray(trajectory.y, dtype=float),
        np.ascontiguousarray(trajectory.heading, dtype=float),
        float(ego.length),
        float(ego.width),
        hit,
    )
    return tuple(oid for oid, h in zip(objects.ids, hit.tolist(), strict=True) if h)
