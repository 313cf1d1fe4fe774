"""The planner entry point: `plan(scenario, config) -> PlanResult`.

Steps, each a pure function of the input:
1. Route the ego to its goal over the lane graph and build the Frenet reference path.
2. Speed limits along s: the lanes' limits, the curve limit sqrt(a_lat / |kappa|) and a stop at
   the goal; the backward envelope turns them into the largest speed from which every limit
   ahead is met with the comfortable deceleration (so nothing beyond the horizon is forgotten).
3. An initial guess: a Ruckig jerk-limited speed change from the initial state, capped by the
   envelope and parameterised in time. It warm-starts the QP and places the speed bounds in time.
4. The objects (planner.obstacles): each one's predicted boxes against the ego's corridor, with
   the empty-scene plan's timing and the junction's right of way, give its decision (ignore,
   follow, stop, yield, pass) and its constraint: position holds, RSS rows, stops. A static
   object that leaves room in the lane is passed by a lateral nudge (planner.nudge) instead.
5. The speed QP with the comfortable limits; if it has no solution, again with the hard limits;
   if that fails too, a Ruckig jerk-limited emergency stop (status `fallback`). Objects whose
   constraints the empty-scene plan already keeps leave it exactly as it is.
6. Every pass is decided again against the constrained plan; the objects it no longer passes
   first are yielded to (or followed) and the QP solved again, until every pass holds.
7. The trajectory: s(t) and the lateral offset mapped back to x, y, heading; the objects whose
   boxes it still overlaps are reported (unavoidable collisions).
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from enum import StrEnum

import numpy as np

from planner import _kernels
from planner.config import LimitsConfig, PlannerConfig
from planner.frenet import ReferencePath, build_reference_path
from planner.lanemap import LaneMap, load_map
from planner.nudge import LateralPlan, NudgeObstacle, ego_offset_range, plan_lateral
from planner.obstacles import (
    Decision,
    EgoTiming,
    ObjectConstraint,
    ObjectDecision,
    ObstacleConstraints,
    SceneAnalysis,
    analyse,
    combine,
    continued_pass_decisions,
    nudged_part,
    object_constraints,
    object_decisions,
)
from planner.profiles import (
    JerkLimitedProfile,
    Phases,
    backward_envelope,
    curve_speed_limit,
    emergency_stop,
    envelope_with_stop,
    trajectory_phases,
    velocity_profile,
    velocity_trajectory,
)
from planner.qp import (
    CachedOsqp,
    cached_osqp,
    clear_qp_cache,
    constraint_violation,
    solve,
)
from planner.route import find_route
from planner.scenario import EgoState, ObjectTracks, Scenario, box_corners
from planner.speed_qp import (
    MotionLimits,
    SpeedQPParts,
    empty_speed_qp,
    fill_follow_speed_qp,
    loop_templates,
    speed_qp_parts,
)

# The speed bounds are re-placed at a QP solution's own positions, and the QP solved again,
# until they move by less than this [m/s].
_BOUND_TOLERANCE = 0.1
_MAX_BOUND_ITERATIONS = 3
# A tier's hardest stop may exceed the road's speed limit by this much and still count as
# keeping to it [m/s].
_RAMP_TOLERANCE = 0.5
# Where a bound falls back to the hardest stop (the speed bound raised to it, the follow rows
# loosened to it), it is set as if that stop were this much faster [m/s]: a bound equal to the
# hardest stop leaves that stop as the only feasible plan, a degenerate problem on which ADMM
# stalls.
_INTERIOR_MARGIN = 0.3
# Where a followed object's box (with its contact_margin) is closer than the tier's hardest
# stop keeps, the ego's position bound is set this far past that stop instead [m]: an interior
# for ADMM, as _INTERIOR_MARGIN (at 0.05 m ADMM stalled on such a scene: 4,500 iterations
# against 380 at 0.1 m).
_CONTACT_MARGIN = 0.1
# A QP iterate that stopped at the iteration limit is still used if it keeps every bound to
# this (in the rows' units: m, m/s, m/s^2, m/s^3) [-].
_USABLE_VIOLATION = 0.05
# The guess's Ruckig ramp is sampled this far beyond the horizon [s].
_GUESS_EXTRA_TIME = 2.0
# Length over which an initial lateral offset from the lane centre is brought back to 0, per
# metre per second of initial speed, and its minimum [s], [m].
_LATERAL_RETURN_TIME = 2.0
_LATERAL_RETURN_MIN = 10.0


class PlanStatus(StrEnum):
    """Outcome of a plan."""

    OK = "ok"
    FALLBACK = "fallback"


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


@dataclass(frozen=True, eq=False)
class RoadContext:
    """Everything about the ego's road that does not depend on the objects (compared and
    hashed by identity: road_context caches one per ego pose and goal).

    Attributes:
        path: The Frenet reference path along the route.
        s0: Ego position along the path [m].
        d0: Ego lateral offset from the path [m].
        s_goal: Goal position along the path [m]; the plan stops there.
        road_limit: (K,) lane and curve speed limit [m/s], 0 from the goal on.
        envelopes: Jerk-aware backward envelopes (K,) of road_limit [m/s], keyed by the
            deceleration magnitude they were built with [m/s^2] (the comfortable and the hard
            one, each with its tier's jerk).
        lane_map: The map the route was found on (for the objects' right of way).
    """

    path: ReferencePath
    s0: float
    d0: float
    s_goal: float
    road_limit: np.ndarray
    envelopes: Mapping[float, np.ndarray]
    lane_map: LaneMap


@dataclass(frozen=True)
class Tier:
    """One attempt at the speed QP.

    Attributes:
        name: 'comfortable', 'hard' or 'hard_speed' (hard limits, speed bound raised).
        limits: The QP's acceleration and jerk limits.
        relaxed: What this tier gives up (reported in PlanResult.relaxed).
        raise_speed_bound: Whether the speed bound may rise to the tier's jerk-limited stop
            profile where the envelope cannot be met.
    """

    name: str
    limits: MotionLimits
    relaxed: tuple[str, ...]
    raise_speed_bound: bool


@functools.lru_cache(maxsize=16)
def limit_tiers(limits: LimitsConfig) -> tuple[Tier, ...]:
    """Comfortable limits first, then the hard ones, then the hard ones over the speed limit
    (cached: frozen, and asked for on every plan)."""
    comfortable = MotionLimits(limits.min_accel, limits.max_accel, limits.min_jerk, limits.max_jerk)
    hard = MotionLimits(
        limits.hard_min_accel, limits.hard_max_accel, limits.hard_min_jerk, limits.hard_max_jerk
    )
    return (
        Tier("comfortable", comfortable, (), False),
        Tier("hard", hard, ("accel_jerk",), False),
        Tier("hard_speed", hard, ("accel_jerk", "speed_limit"), True),
    )


@functools.lru_cache(maxsize=16)
def tier_named(limits: LimitsConfig, name: str) -> Tier:
    """The tier of limit_tiers called `name` (raises KeyError for another name)."""
    for tier in limit_tiers(limits):
        if tier.name == name:
            return tier
    raise KeyError(f"no limit tier {name!r}")


@functools.lru_cache(maxsize=4096)
def road_context(
    map_name: str,
    ego_xy: tuple[float, float],
    ego_heading: float,
    goal_xy: tuple[float, float],
    path_resolution: float,
    limits: LimitsConfig,
) -> RoadContext:
    """Route, reference path and road speed limits for an ego pose and goal (cached: the
    counterfactual labeller plans the same ego once per object)."""
    lane_map = load_map(map_name)
    route = find_route(lane_map, np.array(ego_xy), ego_heading, np.array(goal_xy))
    path = build_reference_path(lane_map, route.lane_ids, path_resolution)
    s_arr, d_arr = path.to_frenet(np.array(ego_xy))
    s_goal = float(path.lane_start_s[-1] + route.goal_s)
    road = np.minimum(
        path.speed_limit,
        curve_speed_limit(path.curvature, limits.max_lateral_accel, limits.min_curve_speed),
    )
    road = np.where(path.s >= s_goal, 0.0, road)
    road.setflags(write=False)
    envelopes = {}
    for decel, jerk in (
        (-limits.min_accel, -limits.min_jerk),
        (-limits.hard_min_accel, -limits.hard_min_jerk),
    ):
        envelopes[decel] = backward_envelope(path.s, road, decel, jerk)
        envelopes[decel].setflags(write=False)
    return RoadContext(
        path=path,
        s0=float(s_arr),
        d0=float(d_arr),
        s_goal=s_goal,
        road_limit=road,
        envelopes=envelopes,
        lane_map=lane_map,
    )


def initial_guess(
    path: ReferencePath,
    envelope: np.ndarray,
    t: np.ndarray,
    s0: float,
    v0: float,
    a0: float,
    lim: MotionLimits,
    ramp: GuessRamp | None = None,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A jerk-limited guess (s, v, a), each (N+1,), from the input alone.

    Ruckig changes the speed from (v0, a0) towards the road's limit at s0 (`ramp`, computed
    when not given); the result, as a function of s, is capped by the envelope and
    parameterised in time again, within the path; the accelerations are the speeds'
    differences, a0 first (in the compiled planner._kernels.guess_profile).
    """
    if ramp is None:
        ramp = guess_ramp(path, t, s0, v0, a0, lim)
    s_guess, v_guess, a_guess = np.empty(t.size), np.empty(t.size), np.empty(t.size)
    _kernels.guess_profile(
        ramp.v_along,
        np.ascontiguousarray(envelope, dtype=float),
        path.s,
        ramp.lo,
        float(s0),
        float(a0),
        np.ascontiguousarray(t, dtype=float),
        s_guess,
        v_guess,
        a_guess,
    )
    return s_guess, v_guess, a_guess


@dataclass(frozen=True, eq=False)
class GuessRamp:
    """The initial guess's Ruckig speed change as a function of s, on the stretch of path it
    can reach (what of the guess depends on the ego alone).

    Attributes:
        lo: First path sample of the stretch.
        hi: One past its last.
        v_along: (hi - lo,) the ramp's speed at those samples [m/s].
    """

    lo: int
    hi: int
    v_along: np.ndarray


def guess_ramp(
    path: ReferencePath, t: np.ndarray, s0: float, v0: float, a0: float, lim: MotionLimits
) -> GuessRamp:
    """Ruckig's jerk-limited change from (v0, a0) towards the road's limit at s0, over the
    horizon plus _GUESS_EXTRA_TIME, sampled along the path it reaches (in the compiled
    planner._kernels.ramp_speeds; a profile with a braking pre-phase, or none, by
    guess_ramp_numpy, the same bit for bit)."""
    v_target, ramp_t, phases = _ramp_phases(path, t, s0, v0, a0, lim)
    if phases is None:
        return guess_ramp_numpy(path, t, s0, v0, a0, lim)
    v_along = np.empty(path.s.size)
    lo, hi = _kernels.ramp_speeds(
        *phases,
        ramp_t,
        path.s,
        path.ds,
        float(s0),
        float(v0),
        v_target,
        v_along,
    )
    along = v_along[: hi - lo]
    along.setflags(write=False)
    return GuessRamp(lo, hi, along)


def _ramp_phases(
    path: ReferencePath, t: np.ndarray, s0: float, v0: float, a0: float, lim: MotionLimits
) -> tuple[float, np.ndarray, Phases | None]:
    """The guess's ramp from (v0, a0) at s0: the road's limit there, its target [m/s]; its
    sample times over t's horizon plus _GUESS_EXTRA_TIME, as many as t's; and Ruckig's phases
    of it (None where Ruckig gives none, or a braking pre-phase: the numpy path then)."""
    v_target = float(np.interp(s0, path.s, path.speed_limit))
    ramp_t = _ramp_times(float(t[-1]) + _GUESS_EXTRA_TIME, t.size)
    traj = velocity_trajectory(s0, v0, a0, v_target, lim.max_accel, lim.min_accel, lim.max_jerk)
    return v_target, ramp_t, None if traj is None else trajectory_phases(traj)


def guess_ramp_numpy(
    path: ReferencePath, t: np.ndarray, s0: float, v0: float, a0: float, lim: MotionLimits
) -> GuessRamp:
    """guess_ramp in numpy, for any Ruckig profile."""
    v_target = float(np.interp(s0, path.s, path.speed_limit))
    horizon = t[-1] + _GUESS_EXTRA_TIME
    ramp_t = _ramp_times(horizon, t.size)
    ramp = velocity_profile(
        ramp_t, s0, v0, a0, v_target, lim.max_accel, lim.min_accel, lim.max_jerk
    )
    # Only the stretch of path the guess can reach matters.
    reach = s0 + max(v0, v_target) * horizon + 2.0 * path.ds
    lo = max(int(np.searchsorted(path.s, s0)) - 1, 0)
    hi = min(int(np.searchsorted(path.s, reach)) + 1, path.s.size)
    s_ramp = np.maximum.accumulate(ramp.s)
    v_along = np.interp(path.s[lo:hi], s_ramp, ramp.v)
    v_along.setflags(write=False)
    return GuessRamp(lo, hi, v_along)


@functools.lru_cache(maxsize=16)
def _ramp_times(horizon: float, count: int) -> np.ndarray:
    """(count,) times [s] evenly from 0 to horizon (read-only; the same for every ego)."""
    times = np.linspace(0.0, horizon, count)
    times.setflags(write=False)
    return times


def _stop_times(v0: float, lim: MotionLimits, dt: float, horizon: float) -> np.ndarray:
    """Sample times [s] covering the horizon and a whole jerk-limited stop from v0."""
    duration = v0 / -lim.min_accel - lim.min_accel / lim.max_jerk + dt
    return np.arange(int(np.ceil(max(duration, horizon) / dt)) + 1) * dt


def _head(profile: JerkLimitedProfile, count: int) -> JerkLimitedProfile:
    """The first `count` samples of a profile."""
    k = slice(0, count)
    return JerkLimitedProfile(profile.t[k], profile.s[k], profile.v[k], profile.a[k])


def _keeps_road_limit(
    brake: JerkLimitedProfile, road_limit: np.ndarray, path: ReferencePath
) -> bool:
    """Whether a tier's hardest jerk-limited stop keeps to the road's speed limits (K,) [m/s]
    along the path (within _RAMP_TOLERANCE). With that stop ending before the plan's stop point
    (solve_speed checks it), this decides whether the tier can work: if even this stop breaks
    the limits, no trajectory with the tier's limits keeps them; if it keeps them, the QP is
    feasible, since its speed bound is never below this stop's speed. (One compiled call:
    the stop's speeds against np.interp of the limits at its positions.)"""
    return not _kernels.exceeds_limit(
        np.ascontiguousarray(brake.v, dtype=float),
        np.ascontiguousarray(brake.s, dtype=float),
        path.s,
        np.ascontiguousarray(road_limit, dtype=float),
        path.ds,
        _RAMP_TOLERANCE,
    )


def _bounds_at(envelope: np.ndarray, path: ReferencePath, s: np.ndarray) -> np.ndarray:
    return np.interp(s, path.s, envelope)


def _lateral_offsets(s: np.ndarray, s0: float, d0: float, v0: float) -> np.ndarray:
    """Returns an initial lateral offset d0 [m] smoothly to the lane centre (quintic smoothstep)."""
    if d0 == 0.0:
        return np.zeros_like(s)
    length = max(_LATERAL_RETURN_MIN, _LATERAL_RETURN_TIME * v0)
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


@dataclass(frozen=True)
class SpeedSolution:
    """The speed plan on the grid t_k = k dt, k = 0..N.

    Attributes:
        s: (N+1,) [m] along the path.
        v: (N+1,) [m/s].
        a: (N+1,) [m/s^2].
        status: ok or fallback.
        relaxed: What was given up (see PlanResult).
        solve_time_s: QP time [s].
        iterations: QP iterations.
    """

    s: np.ndarray
    v: np.ndarray
    a: np.ndarray
    status: PlanStatus
    relaxed: tuple[str, ...]
    solve_time_s: float
    iterations: int


@dataclass(frozen=True, eq=False)
class TierStart:
    """What one tier's QP needs that depends on the ego alone (arrays read-only).

    Attributes:
        brake_full: The tier's hardest jerk-limited stop from the initial state, sampled at
            dt until standstill (or the horizon, if later).
        brake: Its first N+1 samples.
        guess: The initial guess (s, v, a), each (N+1,), under the road's own envelope.
        ramp: Its Ruckig ramp along s (for guesses under other envelopes).
        keeps_road_limit: Whether brake_full keeps to the road's speed limits
            (_keeps_road_limit).
        brake_rss: (N+1,) brake's positions plus the ego's part of the RSS distance at its
            speeds [m]: the follow bases no plan of the tier can keep below.
    """

    brake_full: JerkLimitedProfile
    brake: JerkLimitedProfile
    guess: tuple[np.ndarray, np.ndarray, np.ndarray]
    ramp: GuessRamp
    keeps_road_limit: bool
    brake_rss: np.ndarray


@functools.lru_cache(maxsize=4096)
def hardest_stop(
    road: RoadContext, v0: float, config: PlannerConfig, lim: MotionLimits
) -> JerkLimitedProfile:
    """The hardest jerk-limited stop under `lim` from the initial state (speed v0 [m/s], at
    rest in acceleration), sampled at dt until standstill or the horizon, whichever is later
    (read-only; cached per ego)."""
    dt = config.horizon.dt
    horizon = config.horizon.steps * dt
    stop = emergency_stop(
        _stop_times(v0, lim, dt, horizon), road.s0, v0, 0.0, lim.min_accel, lim.max_jerk
    )
    for array in (stop.t, stop.s, stop.v, stop.a):
        array.setflags(write=False)
    return stop


@functools.lru_cache(maxsize=4096)
def tier_start(road: RoadContext, v0: float, config: PlannerConfig, tier_name: str) -> TierStart:
    """The ego-only part of a tier (cached like the free plan: every counterfactual of an ego
    starts from the same)."""
    tier = tier_named(config.limits, tier_name)
    lim, n, dt = tier.limits, config.horizon.steps, config.horizon.dt
    t = np.arange(n + 1) * dt
    a0 = 0.0
    brake_full = hardest_stop(road, v0, config, lim)
    ramp = guess_ramp(road.path, t, road.s0, v0, a0, lim)
    guess = initial_guess(road.path, road.envelopes[-lim.min_accel], t, road.s0, v0, a0, lim, ramp)
    for array in guess:
        array.setflags(write=False)
    brake = _head(brake_full, n + 1)
    rss = config.obstacles
    brake_rss = brake.s + _rss(brake.v, rss.idle_time, -rss.ego_min_accel)
    brake_rss.setflags(write=False)
    keeps = _keeps_road_limit(brake_full, road.road_limit, road.path)
    return TierStart(brake_full, brake, guess, ramp, keeps, brake_rss)


@functools.lru_cache(maxsize=4096)
def stop_envelope(road: RoadContext, stop: float, decel: float, jerk: float) -> np.ndarray:
    """(K,) the road's envelope for the deceleration and jerk magnitudes [m/s^2, m/s^3] with a
    stop at `stop` [m] along the path [m/s] (read-only; cached: a scene's counterfactuals, and
    its plan made again after the pass re-check, stop at the same objects)."""
    envelope = envelope_with_stop(road.envelopes[decel], road.path.s, stop, decel, jerk)
    envelope.setflags(write=False)
    return envelope


@functools.lru_cache(maxsize=4096)
def stopping_start(
    road: RoadContext, v0: float, config: PlannerConfig, tier_name: str, stop: float
) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """A tier's envelope with a stop at `stop` [m] (stop_envelope) and its initial guess from
    speed v0 [m/s] under it, as tier_start has them without the stop (read-only; cached per
    ego and stop)."""
    start = tier_start(road, v0, config, tier_name)
    lim = tier_named(config.limits, tier_name).limits
    envelope = stop_envelope(road, stop, -lim.min_accel, -lim.min_jerk)
    t = np.arange(config.horizon.steps + 1) * config.horizon.dt
    guess = initial_guess(road.path, envelope, t, road.s0, v0, 0.0, lim, start.ramp)
    for array in guess:
        array.setflags(write=False)
    return envelope, guess


def solve_speed(
    road: RoadContext,
    v0: float,
    config: PlannerConfig,
    constraints: ObstacleConstraints | None = None,
    compiled: bool = True,
) -> SpeedSolution:
    """The tiered speed QP (module docstring, step 4) with the objects' constraints, if any.

    On a cached OSQP solver each tier past its checks is solved in one compiled call,
    planner._kernels.solve_tier, which makes the same solves with the same values as the
    Python form (_python_tier; not `compiled`: that form always; tests/planner compares the
    two)."""
    path, s0 = road.path, road.s0
    n = config.horizon.steps
    a0 = 0.0
    s_max = np.full(n + 1, max(road.s_goal, s0))
    follow_base = np.full(n + 1, np.inf)
    contact: np.ndarray | None = None
    s_stop = max(road.s_goal, s0)
    stop_at = math.inf
    if constraints is not None:
        s_max = np.minimum(s_max, constraints.s_max)
        follow_base = constraints.follow_base
        if np.isfinite(constraints.contact).any():
            contact = constraints.contact
        if constraints.stop_s:
            stop_at = min(constraints.stop_s)
            s_stop = min(s_stop, max(stop_at, s0))
    solve_time, iterations = 0.0, 0
    for tier in limit_tiers(config.limits):
        lim = tier.limits
        start = tier_start(road, v0, config, tier.name)
        # The tier's hardest stop must keep to the road's own limits (unless the tier raises
        # the speed bound) and stop before s_stop.
        if not (tier.raise_speed_bound or start.keeps_road_limit):
            continue
        if not start.brake_full.s[-1] <= s_stop + 1.0e-6:
            continue
        # Position bounds must hold even for the hardest stop, or the tier cannot work. A
        # followed object's box bounds the ego like a wall, but never tighter than the hardest
        # stop: where even that stop meets it the collision is unavoidable (and reported), and
        # the ego brakes as the tier allows. (One compiled call.)
        box_hold = np.empty(n + 1)
        fits, rss_short, boxed = _kernels.tier_holds(
            start.brake.s,
            start.brake_rss,
            s_max,
            follow_base,
            _NO_BOUND if contact is None else contact,
            _CONTACT_MARGIN,
            box_hold,
        )
        if not fits:
            continue
        # The RSS distance is a safety distance, not a wall: when even the hard limits cannot
        # keep it (a lead already too close, as SUMO traffic often leaves it), the ego brakes
        # as the hard limits allow (the follow rows are never tighter than the hardest stop)
        # and the plan says so.
        relaxed = tier.relaxed
        s_hold, hold = s_max, (box_hold if boxed else None)
        if rss_short:
            if tier.name == "comfortable":
                continue
            relaxed = (*relaxed, "rss")
            # Given up the RSS distance, the box holds from the start.
            if hold is not None:
                s_hold = hold
        if math.isinf(stop_at):
            envelope, guess = road.envelopes[-lim.min_accel], start.guess
        else:
            envelope, guess = stopping_start(road, v0, config, tier.name, stop_at)
        parts = speed_qp_parts(config.horizon.steps, config.horizon.dt, config.cost, lim)
        entry = cached_osqp(parts.template, config.solver) if compiled else None
        if entry is None:
            solution, spent, count = _python_tier(
                road, tier, start, envelope, guess, s_hold, hold, contact, follow_base, v0, config
            )
        else:
            solution, spent, count = _compiled_tier(
                entry, parts, road, tier, start, envelope, guess, s_hold, hold, contact,
                follow_base, v0, config,
            )  # fmt: skip
        solve_time += spent
        iterations += count
        if solution is not None:
            s_r, v_r, a_r = solution
            return SpeedSolution(s_r, v_r, a_r, PlanStatus.OK, relaxed, solve_time, iterations)
    hard = config.limits
    t = np.arange(n + 1) * config.horizon.dt
    last_resort = emergency_stop(t, s0, v0, a0, hard.hard_min_accel, hard.hard_max_jerk)
    return SpeedSolution(
        np.minimum(last_resort.s, path.s[-1]),
        last_resort.v,
        last_resort.a,
        PlanStatus.FALLBACK,
        ("qp",),
        solve_time,
        iterations,
    )


# (0,): no bound (planner._kernels.tier_holds, solve_tier).
_NO_BOUND = np.empty(0)
_NO_BOUND.setflags(write=False)

Arrays3 = tuple[np.ndarray, np.ndarray, np.ndarray]


def _python_tier(
    road: RoadContext,
    tier: Tier,
    start: TierStart,
    envelope: np.ndarray,
    guess: Arrays3,
    s_hold: np.ndarray,
    box_hold: np.ndarray | None,
    contact: np.ndarray | None,
    follow_base: np.ndarray,
    v0: float,
    config: PlannerConfig,
) -> tuple[Arrays3 | None, float, int]:
    """A tier past its checks: its QP under the holds s_hold (N+1,) [m] (the box's box_hold,
    if any, where the plan runs into it), from the guess (s, v, a) under the envelope (K,)
    [m/s], reintegrated; None where no solution came. With the solver time [s] and
    iterations."""
    brake, lim = start.brake, tier.limits
    solution: Arrays3 | None = None
    solve_time, iterations = 0.0, 0
    # Keeping the RSS distance usually keeps the ego behind the box too; not always (a car
    # that cuts in beside its front from a side road, its speed making the RSS distance
    # small): a plan that runs into the box is made again with the box as a hold.
    for _attempt in range(2):
        solution, spent, count = _solve_under_holds(
            road, envelope, guess, s_hold, brake, follow_base, v0, lim, config
        )
        solve_time += spent
        iterations += count
        if (
            solution is None
            or box_hold is None
            or s_hold is box_hold
            or not (solution[0] > box_hold + _BOUND_TOLERANCE).any()
        ):
            break
        assert contact is not None
        if tier.name == "comfortable" and (brake.s > contact + 1.0e-6).any():
            # Only a harder stop could stay behind the box: the next tier.
            solution = None
            break
        s_hold = box_hold
    if solution is None:
        return None, solve_time, iterations
    dt = config.horizon.dt
    return _reintegrate(solution[2], road.s0, v0, 0.0, lim, dt), solve_time, iterations


def _compiled_tier(
    entry: CachedOsqp,
    parts: SpeedQPParts,
    road: RoadContext,
    tier: Tier,
    start: TierStart,
    envelope: np.ndarray,
    guess: Arrays3,
    s_hold: np.ndarray,
    box_hold: np.ndarray | None,
    contact: np.ndarray | None,
    follow_base: np.ndarray,
    v0: float,
    config: PlannerConfig,
) -> tuple[Arrays3 | None, float, int]:
    """_python_tier in one compiled call on the cached OSQP solver `entry`: the same
    result."""
    n1, dt, lim, path = s_hold.size, config.horizon.dt, tier.limits, road.path
    s, v, a = np.empty(n1), np.empty(n1), np.empty(n1)
    found, solve_time, iterations, rho_changed = _kernels.solve_tier(
        entry.loop_state(config.solver),
        (_MAX_BOUND_ITERATIONS, _BOUND_TOLERANCE, _USABLE_VIOLATION, tier.name == "comfortable"),
        (
            *guess,
            s_hold,
            _NO_BOUND if box_hold is None else box_hold,
            _NO_BOUND if contact is None else contact,
            start.brake.s,
            start.brake.v,
            path.s,
            envelope,
            path.ds,
            road.s0,
        ),
        (
            follow_base,
            config.obstacles.idle_time,
            -config.obstacles.ego_min_accel,
            _INTERIOR_MARGIN,
            v0,
            0.0,
        ),
        (lim.min_accel, lim.max_accel, lim.min_jerk * dt, lim.max_jerk * dt, dt),
        loop_templates(parts),
        (s, v, a),
    )
    entry.rho_changed = rho_changed
    return ((s, v, a) if found else None), solve_time, iterations


def _solve_under_holds(
    road: RoadContext,
    envelope: np.ndarray,
    guess: tuple[np.ndarray, np.ndarray, np.ndarray],
    s_hold: np.ndarray,
    brake: JerkLimitedProfile,
    follow_base: np.ndarray,
    v0: float,
    lim: MotionLimits,
    config: PlannerConfig,
) -> tuple[tuple[np.ndarray, np.ndarray, np.ndarray] | None, float, int]:
    """One tier's QP under the position holds s_hold (N+1,) [m] and the RSS rows of
    follow_base (N+1,) [m], from its guess (s, v, a) under the speed envelope (K,) [m/s] along
    the path, with the speed bounds re-placed at the solution's positions and the RSS rows
    iterated to the exact distance (up to _MAX_BOUND_ITERATIONS solves). Returns the solution
    (s, v, a) [m, m/s, m/s^2] before reintegration, or None when a solve fails; the solver
    time [s] and iterations it took. (planner._kernels.solve_tier runs the same loop.)"""
    path, s0, a0 = road.path, road.s0, 0.0
    follow_time = config.obstacles.idle_time
    rss_decel = -config.obstacles.ego_min_accel
    s_g0, v_g, a_g = guess
    # The guess knows the envelope but not the time-dependent holds: where it runs past one,
    # the solution will be at the hold (or behind it). The speed bounds are placed at those
    # positions, and the QP starts from them, in s relative to the ego (s0 -> 0: absolute
    # offsets of hundreds of metres slow ADMM down), its speeds within the bounds (in the
    # compiled planner._kernels.guess_start).
    v_bound, x0 = np.empty(s_hold.size), np.empty(3 * s_hold.size)
    _kernels.guess_start(
        s_g0, v_g, a_g, s_hold, brake.s, brake.v, path.s, envelope, path.ds, s0, v_bound, x0
    )
    v_hat = v_g
    solution: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
    y0: np.ndarray | None = None
    following = np.isfinite(follow_base)
    parts = speed_qp_parts(config.horizon.steps, config.horizon.dt, config.cost, lim)
    # One QP whose vectors and follow coefficients each solve fills anew (nothing keeps it
    # beyond the solve: the OSQP layer copies what it is given).
    qp = empty_speed_qp(parts)
    follow_max = np.empty(s_hold.size)
    solve_time, iterations = 0.0, 0
    for _ in range(_MAX_BOUND_ITERATIONS):
        # The RSS constraint s + f(v) <= base, f(v) = t_idle v + v^2 / (2 |a_e|), by its
        # tangent at the speed estimate: s + c v <= base - f(v_hat) + c v_hat with
        # c = f'(v_hat). f is convex, so the tangent row is a little looser than f except at
        # v = v_hat, where it is exact; iterating v_hat -> v converges to the exact distance.
        # Never tighter than what the hardest stop achieves (that keeps the QP feasible); the
        # speed bound never below that stop's speed (plus _INTERIOR_MARGIN where it would be).
        # A follow row that the position and speed bounds already imply is dropped: it cannot
        # bind, and left in it would still nudge ADMM's iterates. The rows and the QP's
        # vectors are filled in one compiled call (speed_qp.fill_follow_speed_qp).
        fill_follow_speed_qp(
            qp,
            parts,
            following,
            follow_base,
            v_hat,
            v_bound,
            brake.s,
            brake.v,
            s_hold,
            follow_time,
            rss_decel,
            _INTERIOR_MARGIN,
            s0,
            v0,
            a0,
            follow_max,
        )
        result = solve(qp, x0, config.solver, y0)
        solve_time += result.solve_time_s
        iterations += result.iterations
        # ADMM can stall on nearly degenerate problems (the only feasible plans hug the
        # hardest stop); an iterate that keeps every bound to _USABLE_VIOLATION is used, and
        # reintegrated by the caller so that the motion limits hold exactly.
        usable = (
            result.status == "max_iter" and constraint_violation(qp, result.x) <= _USABLE_VIOLATION
        )
        if not (result.ok or usable):
            return None, solve_time, iterations
        # The solution (s, v, a), positions absolute again and speeds at or above 0. The
        # bounds were placed at estimated positions. Re-place, at the solution's own
        # positions, the bounds it exceeds and the binding ones that are tighter there (the
        # guess runs ahead where the envelope binds, which would stop the plan short of a stop
        # point); the others cannot change the solution. Done when none moved and no followed
        # row's speed moved from its estimate (by _BOUND_TOLERANCE). (One compiled call.)
        s_q, v_q, a_q = np.empty(s_hold.size), np.empty(s_hold.size), np.empty(s_hold.size)
        own = np.empty(s_hold.size)
        solution = (s_q, v_q, a_q)
        if not _kernels.replace_speed_bounds(
            result.x,
            s0,
            v_hat,
            v_bound,
            brake.v,
            follow_max,
            path.s,
            envelope,
            path.ds,
            _BOUND_TOLERANCE,
            s_q,
            v_q,
            a_q,
            own,
        ):
            break
        v_bound, v_hat = own, v_q
        x0, y0 = result.x.copy(), result.y.copy()
    return solution, solve_time, iterations


@functools.lru_cache(maxsize=4096)
def free_plan(road: RoadContext, v0: float, config: PlannerConfig) -> SpeedSolution:
    """The plan of the empty scene (the counterfactual reference), cached: every object that
    does not constrain the plan returns exactly this."""
    return solve_speed(road, v0, config)


@functools.lru_cache(maxsize=4096)
def ego_timing(
    road: RoadContext, v0: float, config: PlannerConfig, length: float, width: float
) -> EgoTiming:
    """When the ego of the free plan reaches each s (timing_of the free plan, cached per ego)."""
    return timing_of(road, v0, free_plan(road, v0, config), config, length, width)


def timing_of(
    road: RoadContext,
    v0: float,
    plan: SpeedSolution,
    config: PlannerConfig,
    length: float,
    width: float,
    continued: bool = True,
) -> EgoTiming:
    """When the ego of a speed plan from speed v0 [m/s] reaches each s: the plan, then a Ruckig
    continuation under the comfortable envelope from its last state up to the obstacle
    analysis horizon (beyond the horizon the plan is not known; a plan held at a stop goes on
    from there); with the ego's hardest stop. Not `continued`: the plan alone (the same times
    up to plan.s[-1], inf beyond)."""
    dt = config.horizon.dt
    if not continued:
        return _timing(road, v0, plan.s, np.arange(plan.s.size) * dt, config, length, width)
    continuation = _continuation(road, plan, config)
    if continuation is None:
        lim = tier_named(config.limits, "comfortable").limits
        s_all, t_all = continued_positions(
            road, plan, _extension_times(config, plan.s.size), lim, dt
        )
        return _timing(road, v0, s_all, t_all, config, length, width)
    size = plan.s.size + continuation[8].size - 1
    s_all, t_all = np.empty(size), np.empty(size)
    kept = _kernels.continued_timing(continuation, s_all, t_all)
    return _kept_timing(road, v0, s_all[:kept], t_all[:kept], config, length, width)


# A plan's continuation as planner._kernels.continued_timing reads it: Ruckig's phases
# (durations, p, v, a, j), ramp_t, plan_s, dt, t_ext, path_s, envelope, ds, v_end, v_target.
Continuation = tuple[
    Sequence[float],
    Sequence[float],
    Sequence[float],
    Sequence[float],
    Sequence[float],
    np.ndarray,
    np.ndarray,
    float,
    np.ndarray,
    np.ndarray,
    np.ndarray,
    float,
    float,
    float,
]


def _extension_times(config: PlannerConfig, size: int) -> np.ndarray:
    """The times [s] after the end of a plan of `size` samples at which timing_of continues
    it: up to the obstacle analysis horizon, and 2 s more."""
    dt = config.horizon.dt
    extra = max(config.obstacles.analysis_horizon - size * dt, 0.0) + 2.0
    return _step_times(int(np.ceil(extra / dt)) + 1, dt)


def _continuation(
    road: RoadContext, plan: SpeedSolution, config: PlannerConfig
) -> Continuation | None:
    """timing_of's continuation of a plan beyond its end as planner._kernels.continued_timing
    reads it (its first argument): initial_guess from the plan's last state under
    the comfortable limits and their envelope, in its usual case, a Ruckig profile of seven
    phases; None for a profile with a braking pre-phase, or none (continued_positions then
    gives the same bit for bit)."""
    lim = tier_named(config.limits, "comfortable").limits
    t_ext = _extension_times(config, plan.s.size)
    path, envelope = road.path, road.envelopes[-lim.min_accel]
    s_end, v_end, a_end = float(plan.s[-1]), float(plan.v[-1]), float(plan.a[-1])
    v_target, ramp_t, phases = _ramp_phases(path, t_ext, s_end, v_end, a_end, lim)
    if phases is None:
        return None
    return (
        *phases,
        ramp_t,
        np.ascontiguousarray(plan.s, dtype=float),
        config.horizon.dt,
        t_ext,
        path.s,
        envelope,
        path.ds,
        v_end,
        v_target,
    )


def continued_positions(
    road: RoadContext, plan: SpeedSolution, t_ext: np.ndarray, lim: MotionLimits, dt: float
) -> tuple[np.ndarray, np.ndarray]:
    """The positions [m] and times [s] of a speed plan (N+1 samples at k dt) continued by
    initial_guess from its last state under the limits `lim` and the road's envelope of their
    deceleration, at t_ext (T,) [s] after its end: each (N + T,) (the continuation's first
    sample, the plan's last, once). timing_of computes the same in one compiled call."""
    s_ext, _, _ = initial_guess(
        road.path,
        road.envelopes[-lim.min_accel],
        t_ext,
        float(plan.s[-1]),
        float(plan.v[-1]),
        float(plan.a[-1]),
        lim,
    )
    s_all = np.concatenate([plan.s, s_ext[1:]])
    t_plan = np.arange(plan.s.size) * dt
    t_all = np.concatenate([t_plan, plan.s.size * dt - dt + t_ext[1:]])
    return s_all, t_all


@functools.lru_cache(maxsize=16)
def _step_times(count: int, dt: float) -> np.ndarray:
    """(count,) times k dt [s], k = 0..count-1 (read-only)."""
    times = np.arange(count) * dt
    times.setflags(write=False)
    return times


def _timing(
    road: RoadContext,
    v0: float,
    s: np.ndarray,
    t: np.ndarray,
    config: PlannerConfig,
    length: float,
    width: float,
) -> EgoTiming:
    """The EgoTiming of positions s (M,) [m] at times t (M,) [s] (the first time at each
    position: samples where the ego stands are dropped), with the hard tier's stop."""
    keep = np.concatenate([[True], np.diff(s) > 1.0e-9])
    return _kept_timing(road, v0, s[keep], t[keep], config, length, width)


def _kept_timing(
    road: RoadContext,
    v0: float,
    s: np.ndarray,
    t: np.ndarray,
    config: PlannerConfig,
    length: float,
    width: float,
) -> EgoTiming:
    """The EgoTiming of increasing positions s (M,) [m] at times t (M,) [s], with the hard
    tier's stop (s and t are made read-only)."""
    s.setflags(write=False)
    t.setflags(write=False)
    stop = hardest_stop(road, v0, config, tier_named(config.limits, "hard").limits)
    return EgoTiming(s, t, length, width, stop.t, stop.s)


def _reintegrate(
    a: np.ndarray, s0: float, v0: float, a0: float, lim: MotionLimits, dt: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The QP solution made exactly consistent: its jerks clipped to the tier's limits, the
    accelerations to theirs, then integrated with the QP's own constant-jerk dynamics from the
    initial state (the speed held at 0, and the position where it is, where it would turn
    negative; the accelerations are left as they are there, within their limits, so that a
    plan that waits and then goes still goes). ADMM meets the limits only to its tolerance (a
    few hundredths); this removes that, and moves positions by centimetres at most. The loop
    runs in the compiled planner._kernels."""
    jerk_lo, jerk_hi = lim.min_jerk * dt, lim.max_jerk * dt
    s, v, acc = np.empty(a.size), np.empty(a.size), np.empty(a.size)
    _kernels.reintegrate(
        np.ascontiguousarray(a, dtype=float),
        float(s0),
        float(v0),
        float(a0),
        lim.min_accel,
        lim.max_accel,
        jerk_lo,
        jerk_hi,
        dt,
        s,
        v,
        acc,
    )
    return s, v, acc


def _rss(v: np.ndarray, idle_time: float, decel: float) -> np.ndarray:
    """The ego's part of the RSS distance, v t_idle + v^2 / (2 |a_e|) [m]."""
    return v * idle_time + v**2 / (2.0 * decel)


def _satisfies(
    free: SpeedSolution, constraints: ObstacleConstraints, road: RoadContext, cfg: PlannerConfig
) -> bool:
    """Whether the free plan already keeps every object constraint. Then adding them leaves the
    (convex) problem's optimum where it was, and the plan is exactly the free plan."""
    if free.status is not PlanStatus.OK:
        return False
    if (free.s > constraints.s_max).any() or (free.s > constraints.contact).any():
        return False
    rss = (
        free.s + cfg.obstacles.idle_time * free.v + free.v**2 / (2.0 * -cfg.obstacles.ego_min_accel)
    )
    if (rss > constraints.follow_base).any():
        return False
    if constraints.stop_s:
        decel, jerk = -cfg.limits.min_accel, -cfg.limits.min_jerk
        envelope = stop_envelope(road, min(constraints.stop_s), decel, jerk)
        if (free.v > _bounds_at(envelope, road.path, free.s) + _BOUND_TOLERANCE).any():
            return False
    return True


def _same_speed_problem(a: ObstacleConstraints, b: ObstacleConstraints) -> bool:
    """Whether solve_speed gives the same plan under a and b: the same holds, RSS bases and
    boxes, and the same nearest stop (the only one it uses)."""
    return (
        np.array_equal(a.s_max, b.s_max)
        and np.array_equal(a.follow_base, b.follow_base)
        and np.array_equal(a.contact, b.contact)
        and min(a.stop_s, default=math.inf) == min(b.stop_s, default=math.inf)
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


def _failed_passes(
    prepared: PreparedScene,
    analysis: SceneAnalysis,
    objects: ObjectTracks,
    solution: SpeedSolution,
) -> list[int]:
    """The objects of `analysis` (at their indices in `objects`) decided `pass` that the ego of
    `solution` no longer passes first: each decided again, as analyse decides it, with the
    timing of that plan instead of the free plan's."""
    passing = [j for j, p in enumerate(analysis.parts) if p.decision.decision is Decision.PASS]
    if not passing:
        return []
    cfg, road, ego = prepared.config, prepared.road, prepared.scenario.ego
    # Each decision asks when the ego reaches positions up to its zone's end (plus half the
    # ego's length); the continuation beyond the plan is built only when one lies beyond it.
    zones = [analysis.parts[j].decision.zone for j in passing]
    reach = max(z[1] for z in zones if z is not None) + 0.5 * ego.length
    continued = reach > solution.s[-1]
    s_end = road.s_goal + 0.5 * ego.length
    # (Only the decisions are needed: all of them in one compiled call, with the plan's
    # continuation where it has the usual form.)
    continuation = _continuation(road, solution, cfg) if continued else None
    if continuation is not None:
        stop = hardest_stop(road, ego.speed, cfg, tier_named(cfg.limits, "hard").limits)
        decisions = continued_pass_decisions(
            prepared.lane_map,
            road.path,
            analysis.occupancy,
            passing,
            continuation,
            (stop.t, stop.s),
            ego.length,
            road.s0,
            prepared.t,
            cfg.obstacles,
            s_end=s_end,
        )
    else:
        timing = timing_of(road, ego.speed, solution, cfg, ego.length, ego.width, continued)
        decisions = object_decisions(
            prepared.lane_map,
            road.path,
            analysis.occupancy,
            passing,
            timing,
            road.s0,
            prepared.t,
            cfg.obstacles,
            s_end=s_end,
        )
    return [j for j, d in zip(passing, decisions, strict=True) if d is not Decision.PASS]


def _decide_again(
    prepared: PreparedScene,
    analysis: SceneAnalysis,
    objects: ObjectTracks,
    rows: Sequence[int],
    timing: EgoTiming,
    change: str,
) -> list[ObjectConstraint]:
    """The objects at `rows` of `analysis` (and of `objects`) decided again as analyse decides
    them, with the ego's `timing`: forced to yield ('force_yield', in one compiled call) or
    nudged ('nudged')."""
    road, ego = prepared.road, prepared.scenario.ego
    if change == "nudged":
        return [nudged_part(objects.ids[j], prepared.t.size) for j in rows]
    assert change == "force_yield", change
    return object_constraints(
        prepared.lane_map,
        road.path,
        analysis.occupancy,
        rows,
        [objects.ids[j] for j in rows],
        timing,
        road.s0,
        prepared.t,
        prepared.config.obstacles,
        [True] * len(rows),
        s_end=road.s_goal + 0.5 * ego.length,
    )


@dataclass(frozen=True, eq=False)
class PreparedScene:
    """A scene analysed once, to plan it and any of its counterfactuals (subsets of its
    objects) without repeating the routing, the empty-scene plan or the objects' analysis.

    Attributes:
        scenario: The scene.
        config: The planner configuration.
        road: Route, path and speed limits of the ego.
        free: The empty-scene speed plan (the counterfactual reference).
        timing: When the free plan reaches each s (None without objects).
        analysis: Every object's occupancy and own constraint (None without objects).
        t: (N+1,) the planner's time grid [s].
        lane_map: The scene's map (for the objects' right of way).
    """

    scenario: Scenario
    config: PlannerConfig
    road: RoadContext
    free: SpeedSolution
    timing: EgoTiming | None
    analysis: SceneAnalysis | None
    t: np.ndarray
    lane_map: LaneMap


def prepare(scenario: Scenario, config: PlannerConfig | None = None) -> PreparedScene:
    """Routes the ego, plans the empty scene and analyses each object on its own."""
    cfg = config or _DEFAULT_CONFIG
    ego = scenario.ego
    road = road_context(
        scenario.map,
        (ego.x, ego.y),
        ego.heading,
        (ego.goal_x, ego.goal_y),
        cfg.horizon.path_resolution,
        cfg.limits,
    )
    t = np.arange(cfg.horizon.steps + 1) * cfg.horizon.dt
    free = free_plan(road, ego.speed, cfg)
    timing: EgoTiming | None = None
    analysis: SceneAnalysis | None = None
    lane_map = road.lane_map
    if len(scenario.objects):
        timing = ego_timing(road, ego.speed, cfg, ego.length, ego.width)
        analysis = analyse(
            lane_map,
            road.path,
            scenario.objects,
            timing,
            road.s0,
            t,
            cfg.obstacles,
            s_end=road.s_goal + 0.5 * ego.length,
        )
    return PreparedScene(scenario, cfg, road, free, timing, analysis, t, lane_map)


def plan_prepared(
    prepared: PreparedScene, objects: Sequence[int] | np.ndarray | None = None
) -> PlanResult:
    """Plans a prepared scene with all its objects, or only those at the indices `objects`
    (a counterfactual: the scene itself is not changed)."""
    return _plan_prepared(prepared, objects, time.perf_counter())


def _plan_prepared(
    prepared: PreparedScene, objects: Sequence[int] | np.ndarray | None, start: float
) -> PlanResult:
    """plan_prepared, its plan_time_s counted from `start` (time.perf_counter) [s]."""
    road, t = prepared.road, prepared.t
    ego = prepared.scenario.ego
    solution = prepared.free
    decisions: tuple[ObjectDecision, ...] = ()
    collisions: tuple[str, ...] = ()
    lateral: LateralPlan | None = None
    # All the objects: the scene's own tracks and analysis (no copies).
    index = None if objects is None else np.asarray(objects, dtype=int)
    present = (
        prepared.scenario.objects if index is None else prepared.scenario.objects.subset(index)
    )
    if prepared.analysis is not None and len(present):
        solution, decisions, lateral = _plan_with_objects(prepared, index, present)
    if lateral is None:
        d = _lateral_offsets(solution.s, road.s0, road.d0, ego.speed)
    else:
        d = lateral.at(solution.s)
    trajectory = _trajectory(road.path, t, solution.s, solution.v, solution.a, d)
    if prepared.analysis is not None and len(present):
        collisions = _box_collisions(trajectory, ego, present)
    return PlanResult(
        status=solution.status,
        trajectory=trajectory,
        solve_time_s=solution.solve_time_s,
        iterations=solution.iterations,
        relaxed=solution.relaxed,
        plan_time_s=time.perf_counter() - start,
        path=road.path,
        decisions=decisions,
        collisions=collisions,
        speed_reused=solution is prepared.free,
    )


def plan(scenario: Scenario, config: PlannerConfig | None = None) -> PlanResult:
    """Plans the ego's trajectory for `scenario`.

    Args:
        scenario: A validated scenario (Scenario.from_dict / Scenario.load).
        config: Planner configuration; defaults to PlannerConfig().

    Returns:
        The plan. Invalid input was rejected when the scenario was built; an infeasible QP gives
        a jerk-limited emergency stop with status `fallback`, never an exception.
    """
    start = time.perf_counter()
    return _plan_prepared(prepare(scenario, config), None, start)


def _plan_with_objects(
    prepared: PreparedScene, index: np.ndarray | None, objects: ObjectTracks
) -> tuple[SpeedSolution, tuple[ObjectDecision, ...], LateralPlan | None]:
    """Decisions, the constrained speed plan and a lateral nudge if any, for the objects at
    `index` (None: all; `objects`, the scene's objects at `index`)."""
    assert prepared.analysis is not None and prepared.timing is not None
    cfg, road, free = prepared.config, prepared.road, prepared.free
    timing = prepared.timing
    ego = prepared.scenario.ego
    analysis = prepared.analysis if index is None else prepared.analysis.subset(index)

    def redo(rows: Sequence[int], change: str) -> SceneAnalysis:
        """The analysis with the objects at `rows` decided again: forced to yield
        ('force_yield') or nudged ('nudged')."""
        parts = list(analysis.parts)
        for j, part in zip(
            rows, _decide_again(prepared, analysis, objects, rows, timing, change), strict=True
        ):
            parts[j] = part
        return SceneAnalysis(analysis.occupancy, tuple(parts), analysis.t_analysis, analysis.t_plan)

    constraints = combine(analysis)
    lateral, nudged = _nudge(objects, ego, road, constraints, prepared.lane_map, cfg)
    if nudged:
        analysis = redo(nudged, "nudged")
        constraints = combine(analysis)
    solution = free
    if constraints.active and not _satisfies(free, constraints, road, cfg):
        solution = solve_speed(road, ego.speed, cfg, constraints)
    # The QP time and iterations of every solve made for this plan (not only the last).
    spent, iterations, solved_again = solution.solve_time_s, solution.iterations, False
    # The pass decisions were taken against the free plan. Where other objects slow the ego
    # down, each is decided again against the constrained plan by its own criterion (a
    # crossing cleared with the time margins, a merge point passed before the object enters);
    # those the ego no longer passes first are yielded to (or followed), and the plan made
    # again, until every pass still holds. An emergency stop (fallback) is not made again:
    # more constraints cannot give a QP solution where fewer gave none, and the stop is the
    # same whatever the constraints. Nor is a plan whose speed problem the new decisions leave
    # as it was (often: the leads that slowed the ego down hold it behind the crossing for
    # longer than the yield would): every other pass was decided against it.
    for _ in range(len(objects)):
        if solution is free or solution.status is PlanStatus.FALLBACK:
            break
        failed = _failed_passes(prepared, analysis, objects, solution)
        if not failed:
            break
        analysis = redo(failed, "force_yield")
        before, constraints = constraints, combine(analysis)
        if _same_speed_problem(before, constraints):
            break
        solution = solve_speed(road, ego.speed, cfg, constraints)
        spent, iterations = spent + solution.solve_time_s, iterations + solution.iterations
        solved_again = True
    if solved_again:
        solution = SpeedSolution(
            solution.s, solution.v, solution.a, solution.status, solution.relaxed, spent, iterations
        )
    return solution, constraints.decisions, lateral


def _nudge(
    objects: ObjectTracks,
    ego: EgoState,
    road: RoadContext,
    constraints: ObstacleConstraints,
    lane_map: LaneMap,
    cfg: PlannerConfig,
) -> tuple[LateralPlan | None, tuple[int, ...]]:
    """A lateral plan around the static objects the ego would stop for, when each leaves
    room in the lane (with the indices of those 'nudged' objects); else (None, ())."""
    if not cfg.nudge.enabled:
        return None, ()
    stopping = [i for i, d in enumerate(constraints.decisions) if d.decision is Decision.STOP]
    if not stopping:
        return None, ()
    obstacles: list[NudgeObstacle] = []
    ranges: list[tuple[float, float]] = []
    path = road.path
    half_lane = np.inf
    for i in stopping:
        pts = objects.traj[i][objects.valid[i]]
        motion = np.max(np.hypot(*(pts - [objects.x[i], objects.y[i]]).T), initial=0.0)
        if objects.speed[i] >= cfg.nudge.static_speed or motion >= cfg.nudge.static_motion:
            return None, ()
        corners = box_corners(
            objects.x[i], objects.y[i], objects.heading[i], objects.length[i], objects.width[i]
        )
        cs, cd = path.to_frenet(corners)
        ob = NudgeObstacle(float(cs.min()), float(cs.max()), float(cd.min()), float(cd.max()))
        at = int(np.clip(np.searchsorted(path.s, ob.s_lo), 0, path.s.size - 1))
        half_lane = min(
            half_lane, 0.5 * lane_map.lanes[path.lane_ids[int(path.lane_index[at])]].width
        )
        room = ego_offset_range(ob, half_lane, ego.width, cfg.nudge)
        if room is None:
            return None, ()
        obstacles.append(ob)
        ranges.append(room)
    lateral = plan_lateral(
        road.s0,
        road.d0,
        obstacles,
        ranges,
        half_lane,
        ego.length,
        ego.width,
        cfg.nudge,
        cfg.solver,
    )
    if lateral is None:
        return None, ()
    return lateral, tuple(stopping)


def clear_ego_caches() -> None:
    """Empties what the planner keeps per ego state (free plans, tier starts, timings), not the
    routes or the OSQP objects: the next plan of any ego solves its empty scene again."""
    free_plan.cache_clear()
    tier_start.cache_clear()
    stopping_start.cache_clear()
    stop_envelope.cache_clear()
    hardest_stop.cache_clear()
    ego_timing.cache_clear()


def clear_caches() -> None:
    """Empties the planner's caches (road contexts, per-ego plans, and this thread's OSQP
    objects). Plans do not depend on them: the same input gives the same output with or
    without."""
    road_context.cache_clear()
    clear_ego_caches()
    clear_qp_cache()


_DEFAULT_CONFIG = PlannerConfig()
