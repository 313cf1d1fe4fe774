"""The speed solve's and the envelopes' own loops, compiled as the decision rules are.

Plain Python over arrays, compiled with numba exactly as `planner.rules.compile` compiles the
rules (`njit(cache=True, error_model="numpy")`, no fastmath), so one source serves both the
compiled run and `NUMBA_DISABLE_JIT=1`. They decide nothing about objects: a QP solution made
consistent and a tier's check of its hardest stop against the road's limits
(planner.speed_solve), and an envelope's stop (planner.profiles). The cache is dropped when
this folder's sources or the rules' change (planner.rules.compile.clear_stale_cache), since
these call the rules' numpy helpers.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from planner.rules.compile import clear_stale_cache, np_maximum, np_minimum
from planner.rules.compile import rule as compiled
from planner.rules.timing import interp_from

clear_stale_cache(Path(__file__).parent, also=(Path(__file__).parent / "rules",))


@compiled
def exceeds_limit(
    v: np.ndarray, s: np.ndarray, path: tuple[np.ndarray, np.ndarray, float], tolerance: float
) -> bool:
    """Whether a profile's speeds v (M,) [m/s] at positions s (M,) [m] exceed a limit along the
    path by more than `tolerance` [m/s] anywhere: path = (path_s (K,) [m], limit (K,) [m/s],
    the path's step [m]), the limit at each position as np.interp gives it (the search starts
    at the segment the step guesses)."""
    path_s, limit, step = path
    k = path_s.size
    inv_step = 1.0 / step
    for m in range(v.size):
        x = s[m]
        j = 0
        if path_s[0] < x < path_s[k - 1]:
            j = int((x - path_s[0]) * inv_step)
        value, _ = interp_from(x, path_s, limit, j)
        if v[m] - value > tolerance:
            return True
    return False


@compiled
def stop_envelope_cap(
    envelope: np.ndarray, s: np.ndarray, j: int, ramp: tuple[float, float], out: np.ndarray
) -> None:
    """planner.profiles.envelope_with_stop past its search: writes out (K,) = 0 from sample j
    on and, before it, min(envelope_i, b (-r + sqrt(r^2 + 2 max(s_j - s_i, 0) / b))) [m/s],
    for envelope (K,) [m/s] along s (K,) [m] and ramp = (r [s], b [m/s^2])."""
    r, decel = ramp
    r2 = r * r
    for i in range(envelope.size):
        if i >= j:
            out[i] = 0.0
            continue
        budget = np_maximum(s[j] - s[i], 0.0)
        out[i] = np_minimum(envelope[i], decel * (-r + np.sqrt(r2 + 2.0 * budget / decel)))


@compiled
def reintegrate(
    a: np.ndarray,
    start: tuple[float, float, float],
    limits: tuple[float, float, float, float],
    dt: float,
    out: tuple[np.ndarray, np.ndarray, np.ndarray],
) -> None:
    """planner.speed_solve._reintegrate's loops: accelerations a (N+1,) [m/s^2] with each step's
    change clipped to [jerk_lo, jerk_hi] (the jerk limits times dt) and each value to
    [min_accel, max_accel] (limits = (min_accel, max_accel, jerk_lo, jerk_hi)), from a0; then
    integrated with constant jerk over steps of dt [s] from start = (s0 [m], v0 [m/s], a0), the
    speed held at 0 (and the position where it is) where it would turn negative. Writes
    out = (s, v, acc), each (N+1,). (A bound wins only where it is strictly beyond the value,
    as Python's min(max(x, lo), hi).)"""
    s0, v0, a0 = start
    min_accel, max_accel, jerk_lo, jerk_hi = limits
    s, v, acc = out
    n = a.size
    if n == 0:
        return
    acc[0] = a0
    for k in range(1, n):
        prev = acc[k - 1]
        step = a[k] - prev
        if jerk_lo > step:
            step = jerk_lo
        if jerk_hi < step:
            step = jerk_hi
        value = prev + step
        if min_accel > value:
            value = min_accel
        if max_accel < value:
            value = max_accel
        acc[k] = value
    dt2 = dt * dt
    v[0] = v0
    s[0] = s0
    for k in range(n - 1):
        v_next = v[k] + 0.5 * (acc[k] + acc[k + 1]) * dt
        if v_next < 0.0:
            v[k + 1] = 0.0
            s[k + 1] = s[k] + 0.5 * v[k] * dt
            continue
        v[k + 1] = v_next
        s[k + 1] = s[k] + v[k] * dt + acc[k] * dt2 / 3.0 + acc[k + 1] * dt2 / 6.0
