"""Decisions of many objects by planner.rules, for the test that compares the compiled rules
with their Python source (run in a subprocess with NUMBA_DISABLE_JIT=1)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from planner import Scenario
from planner.obstacles import EgoTiming, Occupancy, _decide_rows, ignored_objects
from planner.planner import prepare

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"


def variant(occ: Occupancy, s0: float, rng: np.random.Generator) -> Occupancy:
    """The occupancy moved along the path and in time, its speeds scaled, its alignment
    flipped or kept, some cars merging into the path from s0 [m] on: other stops, follows,
    merges and crossings on the same junction."""
    shift = rng.uniform(-40.0, 40.0, (occ.inside.shape[0], 1))
    roll = int(rng.integers(-30, 30))
    inside = np.roll(occ.inside, roll, axis=1)
    s_lo, s_hi = np.roll(occ.s_lo, roll, axis=1) + shift, np.roll(occ.s_hi, roll, axis=1) + shift
    flip = rng.random((occ.inside.shape[0], 1)) < 0.3
    aligned = np.where(flip, inside & ~np.roll(occ.aligned, roll, axis=1), occ.aligned)
    aligned = np.roll(aligned, roll, axis=1) if not flip.all() else aligned
    speed = np.roll(occ.speed_along, roll, axis=1) * rng.uniform(0.0, 1.5)
    aligned &= inside
    # Some rows replaced by a car that enters the path at step k0 and drives along it to the
    # end of the grid (a merge), ahead of the ego or behind it.
    for row in np.flatnonzero(rng.random(occ.inside.shape[0]) < 0.4):
        k0, v = int(rng.integers(1, 60)), rng.uniform(0.0, 14.0)
        enters = np.arange(occ.t.size) >= k0
        rear = s0 + rng.uniform(-10.0, 120.0) + v * (occ.t - occ.t[k0])
        inside[row], aligned[row], speed[row] = enters, enters, np.where(enters, v, 0.0)
        s_lo[row], s_hi[row] = np.where(enters, rear, np.nan), np.where(enters, rear + 4.5, np.nan)
    n = occ.inside.shape[0]
    in_band0 = occ.in_band0 | (rng.random(n) < 0.5)
    speed0 = occ.speed0 * rng.uniform(0.5, 1.5, n)
    return Occupancy(occ.t, inside, s_lo, s_hi, aligned, speed, in_band0, speed0)


def decision_samples(variants: int, seed: int = 7) -> dict[str, np.ndarray]:
    """Every object of the examples and of `variants` moved variants of each example's
    occupancy, decided against the free plan's timing and one 30% slower, with and without a
    forced yield; with the ignored objects of each occupancy. The rules' outputs stacked."""
    rng = np.random.default_rng(seed)
    out: dict[str, list[np.ndarray]] = {}
    for path in sorted(EXAMPLES.glob("*.json")):
        prepared = prepare(Scenario.load(path))
        if prepared.analysis is None or prepared.timing is None:
            continue
        free = prepared.timing
        slower = EgoTiming(free.s, free.t * 1.3, free.length, free.width, free.stop_t, free.stop_s)
        road, half = prepared.road, 0.5 * prepared.scenario.ego.length
        occupancies = [prepared.analysis.occupancy]
        occupancies += [variant(occupancies[0], road.s0, rng) for _ in range(variants)]
        for occ in occupancies:
            rows = list(range(occ.inside.shape[0]))
            ignored = ignored_objects(occ, road.s0, half, prepared.context.s_end, 0.5)
            out.setdefault("ignored", []).append(ignored)
            for timing in (free, slower):
                for force in (False, True):
                    decided = _decide_rows(
                        prepared.context, occ, rows, timing.record, [force] * len(rows)
                    )
                    ints, floats = np.array(decided.ints), np.array(decided.floats)
                    n_stops, which = ints[:, 2:3], ints[:, 1:2]
                    # Unset bounds and stops beyond n_stops are not written.
                    used = np.arange(3)[None, :] < n_stops
                    floats[:, 5:] = np.where(used, floats[:, 5:], 0.0)
                    bounds_set = ((which >> np.arange(3)[None, :]) & 1).astype(bool)
                    bounds = np.where(bounds_set[:, :, None], decided.bounds, 0.0)
                    for name, value in (("ints", ints), ("floats", floats), ("bounds", bounds)):
                        out.setdefault(name, []).append(value)
    return {name: np.concatenate(values) for name, values in out.items()}


def save(variants: int, out: str) -> None:
    """decision_samples(variants) into the .npz file `out`."""
    np.savez(out, **decision_samples(variants))
