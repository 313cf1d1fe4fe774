"""The speed planner on a free road: known answers on the built-in T-junction."""

from __future__ import annotations

import collections
import json
import math
import threading
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from planner import PlannerConfig, PlanStatus, Scenario, plan
from planner.config import (
    ConfigError,
    HorizonConfig,
    LimitsConfig,
    SolverConfig,
    installed_solvers,
)
from planner.frenet import ReferencePath
from planner.guess import GuessRamp, guess_ramp, guess_ramp_numpy, initial_guess
from planner.obstacles import EgoTiming, continued_pass_decisions, object_decisions
from planner.prepared import prepare
from planner.profiles import emergency_stop, time_parameterise
from planner.result import _box_collisions, _trajectory
from planner.road import RoadContext
from planner.scenario import EgoState, boxes_overlap
from planner.speed_solve import (
    SpeedSolution,
    _keeps_road_limit,
    hardest_stop,
    stop_envelope,
    tier_named,
)
from planner.timing import _continuation, continued_positions, timing_of

DT = 0.1
V_LIMIT = 13.89  # [m/s] every lane of town01_t
TOL_A = 0.02  # [m/s^2] solver tolerance on acceleration limits
TOL_J = 0.1  # [m/s^3] on jerk limits (differences of accelerations over 0.1 s)
EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def scene(x: float, y: float, heading: float, speed: float, goal: tuple[float, float]) -> Scenario:
    return Scenario.from_dict(
        {
            "map": "town01_t",
            "ego": {
                "x": x,
                "y": y,
                "heading": heading,
                "speed": speed,
                "goal": {"x": goal[0], "y": goal[1]},
            },
            "objects": [],
        }
    )


def jerk(result_accel: np.ndarray, a0: float = 0.0) -> np.ndarray:
    return np.diff(np.concatenate([[a0], result_accel])) / DT


SOUTH = -math.pi / 2


def test_free_road_at_the_limit_keeps_the_limit_and_the_lane_centre() -> None:
    result = plan(scene(-2.0, 40.0, SOUTH, V_LIMIT, (-2.0, -250.0)))
    tr = result.trajectory
    assert result.status is PlanStatus.OK
    assert result.relaxed == ()
    assert tr.t.shape == (50,)
    np.testing.assert_allclose(tr.t, DT * np.arange(1, 51))
    np.testing.assert_allclose(tr.speed, V_LIMIT, atol=1e-3)
    np.testing.assert_allclose(tr.x, -2.0, atol=1e-6)
    np.testing.assert_allclose(tr.heading, SOUTH, atol=1e-6)
    # 5 s at 13.89 m/s: the ego ends 69.45 m further south.
    np.testing.assert_allclose(tr.y, 40.0 - V_LIMIT * tr.t, atol=0.05)


def test_standstill_start_accelerates_within_the_comfortable_limits() -> None:
    result = plan(scene(-2.0, 250.0, SOUTH, 0.0, (-2.0, -250.0)))
    tr = result.trajectory
    assert result.status is PlanStatus.OK and result.relaxed == ()
    assert np.all(np.diff(tr.speed) >= -1e-3)
    assert tr.speed[-1] > 3.5  # 1 s jerk ramp, then 1 m/s^2: ~4.5 m/s after 5 s
    assert np.all(tr.accel <= 1.0 + TOL_A)
    assert np.all(np.abs(jerk(tr.accel)) <= 1.0 + TOL_J)
    np.testing.assert_allclose(tr.x, -2.0, atol=1e-6)


def test_left_turn_from_the_stem_slows_to_the_curve_speed_before_the_turn() -> None:
    result = plan(scene(-30.0, -2.0, 0.0, 6.0, (2.0, 250.0)))
    tr, path = result.trajectory, result.path
    assert result.status is PlanStatus.OK and result.relaxed == ()
    kappa = np.abs(np.interp(tr.s, path.s, path.curvature))
    in_turn = kappa > 0.05
    assert in_turn.any(), "the plan should reach the turn within 5 s"
    curve_limit = np.sqrt(1.0 / kappa[in_turn])
    assert np.all(tr.speed[in_turn] <= np.maximum(curve_limit, 2.0) + 0.3)
    first = int(np.argmax(in_turn))
    assert tr.speed[first] < 6.0 - 2.0  # slowed down before entering the turn
    assert np.all(tr.accel >= -1.0 - TOL_A)
    # It ends up heading north on the top arm's lane (x = +2) or on the way there.
    assert tr.x[-1] > -8.0


def test_a_turn_too_near_to_brake_for_is_taken_no_slower_than_the_lateral_filter_s_floor() -> None:
    # Autoware's lateral acceleration filter never sets the curve limit below the ego braking
    # from its state at 1 m/s^3 down to 2.5 m/s^2: at 12 m/s 30 m before the stem's left turn
    # the ego cannot slow to sqrt(a_lat / kappa) there and takes it faster than a floor of
    # -10 m/s^2 (which binds nowhere) lets it; at 6 m/s it can, and the floor changes nothing.
    no_floor = PlannerConfig(limits=LimitsConfig(lateral_filter_min_accel=-10.0))
    fast = plan(scene(-30.0, -2.0, 0.0, 12.0, (2.0, 250.0)))
    braked = plan(scene(-30.0, -2.0, 0.0, 12.0, (2.0, 250.0)), no_floor)
    tr, path = fast.trajectory, fast.path
    kappa = np.abs(np.interp(tr.s, path.s, path.curvature))
    in_turn = kappa > 0.05
    assert fast.status is PlanStatus.OK and in_turn.any()
    assert np.max(tr.speed[in_turn] / np.sqrt(1.0 / kappa[in_turn])) > 1.5
    assert tr.speed.min() > braked.trajectory.speed.min() + 0.5
    assert tr.accel.min() >= -2.5 - TOL_A
    slow = plan(scene(-30.0, -2.0, 0.0, 6.0, (2.0, 250.0)))
    slow_braked = plan(scene(-30.0, -2.0, 0.0, 6.0, (2.0, 250.0)), no_floor)
    assert np.array_equal(slow.trajectory.speed, slow_braked.trajectory.speed)


def test_speed_never_exceeds_the_road_limit_envelope() -> None:
    for args in [
        (-120.0, -2.0, 0.0, V_LIMIT, (2.0, 250.0)),
        (2.0, -60.0, math.pi / 2, 10.0, (-250.0, 2.0)),
    ]:
        result = plan(scene(*args))
        tr, path = result.trajectory, result.path
        kappa = np.abs(np.interp(tr.s, path.s, path.curvature))
        limit = np.minimum(V_LIMIT, np.maximum(np.sqrt(1.0 / np.maximum(kappa, 1e-9)), 2.0))
        assert np.all(tr.speed <= limit + 0.3)


def test_a_near_goal_stops_smoothly_at_the_goal() -> None:
    # 8 m/s, goal 25 m ahead: too close for -1 m/s^2 (36 m), fine for the hard limits (20 m).
    # An 8 s horizon sees the whole stop.
    config = PlannerConfig(horizon=HorizonConfig(steps=80))
    result = plan(scene(-2.0, -200.0, SOUTH, 8.0, (-2.0, -225.0)), config)
    tr = result.trajectory
    assert result.status is PlanStatus.OK
    assert result.relaxed == ("accel_jerk",)
    assert tr.speed[-1] < 0.05
    assert tr.y[-1] == pytest.approx(-225.0, abs=0.5)
    assert np.all(tr.y >= -225.0 - 0.05)
    assert np.all(tr.accel >= -2.5 - TOL_A)
    assert np.all(np.abs(jerk(tr.accel)) <= 1.5 + TOL_J)
    assert np.all(np.diff(tr.speed) <= 1e-3)
    # The default 5 s plan of the same scene is the same stop, cut at 5 s.
    short = plan(scene(-2.0, -200.0, SOUTH, 8.0, (-2.0, -225.0))).trajectory
    assert short.y[-1] - (-225.0) < 2.0 and short.speed[-1] < 1.5
    assert np.all(short.y >= -225.0)


def test_a_goal_beyond_the_horizon_leaves_a_state_that_can_still_stop() -> None:
    # 80 m ahead at 13.89 m/s: the stop takes more than 5 s.
    result = plan(scene(-2.0, -150.0, SOUTH, V_LIMIT, (-2.0, -230.0)))
    tr = result.trajectory
    assert result.status is PlanStatus.OK
    remaining = tr.y[-1] - (-230.0)
    t = np.linspace(0.0, 20.0, 401)
    stop = emergency_stop(t, 0.0, tr.speed[-1], tr.accel[-1], -2.5, 1.5)
    assert stop.v[-1] == 0.0
    assert stop.s[-1] <= remaining + 0.3
    assert np.all(tr.accel >= -2.5 - TOL_A)


def test_an_initial_lateral_offset_returns_to_the_lane_centre() -> None:
    result = plan(scene(-2.6, 40.0, SOUTH, 10.0, (-2.0, -250.0)))
    tr = result.trajectory
    assert tr.x[0] == pytest.approx(-2.6, abs=0.05)
    np.testing.assert_allclose(tr.x[-10:], -2.0, atol=1e-6)
    assert np.all(np.diff(tr.x) >= -1e-9)  # monotone return, no overshoot


def test_the_same_input_gives_the_same_output_whatever_was_planned_before() -> None:
    scenes = [
        scene(-2.0, 40.0, SOUTH, V_LIMIT, (-2.0, -250.0)),
        scene(-2.0, 250.0, SOUTH, 0.0, (-2.0, -250.0)),
        scene(-30.0, -2.0, 0.0, 6.0, (2.0, 250.0)),
        scene(-2.0, -200.0, SOUTH, 8.0, (-2.0, -225.0)),
    ]
    first = [plan(s).trajectory for s in scenes]
    rng = np.random.default_rng(7)
    for _ in range(3):
        order = rng.permutation(len(scenes))
        for i in order:
            again = plan(scenes[i]).trajectory
            for name in ("x", "y", "speed", "heading"):
                assert np.array_equal(getattr(again, name), getattr(first[i], name)), name


@pytest.mark.parametrize("solver", ["clarabel", "daqp"])
def test_another_qp_solver_through_qpsolvers_gives_the_same_plan(solver: str) -> None:
    sc = scene(-30.0, -2.0, 0.0, 6.0, (2.0, 250.0))
    reference = plan(sc).trajectory
    other = plan(sc, PlannerConfig(solver=SolverConfig(name=solver))).trajectory
    assert np.abs(other.xy - reference.xy).max() < 0.1


def test_an_unknown_qp_solver_is_refused_naming_the_installed_ones() -> None:
    with pytest.raises(ConfigError, match=r"'solver.name' = 'no-such-solver'.*installed: .*osqp"):
        PlannerConfig(solver=SolverConfig(name="no-such-solver"))
    assert {"osqp", "clarabel", "daqp"} <= set(installed_solvers())


def test_a_qp_solver_stopped_at_its_first_iteration_falls_back_to_an_emergency_stop() -> None:
    """(A free road at the limit needs no QP: the stopped car's scene does.)"""
    result = plan(
        Scenario.load(EXAMPLES / "stopped_car_ahead.json"),
        PlannerConfig(solver=SolverConfig(max_iter=1, check_termination=1)),
    )
    tr = result.trajectory
    assert result.status is PlanStatus.FALLBACK
    assert "qp" in result.relaxed
    assert np.all(np.isfinite(tr.x)) and np.all(np.diff(tr.speed) <= 1e-9)
    assert np.all(tr.accel >= -2.5 - 1e-9)


def test_tiers_are_found_by_name_with_the_configured_limits() -> None:
    limits = LimitsConfig()
    hard = tier_named(limits, "hard").limits
    assert (hard.min_accel, hard.max_jerk) == (limits.hard_min_accel, limits.hard_max_jerk)
    assert tier_named(limits, "comfortable").limits.min_accel == limits.min_accel
    assert tier_named(limits, "hard_speed").raise_speed_bound
    with pytest.raises(KeyError, match="no limit tier 'harder'"):
        tier_named(limits, "harder")


def _timing_egos() -> list[Scenario]:
    return [
        scene(-2.0, 40.0, SOUTH, V_LIMIT, (-2.0, -250.0)),  # straight on through the junction
        scene(-2.0, 250.0, SOUTH, 0.0, (-2.0, -250.0)),  # from rest
        scene(-30.0, -2.0, 0.0, 6.0, (2.0, 250.0)),  # the stem, turning left
        scene(-2.0, -200.0, SOUTH, 8.0, (-2.0, -225.0)),  # a goal 25 m ahead
    ]


def test_the_compiled_timing_continuation_is_its_numpy_form_bit_for_bit() -> None:
    """timing_of continues a plan in one compiled call; continued_positions is the numpy
    form it replaced. Plans ending anywhere along the path, at any speed and acceleration
    (standing, at the limit, braking hard, past the goal), give the same arrays bit for bit."""
    cfg = PlannerConfig()
    lim = tier_named(cfg.limits, "comfortable").limits
    dt = cfg.horizon.dt
    rng = np.random.default_rng(11)
    compared = 0
    for sc in _timing_egos():
        prepared = prepare(sc, cfg)
        road, ego = prepared.road, sc.ego
        for _ in range(60):
            n1 = int(rng.choice([cfg.horizon.steps + 1, 20, 2]))
            s_end = float(rng.uniform(road.s0, road.path.s[-1] + 5.0))
            v_end = float(rng.choice([0.0, V_LIMIT, rng.uniform(0.0, 16.0)]))
            a_end = float(rng.choice([0.0, -2.5, rng.uniform(-3.0, 2.0)]))
            s = np.linspace(road.s0, s_end, n1)
            plan_end = SpeedSolution(
                s, np.full(n1, v_end), np.full(n1, a_end), PlanStatus.OK, (), 0.0, 0
            )
            got = timing_of(road, (ego.speed, 0.0), plan_end, cfg, ego.length, ego.width)
            extra = max(cfg.obstacles.analysis_horizon - n1 * dt, 0.0) + 2.0
            t_ext = np.arange(int(np.ceil(extra / dt)) + 1) * dt
            s_all, t_all = continued_positions(road, plan_end, t_ext, lim, cfg)
            expected = timing_of_positions(road, ego.speed, s_all, t_all, cfg, ego)
            assert np.array_equal(got.s, expected.s) and np.array_equal(got.t, expected.t)
            assert got.stop_t is expected.stop_t
            compared += 1
    assert compared == 240


def timing_of_positions(
    road: RoadContext, v0: float, s: np.ndarray, t: np.ndarray, cfg: PlannerConfig, ego: EgoState
) -> EgoTiming:
    """The EgoTiming of positions s at times t, as the numpy timing_of built it."""
    keep = np.concatenate([[True], np.diff(s) > 1.0e-9])
    stop = hardest_stop(road, v0, 0.0, cfg, tier_named(cfg.limits, "hard").limits)
    return EgoTiming(s[keep], t[keep], ego.length, ego.width, stop.t, stop.s)


def test_the_timing_of_a_plan_at_the_limit_goes_on_at_the_limit() -> None:
    """A plan that ends cruising at the road's limit is continued at that speed: the ego
    reaches each further metre 1 / 13.89 s later, up to the analysis horizon and 2 s more."""
    cfg = PlannerConfig()
    sc = _timing_egos()[0]
    prepared = prepare(sc, cfg)
    free, road = prepared.free, prepared.road
    timing = timing_of(road, (sc.ego.speed, 0.0), free, cfg, sc.ego.length, sc.ego.width)
    beyond = timing.s > free.s[-1]
    assert beyond.sum() > 50
    speed = np.diff(timing.s[beyond]) / np.diff(timing.t[beyond])
    np.testing.assert_allclose(speed, V_LIMIT, atol=1e-3)
    assert timing.t[-1] == pytest.approx(cfg.obstacles.analysis_horizon + 2.0, abs=0.11)


def test_the_collision_check_is_boxes_overlap_at_the_objects_predicted_poses() -> None:
    """_box_collisions (compiled, with its distance prefilter) hits the objects whose box
    boxes_overlap finds on the ego's at some planned step, the objects placed and turned as
    positions_at and headings_at give them: the examples' plans moved sideways and along
    their path by up to 6 m, so that some run into the objects and some pass them."""
    rng = np.random.default_rng(3)
    hits = misses = 0
    for example in sorted(EXAMPLES.glob("*.json")):
        sc = Scenario.load(example)
        if not len(sc.objects):
            continue
        result = plan(sc)
        objs = sc.objects
        for _ in range(25):
            tr = result.trajectory
            moved = replace(
                tr,
                x=tr.x + rng.uniform(-6.0, 6.0),
                y=tr.y + rng.uniform(-6.0, 6.0),
                heading=tr.heading + rng.uniform(-0.5, 0.5),
            )
            got = _box_collisions(moved, sc.ego, objs)
            pos = objs.positions_at(moved.t)
            heading = objs.headings_at(objs.positions_at(np.concatenate([[0.0], moved.t])))[:, 1:]
            ego = (moved.x, moved.y, moved.heading, sc.ego.length, sc.ego.width)
            want = tuple(
                oid
                for i, oid in enumerate(objs.ids)
                if boxes_overlap(
                    ego,
                    (pos[i, :, 0], pos[i, :, 1], heading[i], objs.length[i], objs.width[i]),
                ).any()
            )
            assert got == want, example.name
            hits += len(want)
            misses += len(objs) - len(want)
    assert hits > 20 and misses > 20, (hits, misses)


def _initial_guess_numpy(
    path: ReferencePath,
    envelope: np.ndarray,
    t: np.ndarray,
    s0: float,
    a0: float,
    ramp: GuessRamp,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """initial_guess as numpy computed it (the compiled guess_profile replaced this code)."""
    window = slice(ramp.lo, ramp.hi)
    v_along = np.minimum(envelope[window], ramp.v_along)
    s_guess, v_guess = time_parameterise(path.s[window], v_along, s0, t)
    s_guess = np.minimum(s_guess, path.s[-1])
    a_guess = np.empty_like(v_guess)
    a_guess[1:] = np.diff(v_guess) / np.diff(t)
    a_guess[0] = a0
    return s_guess, v_guess, a_guess


def test_the_compiled_initial_guess_is_its_numpy_form_bit_for_bit() -> None:
    """guess_ramp and initial_guess run in compiled kernels; guess_ramp_numpy and the numpy
    initial guess give the same arrays bit for bit: egos anywhere along their paths, at any
    speed and acceleration (standing, at the limit, braking), under the road's envelope and
    under one with a stop 10-80 m ahead."""
    cfg = PlannerConfig()
    t = np.arange(cfg.horizon.steps + 1) * cfg.horizon.dt
    rng = np.random.default_rng(13)
    compared = 0
    for sc in _timing_egos():
        road = prepare(sc, cfg).road
        for tier in ("comfortable", "hard"):
            lim = tier_named(cfg.limits, tier).limits
            for _ in range(30):
                s0 = float(rng.uniform(road.path.s[0], road.path.s[-1] - 1.0))
                v0 = float(rng.choice([0.0, V_LIMIT, rng.uniform(0.0, 16.0)]))
                a0 = float(rng.choice([0.0, lim.min_accel, rng.uniform(-3.0, 2.0)]))
                got, want = (
                    guess_ramp(road.path, t, (s0, v0, a0), lim, 2.0),
                    guess_ramp_numpy(road.path, t, (s0, v0, a0), lim, 2.0),
                )
                assert (got.lo, got.hi) == (want.lo, want.hi)
                np.testing.assert_array_equal(got.v_along, want.v_along)
                decel = -lim.min_accel
                stop = stop_envelope(road, s0 + float(rng.uniform(10.0, 80.0)), decel, 1.0)
                for envelope in (road.envelopes[decel], stop):
                    guess = initial_guess(road.path, envelope, t, s0, v0, a0, lim, got)
                    expected = _initial_guess_numpy(road.path, envelope, t, s0, a0, want)
                    for g, e in zip(guess, expected, strict=True):
                        np.testing.assert_array_equal(g, e)
                    compared += 1
    assert compared == 480


def test_the_pass_re_check_in_one_call_decides_as_the_continued_timing_does() -> None:
    """The pass re-check's compiled call (obstacles.continued_pass_decisions on the plan's
    continuation) against object_decisions with the EgoTiming timing_of makes: every object of
    the examples, against their free plans and those plans slowed to 85% down to 5%
    (their speeds and progress scaled), ending moving, braking or standing: the same
    decisions, and some of each kind."""
    seen: collections.Counter[str] = collections.Counter()
    for example in sorted(EXAMPLES.glob("*.json")):
        prepared = prepare(Scenario.load(example))
        if prepared.analysis is None:
            continue
        road, cfg, ego = prepared.road, prepared.config, prepared.scenario.ego
        stop = hardest_stop(road, ego.speed, 0.0, cfg, tier_named(cfg.limits, "hard").limits)
        occ = prepared.analysis.occupancy
        rows = list(range(occ.inside.shape[0]))
        free = prepared.free
        for factor in (1.0, 0.85, 0.7, 0.55, 0.4, 0.25, 0.15, 0.05):
            plan_ = replace(
                free,
                s=road.s0 + factor * (free.s - road.s0),
                v=factor * free.v,
                a=factor * free.a,
            )
            continuation = _continuation(road, plan_, cfg)
            if continuation is None:
                seen["numpy continuation"] += 1
                continue
            context = prepared.context
            got = continued_pass_decisions(
                context, occ, rows, continuation, (stop.t, stop.s), ego.length
            )
            timing = timing_of(road, (ego.speed, 0.0), plan_, cfg, ego.length, ego.width)
            want = object_decisions(context, occ, rows, timing)
            assert got == want
            seen.update(d.value for d in want)
    for kind in ("ignore", "stop", "follow", "yield", "pass"):
        assert seen[kind] > 0, seen


def _trajectory_reference(
    path: ReferencePath, s: np.ndarray, d: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """_trajectory's points and headings in numpy, with libm's atan2 (math.atan2) for the
    steps' slopes."""
    x, y, heading = path.to_cartesian(s, d)
    ds, dd = np.zeros_like(s), np.zeros_like(d)
    ds[:-1], dd[:-1] = s[1:] - s[:-1], d[1:] - d[:-1]
    slope = np.array([math.atan2(r, q) if q > 1.0e-6 else 0.0 for r, q in zip(dd, ds, strict=True)])
    return x[1:], y[1:], (heading + slope)[1:]


def test_the_trajectory_is_its_numpy_form_bit_for_bit() -> None:
    """The compiled trajectory (points, and headings with the slope of each step) against its
    numpy form, on the examples' free plans on the lane centre, moved sideways along a wave,
    and held where they stand for a while (steps that do not rise). Its slopes use libm's
    atan2, not numpy's arctan2, whose AVX-512 form differs in the last bit for some inputs."""
    rng = np.random.default_rng(5)
    sloped = 0
    for example in sorted(EXAMPLES.glob("*.json")):
        prepared = prepare(Scenario.load(example))
        road, free = prepared.road, prepared.free
        n1 = free.s.size
        for case in range(4):
            s = free.s.copy()
            d = np.zeros(n1)
            if case >= 1:
                d = rng.uniform(-1.5, 1.5) * np.sin(np.linspace(0.0, rng.uniform(1, 6), n1))
            if case == 3:
                k = int(rng.integers(1, n1 - 5))
                s[k : k + 5] = s[k]
            got = _trajectory(road.path, prepared.t, s, free.v, free.a, d)
            x, y, heading = _trajectory_reference(road.path, s, d)
            np.testing.assert_array_equal(got.x, x)
            np.testing.assert_array_equal(got.y, y)
            np.testing.assert_array_equal(got.heading, heading)
            np.testing.assert_array_equal(got.d, d[1:])
            assert got.t[0] == prepared.t[1] and got.s.size == n1 - 1
            sloped += int((np.diff(d) != 0.0).sum())
    assert sloped > 1_000


def test_plans_made_in_threads_at_once_are_the_plans_made_one_by_one() -> None:
    """Four threads plan the examples at once, in different orders, with the ego at three
    speeds: each plan is bit for bit the one planned alone. (OSQP's extension releases the
    GIL while it works; one solver object shared by two threads corrupted its memory, so each
    thread keeps its own.)"""
    scenes = []
    for example in sorted(EXAMPLES.glob("*.json")):
        data = json.loads(example.read_text())
        for factor in (1.0, 0.6, 1.2):
            data["ego"]["speed"] *= factor
            scenes.append(Scenario.from_dict(data))
            data["ego"]["speed"] /= factor
    alone = [plan(scene).trajectory for scene in scenes]
    differ: list[int] = []

    def work(order: list[int]) -> None:
        for _ in range(3):
            for k in order:
                got = plan(scenes[k]).trajectory
                if not (
                    np.array_equal(got.x, alone[k].x) and np.array_equal(got.speed, alone[k].speed)
                ):
                    differ.append(k)

    orders = [list(range(len(scenes)))[::step] for step in (1, -1, 1, -1)]
    threads = [threading.Thread(target=work, args=(order,)) for order in orders]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert not differ


def test_the_road_limit_check_is_its_numpy_form() -> None:
    """_keeps_road_limit (one compiled call) against the numpy check it replaced: the hardest
    stops of the examples' egos at 0.3 to 1.5 times their speed, against their roads' limits
    and those limits scaled down, kept or broken."""
    rng = np.random.default_rng(21)
    seen: collections.Counter[bool] = collections.Counter()
    for example in sorted(EXAMPLES.glob("*.json")):
        prepared = prepare(Scenario.load(example))
        road, cfg = prepared.road, prepared.config
        for factor in (0.3, 0.8, 1.5):
            for tier in ("comfortable", "hard"):
                brake = hardest_stop(
                    road,
                    factor * prepared.scenario.ego.speed,
                    0.0,
                    cfg,
                    tier_named(cfg.limits, tier).limits,
                )
                for scale in (1.0, float(rng.uniform(0.2, 1.0))):
                    limit = road.road_limit * scale
                    want = not bool((brake.v - np.interp(brake.s, road.path.s, limit) > 0.5).any())
                    assert _keeps_road_limit(brake, limit, road.path, 0.5) == want
                    seen[want] += 1
    assert seen[True] > 10 and seen[False] > 10, seen


def _example(name: str, **ego: float) -> Scenario:
    data = json.loads((EXAMPLES / f"{name}.json").read_text())
    data["ego"].update(ego)
    return Scenario.from_dict(data)


def test_a_plan_starts_from_the_egos_acceleration() -> None:
    # Braking at 2 m/s^2 on a free road at the limit: the comfortable limits (1 m/s^2) cannot
    # hold from there, so the hard tier plans; the braking eases at the hard jerk limit (1.5
    # m/s^3: -1.85 m/s^2 after 0.1 s) and the ego is back at the limit within the 5 s.
    braking = plan(_example("free_road", acceleration=-2.0))
    tr = braking.trajectory
    assert braking.status is PlanStatus.OK and braking.relaxed == ("accel_jerk",)
    assert tr.accel[0] == pytest.approx(-1.85, abs=TOL_A)
    assert np.all(np.abs(jerk(tr.accel, -2.0)) <= 1.5 + TOL_J)
    assert tr.speed[:10].min() < V_LIMIT - 0.8 and tr.speed[-1] == pytest.approx(V_LIMIT, abs=0.1)
    # Starting from standstill while already accelerating at 0.8 m/s^2 gets further than
    # from rest (4.98 against 4.50 m/s after 5 s), within the comfortable limits.
    going = plan(_example("standstill_start", acceleration=0.8))
    rest = plan(_example("standstill_start"))
    assert going.relaxed == () and going.trajectory.accel[0] == pytest.approx(0.9, abs=TOL_A)
    assert going.trajectory.speed[-1] > rest.trajectory.speed[-1] + 0.4


def test_a_plan_made_again_from_where_the_last_one_got_continues_it() -> None:
    """Stopping for a standing car: planned again from the state the plan reaches after 0.5
    and 1.0 s (with its acceleration), the new plan follows the old one within 3 cm on
    average; from the same state at zero acceleration it drifts 0.29-0.41 m (the closed loop
    replans every 0.1 s from the last plan's state, counterfactual.closed_loop)."""
    first = plan(_example("stopped_car_ahead"))
    tr = first.trajectory
    for k in (4, 9):
        n = tr.t.size - 1 - k
        state = {
            "x": float(tr.x[k]),
            "y": float(tr.y[k]),
            "heading": float(tr.heading[k]),
            "speed": float(tr.speed[k]),
        }
        ades = []
        for accel in (float(tr.accel[k]), 0.0):
            again = plan(_example("stopped_car_ahead", **state, acceleration=accel)).trajectory
            gap = np.hypot(again.x[:n] - tr.x[k + 1 :], again.y[:n] - tr.y[k + 1 :])
            ades.append(float(gap.mean()))
        assert ades[0] < 0.03 and ades[1] > 0.25
