"""Property-based invariants of the planner over random scenes on town01_t (hypothesis)."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest
import shapely
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from planner_scenes import EAST, NORTH, SOUTH, V_LIMIT, car, ego, scene

from planner import PlannerConfig, PlanResult, PlanStatus, Scenario, plan
from planner.obstacles import Decision
from planner.planner import clear_caches, prepare
from planner.predict import object_dict
from planner.profiles import emergency_stop
from planner.scenario import box_corners
from planner.town01_t import APPROACHES, EXITS

DT = 0.1
# A collision counts as unavoidable when the hardest stop also passes the object closer than
# this [m]: the planner keeps a followed object's box as a bound no tighter than 0.1 m past
# that stop (planner.planner), and the QP meets it to its tolerance.
UNAVOIDABLE_WITHIN = 0.15


@st.composite
def ego_states(draw: st.DrawFn) -> dict:
    arm = draw(st.sampled_from(sorted(APPROACHES)))
    at, heading, exits = APPROACHES[arm]
    x, y = at(draw(st.floats(4.0, 80.0)))
    goal = draw(st.sampled_from(exits))
    return ego(x, y, heading, draw(st.floats(0.0, V_LIMIT)), goal)


@st.composite
def objects(draw: st.DrawFn, index: int) -> dict:
    oid = f"o{index}"
    speed = draw(st.floats(0.0, V_LIMIT))
    motion = {
        "delay": draw(st.sampled_from([0.0, 0.0, 1.0, 3.0])),
        "accel": draw(st.sampled_from([0.0, 0.0, -1.0, 0.5])),
    }
    if draw(st.booleans()):
        arm = draw(st.sampled_from(sorted(APPROACHES)))
        at, heading, exits = APPROACHES[arm]
        x, y = at(draw(st.floats(9.0, 150.0)))
        goal = draw(st.sampled_from(exits))
    else:
        name = draw(st.sampled_from(sorted(EXITS)))
        at, heading = EXITS[name]
        x, y = at(draw(st.floats(9.0, 150.0)))
        goal = at(260.0)
    return car(oid, x, y, heading, speed, goal, **motion)


@st.composite
def scenes(draw: st.DrawFn) -> Scenario:
    count = draw(st.integers(0, 5))
    return scene(draw(ego_states()), *[draw(objects(i)) for i in range(count)])


def ego_boxes_at(sc: Scenario, x: np.ndarray, y: np.ndarray, heading: np.ndarray) -> np.ndarray:
    """The ego's boxes at the poses (x, y, heading), each (T,)."""
    return shapely.polygons(
        [
            box_corners(*pose, sc.ego.length, sc.ego.width)
            for pose in zip(x, y, heading, strict=True)
        ]
    )


def ego_boxes(sc: Scenario, result) -> np.ndarray:
    tr = result.trajectory
    return ego_boxes_at(sc, tr.x, tr.y, tr.heading)


def object_boxes(sc: Scenario, t: np.ndarray) -> list[np.ndarray]:
    objs = sc.objects
    pos = objs.positions_at(t)
    heading = objs.headings_at(objs.positions_at(np.concatenate([[0.0], t])))[:, 1:]
    return [
        shapely.polygons(
            [
                box_corners(px, py, h, objs.length[i], objs.width[i])
                for (px, py), h in zip(pos[i], heading[i], strict=True)
            ]
        )
        for i in range(len(objs))
    ]


def hardest_stop_boxes(sc: Scenario, t: np.ndarray) -> np.ndarray:
    """The ego's boxes at t (T,) [s] on the jerk-limited stop with the hard limits (the
    planner's emergency stop), along its path at its initial lateral offset."""
    road = prepare(sc).road
    hard = PlannerConfig().limits
    stop = emergency_stop(
        np.concatenate([[0.0], t]), road.s0, sc.ego.speed, 0.0, hard.hard_min_accel,
        hard.hard_max_jerk,
    )  # fmt: skip
    return ego_boxes_at(sc, *road.path.to_cartesian(stop.s[1:], np.full(t.size, road.d0)))


def assert_invariants(sc: Scenario, result: PlanResult) -> None:
    """The issue's invariants of one plan: finite; 0 <= v <= the path's speed limit + 0.3 m/s;
    the hard acceleration and jerk limits unless it fell back; every overlap of the ego's
    planned boxes with an object's predicted boxes reported, and unavoidable."""
    tr = result.trajectory
    for name in ("x", "y", "heading", "speed", "accel"):
        assert np.all(np.isfinite(getattr(tr, name))), name
    assert np.all(tr.speed >= 0.0)
    assert np.all(tr.speed <= float(result.path.speed_limit.max()) + 0.3)
    if result.status is PlanStatus.OK:
        jerk = np.diff(np.concatenate([[0.0], tr.accel])) / DT
        assert np.all(tr.accel >= -2.5 - 0.02) and np.all(tr.accel <= 1.0 + 0.02)
        assert np.all(np.abs(jerk) <= 1.5 + 0.1)
    # The planner's own collision report covers every real overlap of the boxes, and each is
    # unavoidable: the hardest stop from the initial state meets the object too, or passes it
    # closer than the planner's margin for a stop that close (UNAVOIDABLE_WITHIN).
    ego_poly = ego_boxes(sc, result)
    hardest = None
    for oid, boxes in zip(sc.objects.ids, object_boxes(sc, tr.t), strict=True):
        if np.any(shapely.intersects(ego_poly, boxes)):
            assert oid in result.collisions, f"{oid} overlaps the plan unreported"
            hardest = hardest_stop_boxes(sc, tr.t) if hardest is None else hardest
            clearance = float(shapely.distance(hardest, boxes).min())
            assert clearance < UNAVOIDABLE_WITHIN, f"{oid} hit, the hardest stop clears it"
        else:
            assert oid not in result.collisions, f"{oid} reported, but never overlaps the plan"


@settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenes())
def test_plans_are_finite_within_limits_and_never_collide_unknowingly(sc: Scenario) -> None:
    assert_invariants(sc, plan(sc))


def test_the_invariants_hold_in_generated_traffic_on_town01(carla_rows: pa.Table) -> None:
    """CARLA's Town01 and SUMO traffic (the 40 scenarios of carla_town01_dataset at the
    paper's junction): every full scene, and every object the planner reacts to alone."""
    from counterfactual.dataset import scenarios_from_table

    checked = 0
    for _, sc in scenarios_from_table(carla_rows):
        full = plan(sc)
        assert_invariants(sc, full)
        for i, d in enumerate(full.decisions):
            if d.decision is not Decision.IGNORE:
                alone = replace(sc, objects=sc.objects.subset(np.array([i])))
                assert_invariants(alone, plan(alone))
                checked += 1
    assert checked > 0


@settings(max_examples=20, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(scenes(), min_size=2, max_size=5), st.randoms(use_true_random=False))
def test_the_same_scene_plans_the_same_whatever_came_before(batch, rnd) -> None:
    first = [plan(sc).trajectory for sc in batch]
    order = list(range(len(batch)))
    rnd.shuffle(order)
    for i in order:
        if rnd.random() < 0.5:
            clear_caches()  # as in a fresh worker process
        again = plan(batch[i]).trajectory
        for name in ("x", "y", "speed", "heading"):
            assert np.array_equal(getattr(again, name), getattr(first[i], name))


def test_the_caches_are_not_what_makes_plans_equal() -> None:
    """Plans stay equal when the caches are cleared between them (the QP itself is
    deterministic, with OSQP's state reset before every solve)."""
    sc = scene(
        ego(-2.0, 40.0, SOUTH, 10.0, (-2.0, -250.0)), car("a", -35.0, -2.0, EAST, 8.0, (2.0, 250.0))
    )
    first = plan(sc).trajectory
    plan(scene(ego(2.0, -60.0, NORTH, 3.0, (2.0, 250.0))))
    clear_caches()
    again = plan(sc).trajectory
    assert np.array_equal(first.x, again.x) and np.array_equal(first.speed, again.speed)
    assert math.isfinite(float(again.x[-1]))


# Plans the examples and prints a digest of their trajectories (run in a fresh interpreter).
_DIGEST_OF_THE_EXAMPLES = """
import glob, hashlib, sys
from planner import Scenario, plan
digest = hashlib.sha256()
for path in sorted(glob.glob(sys.argv[1] + "/*.json")):
    tr = plan(Scenario.load(path)).trajectory
    for array in (tr.x, tr.y, tr.speed, tr.heading):
        digest.update(array.tobytes())
print(digest.hexdigest())
"""

# numpy's SIMD code paths above the x86-64-v2 baseline (numpy 2's names, then numpy 1's; names
# numpy does not know are ignored).
_ABOVE_BASELINE = "X86_V3 X86_V4 AVX512_ICL AVX512_SPR AVX2 FMA3 AVX512F AVX512CD AVX512_SKX"


def test_plans_do_not_depend_on_the_cpus_simd_paths_of_numpy() -> None:
    """numpy picks a SIMD implementation per CPU for some float64 functions (x**3 through
    np.power differs in the last bit for 5% of values between AVX-512 and the x86-64-v2
    baseline on this project's machines): plans must not depend on it. The examples plan the
    same with numpy's code paths above the baseline disabled (on a CPU without them, the same
    paths are compared)."""
    examples = Path(__file__).resolve().parents[2] / "examples"

    def digest(env: dict[str, str]) -> str:
        out = subprocess.run(
            [sys.executable, "-c", _DIGEST_OF_THE_EXAMPLES, str(examples)],
            capture_output=True,
            text=True,
            env=env,
            check=False,
        )
        if "cannot disable CPU feature" in out.stderr:
            pytest.skip("this numpy's baseline includes a feature the test disables")
        assert out.returncode == 0, out.stderr
        return out.stdout.strip()

    env = {k: v for k, v in os.environ.items() if k != "NPY_DISABLE_CPU_FEATURES"}
    assert digest(env) == digest({**env, "NPY_DISABLE_CPU_FEATURES": _ABOVE_BASELINE})


def test_a_car_turning_across_an_emergency_stop_in_a_curve_is_reported() -> None:
    # Found by the invariant above: the ego turns right from the top arm into the stem and
    # brakes to a stop in the junction (fallback); a car from the bottom turns left into the
    # same exit across it. The overlap is at a corner of the ego's box that the curved
    # corridor does not cover; the exact box check reports it.
    turn = [(1.79503115, -5.385919), (-0.09176164, -0.95852646), (-3.94489408, 1.4709044)]
    slowing = [-8.27123312, -12.39623312, -16.27123312, -19.89623312, -23.27123312]
    slowing += [-26.39623312, -29.27123312, -31.89623312, -34.27123312, -36.39623312]
    slowing += [-38.27123312, -39.89623312, -41.27123312, -42.39623312, -43.27123312]
    slowing += [-43.89623312, -44.27123312]
    points = turn + [(x, 2.0) for x in slowing]
    sc = scene(
        ego(-2.0, 20.0, SOUTH, 9.21875, (-250.0, 2.0)),
        object_dict("o0", 2.0, -10.5, NORTH, 10.5, points),
    )
    result = plan(sc)
    ego_poly = ego_boxes(sc, result)
    boxes = object_boxes(sc, result.trajectory.t)[0]
    assert np.any(shapely.intersects(ego_poly, boxes))
    assert result.collisions == ("o0",)
