"""The speed QP: known answers, and the follow rows' scaling leaves the solution unchanged."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from planner.config import CostConfig, SolverConfig
from planner.qp import QPSolution, solve
from planner.speed_qp import (
    MotionLimits,
    SpeedLayout,
    SpeedProblem,
    build_speed_qp,
)

DT, STEPS = 0.1, 50
T = np.arange(STEPS + 1) * DT
HARD = MotionLimits(min_accel=-2.5, max_accel=1.0, min_jerk=-1.5, max_jerk=1.5)
TIGHT = SolverConfig(eps_abs=1.0e-9, eps_rel=1.0e-9, max_iter=200_000)


def problem(v0: float, follow_coef: np.ndarray, follow_max: np.ndarray) -> SpeedProblem:
    """The ego from s = 0 at v0 [m/s], tracking v0 with a 15 m/s bound and the given follow
    rows s_k + c_k v_k <= f_k."""
    n1 = STEPS + 1
    return SpeedProblem(
        dt=DT,
        s0=0.0,
        v0=v0,
        a0=0.0,
        v_ref=np.full(n1, v0),
        v_max=np.full(n1, 15.0),
        s_max=np.full(n1, np.inf),
        s_min=np.full(n1, -np.inf),
        follow_coef=follow_coef,
        follow_max=follow_max,
    )


FOLLOW_ROW_NORM = CostConfig().follow_row_norm


def solve_from_constant_speed(
    p: SpeedProblem, settings: SolverConfig, cost: CostConfig | None = None
) -> QPSolution:
    """The QP of `p` (with the `cost` config, default the defaults) solved from the guess
    s = v0 t, v = v0, a = 0."""
    qp, _ = build_speed_qp(p, HARD, cost or CostConfig())
    guess = np.concatenate([p.v0 * T, np.full(STEPS + 1, p.v0), np.zeros(STEPS + 1)])
    return solve(qp, guess, settings)


def solved(p: SpeedProblem, cost: CostConfig | None = None) -> tuple[np.ndarray, ...]:
    """(s, v, a) of `p` solved to 1e-9."""
    result = solve_from_constant_speed(p, TIGHT, cost)
    assert result.status == "solved"
    layout = SpeedLayout(STEPS)
    return result.x[layout.s], result.x[layout.v], result.x[layout.a]


def lead_problem() -> SpeedProblem:
    """A follow row that binds: s + 14 v <= 200 m holds at the start (168 m) but not at
    12 m/s for long, so the ego slows down."""
    return problem(12.0, np.full(STEPS + 1, 14.0), np.full(STEPS + 1, 200.0))


def test_no_binding_constraint_keeps_the_initial_speed() -> None:
    s, v, a = solved(problem(10.0, np.ones(STEPS + 1), np.full(STEPS + 1, np.inf)))
    np.testing.assert_allclose(v, 10.0, atol=1.0e-6)
    np.testing.assert_allclose(s, 10.0 * T, atol=1.0e-6)
    np.testing.assert_allclose(a, 0.0, atol=1.0e-6)


def test_every_follow_row_has_the_set_norm() -> None:
    coef = np.linspace(2.0, 15.0, STEPS + 1)
    p = problem(12.0, coef, np.full(STEPS + 1, 300.0))
    qp, _ = build_speed_qp(p, HARD, CostConfig())
    rows = qp.A.tocsr()[-(STEPS + 1) :]
    np.testing.assert_allclose(np.sqrt(rows.multiply(rows).sum(axis=1)).A1, FOLLOW_ROW_NORM)
    # The coefficients' ratio is c_k and the bound is scaled with the row.
    speed = rows[:, STEPS + 1 : 2 * (STEPS + 1)].diagonal()
    position = rows[:, : STEPS + 1].diagonal()
    np.testing.assert_allclose(speed / position, coef, rtol=1.0e-12)
    np.testing.assert_allclose(qp.u[-(STEPS + 1) :] / position, 300.0, rtol=1.0e-12)


def test_a_binding_follow_row_slows_the_ego_and_holds() -> None:
    s, v, _ = solved(lead_problem())
    assert v[-1] < 11.0
    assert (s + 14.0 * v <= 200.0 + 1.0e-6).all()
    assert np.isclose((s + 14.0 * v).max(), 200.0, atol=1.0e-4)  # it binds


@pytest.mark.parametrize("norm", [0.0, 1.0])
def test_the_scaling_leaves_the_solution_unchanged(norm) -> None:
    reference = solved(lead_problem())
    # 0: unscaled rows s_k + c_k v_k <= f_k.
    s, v, a = solved(lead_problem(), CostConfig(follow_row_norm=norm))
    np.testing.assert_allclose(s, reference[0], atol=1.0e-5)
    np.testing.assert_allclose(v, reference[1], atol=1.0e-5)
    np.testing.assert_allclose(a, reference[2], atol=1.0e-4)  # the least determined


def test_the_scaling_saves_iterations_at_the_default_tolerance() -> None:
    """The reason for the scaling (module docstring), on a problem with a binding row."""

    def iterations(cost: CostConfig) -> int:
        return solve_from_constant_speed(lead_problem(), SolverConfig(), cost).iterations

    assert iterations(CostConfig()) < iterations(CostConfig(follow_row_norm=0.0))


def test_the_vectors_are_the_problem_in_the_rows_layout() -> None:
    """q, l, u and the follow rows' values as the module docstring lays them out, bit for bit
    the numpy forms (the compiled planner._kernels.speed_qp_vectors fills them)."""
    rng = np.random.default_rng(3)
    n1, n = STEPS + 1, STEPS
    p = replace(
        problem(10.0, rng.uniform(1.0, 15.0, n1), rng.uniform(50.0, 300.0, n1)),
        v_ref=rng.uniform(0.0, 14.0, n1),
        v_max=rng.uniform(5.0, 15.0, n1),
        s_max=rng.uniform(10.0, 90.0, n1),
        s_min=-rng.uniform(0.0, 5.0, n1),
    )
    cost = CostConfig()
    qp, layout = build_speed_qp(p, HARD, cost)
    q = np.zeros(3 * n1)
    q[layout.v.start + 1 : layout.v.stop] = -2.0 * DT * cost.speed_weight * p.v_ref[1:]
    np.testing.assert_array_equal(qp.q, q)
    s_rows, v_rows = slice(2 * n, 2 * n + n1), slice(2 * n + n1, 2 * n + 2 * n1)
    scale = FOLLOW_ROW_NORM / np.sqrt(1.0 + p.follow_coef**2)
    np.testing.assert_array_equal(qp.l[s_rows][1:], p.s_min[1:])
    np.testing.assert_array_equal(qp.u[s_rows][1:], p.s_max[1:])
    np.testing.assert_array_equal(qp.u[v_rows][1:], p.v_max[1:])
    assert (qp.l[v_rows][1:] == 0.0).all()
    np.testing.assert_array_equal(qp.u[-n1:], scale * p.follow_max)
    follow = qp.A.tocsr()[-n1:].toarray()
    np.testing.assert_array_equal(follow[:, layout.s].diagonal(), scale)
    np.testing.assert_array_equal(follow[:, layout.v].diagonal(), scale * p.follow_coef)
    # The initial state, as equality rows; the acceleration and jerk limits.
    a_rows = slice(2 * n + 2 * n1, 2 * n + 3 * n1)
    for rows, value in ((s_rows, p.s0), (v_rows, p.v0), (a_rows, p.a0)):
        assert qp.l[rows][0] == qp.u[rows][0] == value
    assert (qp.l[a_rows][1:] == HARD.min_accel).all() and (qp.u[a_rows][1:] == HARD.max_accel).all()
    jerk = slice(2 * n + 3 * n1, 3 * n + 3 * n1)
    assert (qp.l[jerk] == HARD.min_jerk).all() and (qp.u[jerk] == HARD.max_jerk).all()
    assert (qp.l[: 2 * n] == 0.0).all() and (qp.u[: 2 * n] == 0.0).all()


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"v_ref": np.full(STEPS + 1, np.nan)}, "v_ref must be finite and v_max not NaN"),
        ({"v_max": np.full(STEPS + 1, np.nan)}, "v_ref must be finite and v_max not NaN"),
        ({"follow_coef": np.zeros(STEPS + 1)}, "follow_coef must be > 0"),
        ({"s_max": np.zeros(STEPS)}, r"SpeedProblem.s_max must have shape \(51,\)"),
    ],
)
def test_an_invalid_problem_is_refused_with_a_clear_error(change: dict, message: str) -> None:
    p = replace(problem(10.0, np.ones(STEPS + 1), np.full(STEPS + 1, np.inf)), **change)
    with pytest.raises(ValueError, match=message):
        p.validate()
    with pytest.raises(ValueError, match=message):
        build_speed_qp(p, HARD, CostConfig())
