"""The speed solve's and the envelopes' own loops, compiled as the decision rules are.

Plain Python over arrays, compiled with numba exactly as `planner.rules.compile` compiles the
rules (`njit(cache=True, error_model="numpy")`, no fastmath), so one source serves both the
compiled run and `NUMBA_DISABLE_JIT=1`. They decide nothing about objects: a tier's check of
its hardest stop against the road's limits (planner.speed_solve) and an envelope's stop
(planner.profiles). The cache is dropped when this folder's sources or the rules' change
(planner.rules.compile.clear_stale_cache), since these call the rules' numpy helpers.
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
