"""Speed-limit envelopes: known answers, and the stop envelope against the full backward pass;
time parameterisation and Ruckig sampling (compiled) against their numpy and Ruckig forms."""

from __future__ import annotations

import numpy as np
import pytest
import ruckig

from planner.profiles import (
    backward_envelope,
    emergency_stop,
    emergency_stop_numpy,
    envelope_with_stop,
    lateral_filter_floor,
    sample_trajectory,
    slowdown_distance,
    time_parameterise,
    velocity_trajectory,
)


def test_envelope_before_a_stop_is_the_braking_curve() -> None:
    s = np.arange(0.0, 100.5, 0.5)
    limit = np.full(s.size, 10.0)
    envelope = envelope_with_stop(backward_envelope(s, limit, 1.0), s, 50.0, 1.0)
    # v^2 = 2 b (50 - s), capped by the limit, and 0 from the stop on.
    expected = np.where(s >= 50.0, 0.0, np.minimum(10.0, np.sqrt(2.0 * np.maximum(50.0 - s, 0))))
    np.testing.assert_allclose(envelope, expected, atol=1e-12)


@pytest.mark.parametrize("seed", range(20))
def test_stop_envelope_equals_the_backward_pass_with_the_stop(seed: int) -> None:
    rng = np.random.default_rng(seed)
    s = np.cumsum(rng.uniform(0.1, 1.0, 400)) + rng.uniform(-50.0, 50.0)
    limit = rng.uniform(0.0, 20.0, s.size)
    limit[rng.random(s.size) < 0.1] = np.inf  # no limit there
    limit[rng.random(s.size) < 0.02] = 0.0  # a goal or a stop of the road's own
    decel = float(rng.uniform(0.5, 3.0))
    jerk = None if seed % 3 == 0 else float(rng.uniform(0.5, 2.0))
    stop = float(rng.uniform(s[0] - 5.0, s[-1] + 5.0))
    if seed == 1:
        stop = float(s[123])  # exactly on a sample
    own = backward_envelope(s, limit, decel, jerk)
    with_stop = backward_envelope(s, np.where(s >= stop, 0.0, limit), decel, jerk)
    np.testing.assert_array_equal(envelope_with_stop(own, s, stop, decel, jerk), with_stop)


def _time_parameterise_numpy(
    s: np.ndarray, v: np.ndarray, s0: float, t: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """time_parameterise as numpy computes it (the compiled kernel replaced this code)."""
    v_start = float(np.interp(s0, s, v))
    ahead = s > s0
    ss = np.concatenate([[s0], s[ahead]])
    vv = np.concatenate([[v_start], v[ahead]])
    mean_speed = 0.5 * (vv[1:] + vv[:-1])
    stopped = np.flatnonzero(mean_speed <= 1.0e-6)
    end = stopped[0] if stopped.size else mean_speed.size
    ss, vv = ss[: end + 1], vv[: end + 1]
    ts = np.concatenate([[0.0], np.cumsum(np.diff(ss) / mean_speed[:end])])
    return np.interp(t, ts, ss), np.interp(t, ts, vv)


def test_time_parameterise_of_a_constant_speed_is_uniform_motion() -> None:
    s = np.arange(0.0, 200.5, 0.5)
    t = np.arange(51) * 0.1
    pos, speed = time_parameterise(s, np.full(s.size, 10.0), 20.25, t)
    np.testing.assert_allclose(pos, 20.25 + 10.0 * t, atol=1e-9)
    np.testing.assert_array_equal(speed, np.full(t.size, 10.0))


def test_time_parameterise_ends_where_the_profile_stops() -> None:
    s = np.arange(0.0, 100.5, 0.5)
    v = np.where(s < 40.0, 5.0, 0.0)
    pos, speed = time_parameterise(s, v, 0.0, np.arange(201) * 0.1)
    # 39.5 m at 5 m/s, the last half metre at a mean of 2.5 m/s: at s = 40 after 8.1 s.
    assert pos[-1] == 40.0 and speed[-1] == 0.0
    assert pos[80] < 40.0


@pytest.mark.parametrize("seed", range(10))
def test_time_parameterise_is_bit_for_bit_its_numpy_form(seed: int) -> None:
    rng = np.random.default_rng(seed)
    for _ in range(200):
        k = int(rng.integers(2, 400))
        s = rng.uniform(0.0, 500.0) + np.arange(k) * float(rng.choice([0.25, 0.5, 1.0]))
        v = rng.uniform(0.0, 15.0, k)
        if rng.random() < 0.3:
            v[int(rng.integers(0, k)) :] = 0.0
        s0 = float(rng.uniform(s[0], s[-1])) if rng.random() < 0.8 else float(rng.choice(s))
        t = np.arange(int(rng.integers(1, 140))) * 0.1
        got, expected = time_parameterise(s, v, s0, t), _time_parameterise_numpy(s, v, s0, t)
        np.testing.assert_array_equal(got[0], expected[0])
        np.testing.assert_array_equal(got[1], expected[1])


@pytest.mark.parametrize("seed", range(5))
def test_sampled_ruckig_profiles_match_ruckig_at_time(seed: int) -> None:
    rng = np.random.default_rng(seed)
    for _ in range(100):
        v0, vt = rng.uniform(0.0, 15.0, 2)
        inp = ruckig.InputParameter(1)
        inp.control_interface = ruckig.ControlInterface.Velocity
        inp.current_position = [float(rng.uniform(0.0, 300.0))]
        inp.current_velocity = [float(v0)]
        inp.current_acceleration = [float(rng.uniform(-1.0, 1.0))]
        inp.target_velocity = [float(vt)]
        inp.target_acceleration = [0.0]
        inp.max_velocity = [float(max(v0, vt) + 1.0)]
        inp.max_acceleration = [1.0]
        inp.min_acceleration = [-2.5]
        inp.max_jerk = [1.5]
        traj = ruckig.Trajectory(1)
        ruckig.Ruckig(1).calculate(inp, traj)
        t = np.arange(int(rng.integers(1, 140))) * 0.1
        s, v, a = sample_trajectory(traj, t)
        at = np.array([traj.at_time(float(min(x, traj.duration))) for x in t])[:, :, 0]
        beyond = np.maximum(t - traj.duration, 0.0)
        np.testing.assert_allclose(s, at[:, 0] + at[:, 1] * beyond, atol=1e-9)
        np.testing.assert_allclose(v, at[:, 1], atol=1e-9)
        np.testing.assert_allclose(a, np.where(beyond > 0.0, 0.0, at[:, 2]), atol=1e-9)


def _fresh_velocity_trajectory(
    s0: float, v0: float, a0: float, v_target: float, amax: float, amin: float, jmax: float
) -> ruckig.Trajectory | None:
    """velocity_trajectory with new Ruckig objects each call."""
    inp = ruckig.InputParameter(1)
    inp.control_interface = ruckig.ControlInterface.Velocity
    inp.current_position = [s0]
    inp.current_velocity = [v0]
    inp.current_acceleration = [min(max(float(a0), amin), amax)]
    inp.target_velocity = [v_target]
    inp.target_acceleration = [0.0]
    inp.max_velocity = [max(v0, v_target) + 1.0]
    inp.max_acceleration = [amax]
    inp.min_acceleration = [amin]
    inp.max_jerk = [jmax]
    traj = ruckig.Trajectory(1)
    try:
        ruckig.Ruckig(1).calculate(inp, traj)
    except ruckig.RuckigError:
        return None
    return traj


def test_reused_ruckig_objects_give_what_new_ones_give() -> None:
    """velocity_trajectory keeps one Ruckig object and input per thread: 600 random speed
    changes (some that Ruckig refuses, invalid jerk limits) give the phases and durations new
    objects give, bit for bit, whatever came before."""
    rng = np.random.default_rng(9)
    refused = 0
    for _ in range(600):
        amax, amin = float(rng.uniform(0.5, 3.0)), -float(rng.uniform(0.5, 4.0))
        jmax = float(rng.choice([rng.uniform(0.5, 3.0), 0.0, -1.0], p=[0.9, 0.05, 0.05]))
        args = (
            float(rng.uniform(0.0, 500.0)),
            float(rng.uniform(0.0, 20.0)),
            float(rng.uniform(-4.0, 3.0)),
            float(rng.uniform(0.0, 20.0)),
            amax,
            amin,
            jmax,
        )
        got, want = velocity_trajectory(*args), _fresh_velocity_trajectory(*args)
        if want is None:
            assert got is None
            refused += 1
            continue
        assert got is not None and got.duration == want.duration
        g, w = got.profiles[0][0], want.profiles[0][0]
        assert (g.t, g.p, g.v, g.a, g.j) == (w.t, w.p, w.v, w.a, w.j)
        assert g.brake.duration == w.brake.duration
    assert refused > 0


def test_the_compiled_emergency_stop_is_its_numpy_form() -> None:
    """emergency_stop (sampled, clipped and held in one compiled call) against its numpy form
    on 400 random initial states and limits, over horizons that end before and after the stop:
    bit for bit."""
    rng = np.random.default_rng(13)
    held = 0
    for _ in range(400):
        t = np.arange(int(rng.integers(2, 120))) * 0.1
        args = (
            float(rng.uniform(0.0, 300.0)),
            float(rng.uniform(0.0, 20.0)),
            float(rng.uniform(-3.0, 2.0)),
            -float(rng.uniform(1.0, 5.0)),
            float(rng.uniform(0.5, 3.0)),
        )
        got, want = emergency_stop(t, *args), emergency_stop_numpy(t, *args)
        for name in ("t", "s", "v", "a"):
            np.testing.assert_array_equal(getattr(got, name), getattr(want, name))
        held += bool((want.v[-3:] == 0.0).all())
    assert 50 < held < 400, held


def test_the_stop_envelope_is_the_jerk_limited_braking_to_the_stop() -> None:
    """envelope_with_stop (its compiled loop past the search) against the formula in numpy:
    random limits, decelerations and jerks (or none), stops before, inside and beyond the path:
    0 from the stop on, before it the envelope capped by b (-r + sqrt(r^2 + 2 (s_j - s) / b))
    with r = b / 2j, the speed from which braking at b after the jerk ramp ends at the stop."""
    rng = np.random.default_rng(17)
    s = np.arange(0.0, 300.5, 0.5)
    for _ in range(200):
        limit = rng.uniform(3.0, 20.0, s.size)
        decel, jerk = float(rng.uniform(0.5, 4.0)), float(rng.choice([rng.uniform(0.5, 3.0), 0]))
        envelope = backward_envelope(s, limit, decel, jerk or None)
        stop = float(rng.uniform(-20.0, 320.0))
        got = envelope_with_stop(envelope, s, stop, decel, jerk or None)
        j = int(np.searchsorted(s, stop, side="left"))
        if j == s.size:
            np.testing.assert_array_equal(got, envelope)
            continue
        ramp = decel / (2.0 * jerk) if jerk else 0.0
        want = np.zeros_like(envelope)
        budget = np.maximum(s[j] - s[:j], 0.0)
        want[:j] = np.minimum(
            envelope[:j], decel * (-ramp + np.sqrt(ramp**2 + 2.0 * budget / decel))
        )
        np.testing.assert_array_equal(got, want)


def test_slowdown_distance_is_the_jerk_limited_slowdown() -> None:
    # 12 -> 0 m/s at 2 m/s^2 and 1 m/s^3: 2 s of jerk to -2 m/s^2 (22.667 m, 10 m/s left),
    # 4 s at -2 m/s^2 (24 m, 2 m/s left), 2 s back to 0 (1.333 m): 48 m.
    assert slowdown_distance(12.0, 0.0, 0.0, 1.0, -2.0, 1.0) == pytest.approx(48.0, abs=1e-6)
    # 3 -> 2.9 m/s: too little for -2 m/s^2; the deceleration peaks at tau = sqrt(0.1) m/s^2
    # after tau s and goes back to 0 in as long, losing tau^3 / 2 + 0.05 tau = 0.1 tau of
    # distance against 3 m/s: 5.9 tau m.
    expected = 5.9 * 0.1**0.5
    assert slowdown_distance(3.0, 0.0, 2.9, 1.0, -2.0, 1.0) == pytest.approx(expected, abs=1e-6)


def test_the_lateral_filter_floor_is_a_constant_jerk_braking_along_s() -> None:
    # From 10 m/s at 1 m/s^3 down to 2.5 m/s^2: v = 10 - t^2 / 2 for 2.5 s (26.8 m, 6.875 m/s
    # left), then -2.5 m/s^2 to 0 after 2.75 s more (9.45 m); 0 behind the ego and beyond.
    s = np.arange(0.0, 80.0, 0.05)
    floor = lateral_filter_floor(s, 10.0, (10.0, 0.0), -1.0, (-2.5, 1.0))
    t = np.linspace(0.0, 2.5, 2001)
    np.testing.assert_allclose(
        np.interp(10.0 + 10.0 * t - t**3 / 6.0, s, floor), 10.0 - t**2 / 2.0, atol=0.02
    )
    assert floor[s < 10.0].max() == 0.0
    ends = 10.0 + 10.0 * 2.5 - 2.5**3 / 6.0 + 6.875**2 / 5.0
    assert s[floor > 0.0].max() == pytest.approx(ends, abs=0.1)
