"""The bounds of every number the planner reads: its configuration, scenarios and maps.

Each bound is a closed range with its unit and the reason for it; docs/inputs.md lists them
all. They are chosen so that an accepted input is physically meaningful and its work is
bounded: the planner's arrays and solver iterations grow with the horizon's steps, the path's
points, the nudge's points, the analysis samples, the objects and their predicted points and the
solver's iteration limit, and each of those is capped here (the slowest accepted config, each
field at its bound alone, is measured in tests/fuzz).

This module decides nothing about planning: it holds the tables and one check,
`out_of_range`, that returns the one-line message for a value outside its bound (the callers
raise their own error types, planner.config.ConfigError and planner.scenario.ScenarioError;
lanemap.MapError for maps).
"""

from __future__ import annotations

import math
from dataclasses import dataclass


@dataclass(frozen=True)
class Bound:
    """A closed range [low, high] for a number.

    Attributes:
        low: Smallest accepted value (in `unit`).
        high: Largest accepted value.
        unit: The unit, e.g. "m/s^2" ("" for weights and counts).
        why: Why these bounds (one sentence, for docs/inputs.md).
        integer: Whether the value must be an int (counts, iteration limits).
    """

    low: float
    high: float
    unit: str
    why: str
    integer: bool = False

    def describe(self) -> str:
        """The range as text, e.g. "[0.01, 1] s"."""
        text = f"[{self.low:g}, {self.high:g}]"
        return f"{text} {self.unit}" if self.unit else text


def out_of_range(value: object, bound: Bound) -> str | None:
    """Why `value` is outside `bound` (a phrase to follow a field's name), or None when it is
    inside. NaN, infinities, booleans, ints too large for a float and non-numbers are outside.
    """
    if type(value) is (int if bound.integer else float) and bound.low <= value <= bound.high:
        return None  # the common case, first
    kind = "an integer" if bound.integer else "a number"
    if isinstance(value, bool) or not isinstance(value, int | float):
        return f"must be {kind} in {bound.describe()}"
    if bound.integer and not isinstance(value, int):
        return f"must be an integer in {bound.describe()}"
    if isinstance(value, int) and abs(value) > 10**18:
        sign = "-" if value < 0 else ""
        return f"{sign}(an integer of {value.bit_length()} bits) is outside {bound.describe()}"
    number = float(value)
    if not math.isfinite(number):
        return f"must be finite, in {bound.describe()} (got {number})"
    if not (bound.low <= number <= bound.high):
        return f"{value:g} is outside {bound.describe()}"
    return None


# --- The planner configuration (planner.config), one table per dataclass. ---------------------

_ACCEL_WHY = (
    "a car's braking and acceleration stay within 1 g; below 0.1 m/s^2 a stop takes minutes"
)
_JERK_WHY = (
    "the defaults are 1 (comfortable) and 1.5 (hard) m/s^3 (autoware_launch); below 0.1 a stop "
    "takes minutes; at hard_min_jerk -42 a plan ended 0.9 m short of stopping with the stop "
    "margin (tests/fuzz, stopped_car_ahead), at -20 within 0.2 m"
)
_MARGIN_T_WHY = "a time margin at a conflict zone; beyond 30 s every object conflicts"
_WEIGHT_WHY = "a relative QP weight within 1e3 of the defaults (1); tests/fuzz plans at both ends"

_EPS_WHY = (
    "OSQP needs a tolerance > 0 to stop before max_iter; at eps_rel 0.43 a plan ended 6.6 m "
    "short of stopping with the stop margin (tests/fuzz, stopped_car_ahead); 0.1 kept it"
)

HORIZON_BOUNDS: dict[str, Bound] = {
    "dt": Bound(
        0.01,
        0.1,
        "s",
        "the paper's step is 0.1 s; coarser steps overshot a stop point (stopped_car_ahead, "
        "stop_margin near its feasible limit: 0.75 m at 0.2 s and 20 s, 6.2 m at 1 s and 60 s, "
        "at most 0.46 m at 0.1 s and 30 s)",
    ),
    "steps": Bound(
        2,
        600,
        "",
        "the speed QP has 3 (steps + 1) variables; 600 steps of 0.05 s are 30 s",
        integer=True,
    ),
    "path_resolution": Bound(
        0.1,
        5.0,
        "m",
        "the reference path's points grow as its length "
        "over this; above 5 m junction arcs lose their curvature",
    ),
}

LIMITS_BOUNDS: dict[str, Bound] = {
    "max_accel": Bound(0.1, 10.0, "m/s^2", _ACCEL_WHY),
    "min_accel": Bound(-10.0, -0.1, "m/s^2", _ACCEL_WHY),
    "max_jerk": Bound(0.1, 20.0, "m/s^3", _JERK_WHY),
    "min_jerk": Bound(-20.0, -0.1, "m/s^3", _JERK_WHY),
    "hard_max_accel": Bound(0.1, 10.0, "m/s^2", _ACCEL_WHY),
    "hard_min_accel": Bound(-10.0, -0.1, "m/s^2", _ACCEL_WHY),
    "hard_max_jerk": Bound(0.1, 20.0, "m/s^3", _JERK_WHY),
    "hard_min_jerk": Bound(-20.0, -0.1, "m/s^3", _JERK_WHY),
    "max_lateral_accel": Bound(0.1, 10.0, "m/s^2", "tyres hold about 1 g sideways"),
    "min_curve_speed": Bound(0.0, 70.0, "m/s", "no faster than the fastest accepted ego"),
    "lateral_filter_min_accel": Bound(-10.0, -0.1, "m/s^2", _ACCEL_WHY),
}

COST_BOUNDS: dict[str, Bound] = {
    "speed_weight": Bound(
        1e-3, 1e3, "1/(m/s)^2", "must be > 0 (it makes the QP strictly convex); " + _WEIGHT_WHY
    ),
    "accel_weight": Bound(0.0, 1e3, "1/(m/s^2)^2", _WEIGHT_WHY),
    "jerk_weight": Bound(0.0, 1e3, "1/(m/s^3)^2", _WEIGHT_WHY),
    "follow_row_norm": Bound(
        0.0, 1e3, "", "a row scaling for ADMM (0: unscaled); it leaves the solution as it is"
    ),
}

OBSTACLE_BOUNDS: dict[str, Bound] = {
    "lateral_margin": Bound(0.0, 5.0, "m", "a margin beside the ego, within a lane or so"),
    "stop_speed_threshold": Bound(0.0, 70.0, "m/s", "a speed; no faster than the fastest ego"),
    "stop_margin": Bound(0.0, 50.0, "m", "a gap behind a stopped object, some car lengths"),
    "idle_time": Bound(0.0, 10.0, "s", "an RSS reaction time (Autoware: 2 s)"),
    "ego_min_accel": Bound(-10.0, -0.1, "m/s^2", "an RSS deceleration; " + _ACCEL_WHY),
    "object_min_accel": Bound(-10.0, -0.1, "m/s^2", "an RSS deceleration; " + _ACCEL_WHY),
    "safe_distance_margin": Bound(0.0, 50.0, "m", "an RSS margin, some car lengths"),
    "contact_margin": Bound(0.0, 5.0, "m", "a last gap to a lead's box"),
    "cruise_kp": Bound(0.0, 100.0, "m/s", "a controller gain on a relative gap error"),
    "cruise_accel_ratio": Bound(0.0, 1.0, "", "a share of the gain"),
    "cruise_min_accel": Bound(-10.0, -0.1, "m/s^2", "a cruise deceleration; " + _ACCEL_WHY),
    "cruise_min_speed": Bound(0.0, 70.0, "m/s", "a speed; no faster than the fastest ego"),
    "velocity_limit_margin": Bound(0.0, 50.0, "m", "a distance before a speed limit"),
    "cruise_lateral_margin": Bound(0.0, 10.0, "m", "a lateral margin, a few lane widths"),
    "outside_cruise_speed": Bound(0.0, 70.0, "m/s", "a speed; no faster than the fastest ego"),
    "outside_cruise_overlap": Bound(0.0, 20.0, "s", "a time within the analysis horizon"),
    "lead_heading_threshold": Bound(
        0.0, math.pi / 2, "rad", "beyond 90 degrees an oncoming object would count as a lead"
    ),
    "priority_margin_before": Bound(0.0, 30.0, "s", _MARGIN_T_WHY),
    "priority_margin_after": Bound(0.0, 30.0, "s", _MARGIN_T_WHY),
    "no_priority_margin_before": Bound(0.0, 30.0, "s", _MARGIN_T_WHY),
    "no_priority_margin_after": Bound(0.0, 30.0, "s", _MARGIN_T_WHY),
    "crossing_time_margin": Bound(0.0, 30.0, "s", _MARGIN_T_WHY),
    "yield_distance": Bound(0.0, 50.0, "m", "a gap before a conflict zone"),
    "behind_tolerance": Bound(0.0, 10.0, "m", "a tolerance around the ego's front"),
    "analysis_horizon": Bound(
        0.5,
        60.0,
        "s",
        "predictions are checked at analysis_horizon / analysis_dt times for every object",
    ),
    "analysis_dt": Bound(
        0.01,
        1.0,
        "s",
        "below 10 ms the samples grow for nothing; above 1 s the check steps over objects",
    ),
    "prefilter_margin": Bound(
        0.0, 100.0, "m", "a distance from the path; larger keeps every object"
    ),
    "perception_range": Bound(
        1.0, 10000.0, "m", "a distance from the ego; 10 km is beyond any map's objects"
    ),
}

NUDGE_BOUNDS: dict[str, Bound] = {
    "static_speed": Bound(0.0, 5.0, "m/s", "a walking pace: faster objects are not static"),
    "static_motion": Bound(0.0, 10.0, "m", "a static object's predicted motion"),
    "clearance": Bound(0.0, 5.0, "m", "a lateral gap, within a lane or so"),
    "lane_margin": Bound(0.0, 2.0, "m", "a gap inside a lane's edges"),
    "buffer": Bound(0.0, 50.0, "m", "a distance before and after the object"),
    "length": Bound(
        10.0, 500.0, "m", "the lateral plan's length; with resolution it sets the nudge QP's size"
    ),
    "resolution": Bound(0.1, 10.0, "m", "the lateral plan's step"),
    "offset_weight": Bound(0.0, 1e9, "1/m^2", "a relative weight of the nudge QP"),
    "slope_weight": Bound(0.0, 1e9, "", "a relative weight of the nudge QP"),
    "curvature_weight": Bound(0.0, 1e9, "m^2", "a relative weight of the nudge QP"),
    "jerk_weight": Bound(0.0, 1e9, "m^4", "a relative weight of the nudge QP"),
}

_NUMERIC_WHY = "a numerical setting of the solve, about the solver's tolerance or a step"
NUMERICS_BOUNDS: dict[str, Bound] = {
    "bound_tolerance": Bound(1e-6, 10.0, "m/s", _NUMERIC_WHY),
    "max_bound_iterations": Bound(
        1, 100, "", "each is one more QP solve of the tier", integer=True
    ),
    "ramp_tolerance": Bound(0.0, 10.0, "m/s", _NUMERIC_WHY),
    "interior_margin": Bound(0.0, 10.0, "m/s", _NUMERIC_WHY),
    "box_hold_margin": Bound(0.0, 10.0, "m", _NUMERIC_WHY),
    "usable_violation": Bound(0.0, 10.0, "", _NUMERIC_WHY),
    "guess_extra_time": Bound(0.0, 60.0, "s", "samples grow with it; at most a minute"),
    "timing_extra_time": Bound(0.0, 60.0, "s", "samples grow with it; at most a minute"),
    "lateral_return_time": Bound(0.0, 60.0, "s", "a return to the lane centre within a minute"),
    "lateral_return_min": Bound(0.1, 1000.0, "m", "a return length within a km"),
}

SOLVER_BOUNDS: dict[str, Bound] = {
    "eps_abs": Bound(1e-10, 1e-2, "", _EPS_WHY),
    "eps_rel": Bound(1e-10, 1e-2, "", _EPS_WHY),
    "max_iter": Bound(
        1,
        200_000,
        "",
        "a solve's time grows with it; 200,000 is the tightest reference solve of the tests",
        integer=True,
    ),
    "rho": Bound(1e-6, 1e6, "", "OSQP's step size; outside this ADMM stalls"),
    "check_termination": Bound(
        1,
        1000,
        "",
        "OSQP checks convergence every this many iterations (0 would never check)",
        integer=True,
    ),
}

# The planned horizon, steps * dt, is at most this long [s] (six times the paper's 5 s): the stop
# point's overshoot grows with it (see HORIZON_BOUNDS["dt"]).
MAX_DURATION = 30.0
# At most this many QP steps times solver iterations (horizon.steps * solver.max_iter): an ADMM
# iteration costs about 1 us a step (measured: 600 steps, 16,000 iterations, 80,000 iterations
# in 5 solves: 55 s), and a plan makes up to some 5 solves that run to the limit, so this caps a
# plan near 10 s (measured: 9.8 s for fig1_confounding_two_cars at 600 steps of 0.05 s, 3,333
# iterations and tolerances 1e-10; the defaults: 50 * 4,000 = 200,000).
MAX_STEP_ITERATIONS = 2_000_000
# At most this many points in the lateral nudge plan (length / resolution + 1): the nudge QP
# has one variable per point and a banded matrix of 4 diagonals.
MAX_NUDGE_POINTS = 2001
# At most this many analysis samples (analysis_horizon / analysis_dt): every object's
# predicted positions are interpolated at each.
MAX_ANALYSIS_SAMPLES = 6001

# --- Scenarios (planner.scenario) and maps (planner.lanemap). ---------------------------------

SPEED = Bound(0.0, 70.0, "m/s", "250 km/h, faster than any car on a public road")
ACCELERATION = Bound(-10.0, 10.0, "m/s^2", "a car's longitudinal acceleration; 1 g brakes hard")
BOX_SIZE = Bound(0.1, 30.0, "m", "from a post to an articulated truck")
HEADING = Bound(-2 * math.pi, 2 * math.pi, "rad", "an angle; beyond two turns it loses precision")
COORDINATE = Bound(
    -1e6,
    1e6,
    "m",
    "a map of 2,000 km across (the map's own bounds, plus MAP_MARGIN, are checked against the map)",
)
TRAJECTORY_DT = Bound(0.01, 10.0, "s", "the step of a predicted trajectory")
LANE_SPEED = Bound(0.01, 100.0, "m/s", "a lane's speed limit; 360 km/h is above any road's")
LANE_WIDTH = Bound(0.01, 100.0, "m", "a lane's width")

MAX_OBJECTS = 500  # a scene's objects; the labeller plans once per object (and once without)
MAX_POINTS = 1000  # a predicted trajectory's points
MAX_ID_LENGTH = 256  # an object id's characters
MAX_SCENARIO_BYTES = 64 * 2**20  # a scenario file's size; the limits above fit in ~50 MB
MAX_MAP_NAME = 1024  # a map name's or path's characters (the OS limits a path to 4,096 bytes)
MAP_MARGIN = 1000.0  # [m] positions may lie this far outside the map's bounds
