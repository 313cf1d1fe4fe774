"""The ego's timing that the rules ask about (planner.obstacles.EgoTiming on arrays): when the
free plan reaches a position, where it is at a time, and whether its hardest stop stays behind
an object."""

from __future__ import annotations

import numpy as np

from planner.rules.compile import rule
from planner.rules.types import CorridorOccupancy, EgoTimes

# A stop counts as behind a position it overshoots by at most this [m] (solver tolerance).
HOLD_TOLERANCE = 1.0e-6


@rule
def interp_from(x: float, xp: np.ndarray, fp: np.ndarray, j: int) -> tuple[float, int]:
    """np.interp(x, xp, fp) for non-decreasing xp (K >= 1), as numpy computes it: fp[0]
    before xp[0], fp[K-1] at or after xp[K-1]; else in the last segment j with xp[j] <= x,
    fp[j] where xp[j] == x, else linear, with numpy's fallbacks where that is NaN (infinite
    fp). The search starts at segment j; returns the value and the segment, the start for a
    larger x."""
    k = xp.size
    if x < xp[0]:
        return fp[0], j
    if x >= xp[k - 1]:
        return fp[k - 1], j
    i = min(max(j, 0), k - 2)
    while i > 0 and xp[i] > x:
        i -= 1
    while i < k - 2 and xp[i + 1] <= x:
        i += 1
    if xp[i] == x:
        return fp[i], i
    slope = (fp[i + 1] - fp[i]) / (xp[i + 1] - xp[i])
    value = slope * (x - xp[i]) + fp[i]
    if np.isnan(value):
        value = slope * (x - xp[i + 1]) + fp[i + 1]
        if np.isnan(value) and fp[i] == fp[i + 1]:
            value = fp[i]
    return value, i


@rule
def bisect_right(xs: np.ndarray, x: float) -> int:
    """Python's bisect.bisect_right: the index after the last of the non-decreasing xs <= x."""
    lo, hi = 0, xs.size
    while lo < hi:
        mid = (lo + hi) // 2
        if x < xs[mid]:
            hi = mid
        else:
            lo = mid + 1
    return lo


@rule
def time_at(ego: EgoTimes, s: float) -> float:
    """The first time the ego centre reaches s [s] (inf if never; 0 at or before its start):
    linear between the free plan's samples, as np.interp."""
    xs, ts = ego.s, ego.t
    m = xs.size
    if s <= xs[0]:
        return 0.0
    if s > xs[m - 1]:
        return np.inf
    j = bisect_right(xs, s) - 1
    if j >= m - 1 or xs[j] == s:
        return ts[j]
    slope = (ts[j + 1] - ts[j]) / (xs[j + 1] - xs[j])
    value = slope * (s - xs[j]) + ts[j]
    if np.isnan(value):
        value = slope * (s - xs[j + 1]) + ts[j + 1]
        if np.isnan(value) and ts[j] == ts[j + 1]:
            value = ts[j]
    return value


@rule
def meets(occ: CorridorOccupancy, row: int, valid: np.ndarray, ego: EgoTimes, until: float) -> bool:
    """Whether the ego, moving as its free plan, overlaps object `row`'s occupancy where it can
    matter (`valid` (T,)) at an analysis step up to time `until` [s]."""
    half_len = 0.5 * ego.length
    j = 0
    for k in range(occ.t.size):
        s_e, j = interp_from(occ.t[k], ego.pos_t, ego.pos_s, j)
        if (
            valid[k]
            and occ.s_lo[row, k] <= s_e + half_len
            and occ.s_hi[row, k] >= s_e - half_len
            and occ.t[k] <= until
        ):
            return True
    return False


@rule
def stays_behind(
    occ: CorridorOccupancy, row: int, valid: np.ndarray, ego: EgoTimes, margin: float
) -> bool:
    """Whether the ego's hardest stop keeps its front at or behind object `row`'s rear less
    `margin` [m] at every step where its occupancy can matter (`valid` (T,)); True when the
    stop is not known."""
    if ego.stop_t.size == 0:
        return True
    j = 0
    for k in range(occ.t.size):
        if not valid[k]:
            continue
        s_stop, j = interp_from(occ.t[k], ego.stop_t, ego.stop_s, j)
        front = s_stop + 0.5 * ego.length
        if not front <= (occ.s_lo[row, k] - margin) + HOLD_TOLERANCE:
            return False
    return True
