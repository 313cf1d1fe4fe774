"""Which of an object's corridor occupancy can matter, and which objects to ignore.

Autoware's obstacle_stop_planner and obstacle_cruise_planner consider only obstacles ahead of
the ego on its path (behind_tolerance here: `ignore` following traffic), and nothing beyond the
route's goal.
"""

from __future__ import annotations

import numpy as np

from planner.rules.compile import rule
from planner.rules.types import CorridorOccupancy


@rule
def occupancy_matters(
    occ: CorridorOccupancy, row: int, rear0: float, s_end: float, valid: np.ndarray
) -> int:
    """Writes valid (T,): object `row` overlaps the corridor, not wholly behind the ego's rear
    at t = 0 (rear0 [m]) and not beyond its goal (s_end [m]). Returns the first such step, -1
    if none."""
    first = -1
    for k in range(occ.t.size):
        valid[k] = occ.inside[row, k] and occ.s_hi[row, k] > rear0 and occ.s_lo[row, k] < s_end
        if valid[k] and first < 0:
            first = k
    return first


@rule
def last_step(valid: np.ndarray) -> int:
    """The last step where `valid` (T,) holds (there is one: the object was not ignored)."""
    k = valid.size - 1
    while not valid[k]:
        k -= 1
    return k


@rule
def following_traffic(occ: CorridorOccupancy, row: int, front0: float, tolerance: float) -> bool:
    """Whether object `row` is alongside or behind the ego's front (front0 [m]) at t = 0 in its
    corridor, within `tolerance` [m]: traffic behind the ego, which it does not react to."""
    return bool(occ.inside[row, 0] and occ.s_hi[row, 0] <= front0 + tolerance)


@rule
def ignored_objects(
    occupancy: tuple[np.ndarray, ...],
    rear0: float,
    s_end: float,
    front0: float,
    tolerance: float,
) -> np.ndarray:
    """(N,) the objects to ignore: none of their occupancy can matter (occupancy_matters), or
    they are following traffic. `occupancy` is a CorridorOccupancy as a plain tuple (see
    rules.decide.decide_rows)."""
    occ = CorridorOccupancy(*occupancy)
    n, steps = occ.inside.shape
    ignored = np.empty(n, dtype=np.bool_)
    for i in range(n):
        any_valid = False
        for k in range(steps):
            if occ.inside[i, k] and occ.s_hi[i, k] > rear0 and occ.s_lo[i, k] < s_end:
                any_valid = True
                break
        ignored[i] = not any_valid or following_traffic(occ, i, front0, tolerance)
    return ignored
