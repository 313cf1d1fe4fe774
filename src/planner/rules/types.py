"""The records the decision rules read (typing.NamedTuple, which numba compiles as structs).

Shapes: N objects, T analysis steps, N1 planner steps (the plan's N + 1 times), M timing
samples of the ego's free plan, F of them with a finite time, K samples of its hardest stop,
L route lanes.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


class CorridorOccupancy(NamedTuple):
    """Objects' occupancy of the ego's corridor on the analysis grid (planner.obstacles).

    Attributes:
        t: (T,) analysis times [s].
        inside: (N, T) whether the box overlaps the corridor.
        s_lo: (N, T) rear end of the overlap along the path [m] (NaN where not inside).
        s_hi: (N, T) front end [m] (NaN where not inside).
        aligned: (N, T) whether the object moves along the path direction, where inside.
        speed: (N, T) its speed along the path [m/s] (>= 0).
        in_band0: (N,) whether the box is within the cruise band at t = 0.
        speed0: (N,) its speed at t = 0 [m/s].
    """

    t: np.ndarray
    inside: np.ndarray
    s_lo: np.ndarray
    s_hi: np.ndarray
    aligned: np.ndarray
    speed: np.ndarray
    in_band0: np.ndarray
    speed0: np.ndarray


class EgoTimes(NamedTuple):
    """The ego's free plan as a function of s, and its hardest stop (planner.obstacles.EgoTiming).

    Attributes:
        s: (M,) increasing positions of the ego centre [m].
        t: (M,) times it first reaches them [s] (inf beyond where it stops).
        pos_t: (F,) the finite times of t [s].
        pos_s: (F,) the positions at them [m].
        stop_t: (K,) times of the ego's hardest stop to standstill [s] (K = 0: not known, the
            ego can hold anywhere).
        stop_s: (K,) the ego centre's positions along it [m].
        length: Ego length [m].
    """

    s: np.ndarray
    t: np.ndarray
    pos_t: np.ndarray
    pos_s: np.ndarray
    stop_t: np.ndarray
    stop_s: np.ndarray
    length: float


class RouteLanes(NamedTuple):
    """The route's lanes as the right-of-way rules read them (planner.obstacles._path_lanes).

    Attributes:
        start: (L,) where each lane starts along the path [m].
        internal: (L,) whether it lies in a junction.
        major: (L,) whether its junction link has the right of way (SUMO link state 'M').
        passage_start: (L,) start of its junction passage (consecutive internal lanes) [m]
            (NaN for normal lanes).
        passage_end: (L,) end of that passage [m] (NaN for normal lanes).
    """

    start: np.ndarray
    internal: np.ndarray
    major: np.ndarray
    passage_start: np.ndarray
    passage_end: np.ndarray


class RuleParameters(NamedTuple):
    """The ObstacleConfig values the rules read (see planner.config.ObstacleConfig for each
    one's Autoware source).

    Attributes:
        behind_tolerance: An object whose front is at most this ahead of the ego's front at
            t = 0 is following traffic [m].
        stop_speed_threshold: Objects slower than this along the path are stopped for [m/s].
        stop_margin: Stop distance behind a slow object, front to rear [m].
        safe_distance_margin: RSS distance's constant margin [m].
        object_decel2: 2 |a_o|, the lead's assumed braking doubled [m/s^2].
        contact_margin: The ego's front is kept this far behind a followed box [m].
        yield_distance: Hold distance before a conflict zone [m].
        crossing_margin: Time margin before and after a crossing outside junctions [s].
        priority_before: Margin before the object with the right of way [s].
        priority_after: Margin after it with the right of way [s].
        no_priority_before: Margin before the object without the right of way [s].
        no_priority_after: Margin after it without the right of way [s].
        outside_cruise_speed: A car not yet in the corridor is followed only from this speed
            at t = 0 on [m/s] ...
        outside_cruise_overlap: ... and when predicted in the corridor this long [s].
    """

    behind_tolerance: float
    stop_speed_threshold: float
    stop_margin: float
    safe_distance_margin: float
    object_decel2: float
    contact_margin: float
    yield_distance: float
    crossing_margin: float
    priority_before: float
    priority_after: float
    no_priority_before: float
    no_priority_after: float
    outside_cruise_speed: float
    outside_cruise_overlap: float


class PlanGrid(NamedTuple):
    """Where the rules place their bounds.

    Attributes:
        t_plan: (N1,) the planner's time grid [s].
        dt_an: The analysis grid's step [s].
        s0: The ego centre's s at t = 0 [m].
        s_end: The ego's front never goes beyond this [m] (its goal).
        half_len: Half the ego's length [m].
    """

    t_plan: np.ndarray
    dt_an: float
    s0: float
    s_end: float
    half_len: float


class DecisionScene(NamedTuple):
    """Everything one object's decision reads."""

    occ: CorridorOccupancy
    ego: EgoTimes
    lanes: RouteLanes
    params: RuleParameters
    grid: PlanGrid


class Decided(NamedTuple):
    """The rules' outputs for M objects (filled by rules.decide.decide_rows).

    Attributes:
        code: (M,) the decision (rules.decide's IGNORE .. PASS).
        merging: (M,) for pass: the object merges in behind the ego.
        bounds_set: (M,) which of the bounds are set: bit 0 s_max, 1 follow_base, 2 contact.
        zone: (M, 2) (s_in, s_out) of the conflict zone [m] (NaN: none).
        window: (M, 2) (t_in, t_out) of the object's occupancy of it [s] (NaN: none).
        block_s: (M,) for stop and yield, the ego centre's bound [m] (NaN: none).
        stops: (M, 3) stop positions for the envelope [m], the first n_stops of each row.
        n_stops: (M,) how many.
        bounds: (M, 3, N1) s_max, follow_base, contact [m], where bounds_set says so.
    """

    code: np.ndarray
    merging: np.ndarray
    bounds_set: np.ndarray
    zone: np.ndarray
    window: np.ndarray
    block_s: np.ndarray
    stops: np.ndarray
    n_stops: np.ndarray
    bounds: np.ndarray
