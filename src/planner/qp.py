"""A thin QP layer: one problem type, OSQP with a per-pattern cache, or any qpsolvers backend.

The problem is  minimise 1/2 x^T P x + q^T x  subject to  l <= A x <= u.

The OSQP wrapper keeps one solver object per cost matrix and constraint pattern and updates
the constraint values and vectors in place, so repeated plans skip the set-up. It never lets state
carry over from one call to the next: before each solve it resets the step size rho, and warm
starts from the caller's guess with zero duals. OSQP's data scaling is off (see
SolverConfig). Adaptive rho runs on a fixed iteration interval,
not on OSQP's default timing-based rule, so the result depends on the input alone.
"""

from __future__ import annotations

import functools
import hashlib
import threading
import time
from collections import OrderedDict
from dataclasses import dataclass
from typing import Any

import numpy as np
import osqp
from scipy import sparse

from planner.config import SolverConfig


@dataclass(frozen=True)
class QuadraticProgram:
    """A convex QP in OSQP form.

    Attributes:
        P: (n, n) sparse CSC, upper triangle of the symmetric cost Hessian.
        q: (n,) linear cost.
        A: (m, n) sparse CSC constraint matrix.
        l: (m,) lower bounds (-inf allowed).
        u: (m,) upper bounds (+inf allowed).
        pattern_key: A digest of P (pattern and values) and of A's pattern, from a builder
            that knows them by a few numbers; None to hash the matrices themselves.
    """

    P: sparse.csc_matrix
    q: np.ndarray
    A: sparse.csc_matrix
    l: np.ndarray
    u: np.ndarray
    pattern_key: bytes | None = None

    @functools.cached_property
    def shapes(self) -> tuple[tuple[int, int], tuple[int, int]]:
        """The shapes of P and A (kept: scipy's shape property is slow for a solver's key)."""
        return self.P.shape, self.A.shape

    @property
    def num_variables(self) -> int:
        """n."""
        return int(self.q.shape[0])

    @property
    def num_constraints(self) -> int:
        """m."""
        return int(self.l.shape[0])


@dataclass(frozen=True)
class QPSolution:
    """A solver's answer.

    Attributes:
        x: (n,) primal solution (NaN when the solver returned none).
        y: (m,) dual solution (zeros when the backend does not give one).
        status: "solved", "infeasible", "max_iter" or "error".
        iterations: Solver iterations (0 when the backend does not say).
        solve_time_s: Wall time of the solver's own calls [s] (OSQP: its set-up or updates,
            the warm start and the solve; not this layer's checks around them).

    How far x breaks the constraints is constraint_violation(problem, x), computed where a
    caller needs it (an iterate that hit the iteration limit).
    """

    x: np.ndarray
    y: np.ndarray
    status: str
    iterations: int
    solve_time_s: float

    @property
    def ok(self) -> bool:
        """True when the solver found a finite solution."""
        return self.status == "solved" and bool(np.isfinite(self.x).all())


# OSQP adaptive-rho interval [iterations]: fixed so that runs are reproducible.
_ADAPTIVE_RHO_INTERVAL = 25

_OSQP_STATUS = {
    "solved": "solved",
    "solved inaccurate": "solved",
    "primal infeasible": "infeasible",
    "primal infeasible inaccurate": "infeasible",
    "dual infeasible": "infeasible",
    "dual infeasible inaccurate": "infeasible",
    "maximum iterations reached": "max_iter",
}


@dataclass
class CachedOsqp:
    """An osqp.OSQP object (called through its public methods only), the values of A it was
    last given (a copy, (nnz,)), and whether its last solve changed rho (adaptive rho): only
    then is rho reset before the next."""

    solver: Any
    a_values: np.ndarray
    rho_changed: bool = False


# OSQP objects, one per (P, sparsity pattern of A, settings), least recently used first. New
# values of A (the follow rows' coefficients change with every problem) are updated in place:
# with OSQP's scaling off that is a numeric refactorisation of the same KKT pattern, which
# gives bit for bit the solver a fresh set-up would (tests/planner/test_qp.py), at a third of
# its cost. One cache per thread: OSQP's extension releases the GIL while it works, and two
# threads updating and solving one solver object corrupt its memory.
_OSQP_CACHE_SIZE = 64
_threads = threading.local()


def _osqp_cache() -> OrderedDict[tuple[object, ...], CachedOsqp]:
    """This thread's cached OSQP objects (made on first use)."""
    cache: OrderedDict[tuple[object, ...], CachedOsqp] | None = getattr(_threads, "cache", None)
    if cache is None:
        cache = OrderedDict()
        _threads.cache = cache
    return cache


def constraint_violation(problem: QuadraticProgram, x: np.ndarray) -> float:
    """max(l - A x, A x - u, 0) over the rows (inf for a non-finite x)."""
    if not np.isfinite(x).all():
        return float("inf")
    ax = problem.A @ x
    over = np.maximum(problem.l - ax, ax - problem.u)
    return float(max(over.max(initial=0.0), 0.0))


def clear_qp_cache() -> None:
    """Drops this thread's cached OSQP objects."""
    _osqp_cache().clear()


def _problem_key(problem: QuadraticProgram, settings: SolverConfig) -> tuple[object, ...]:
    """What identifies a solver: the builder's key of P and of A's pattern (or, without one, a
    digest of those matrices), the shapes and the settings."""
    pattern = problem.pattern_key
    if pattern is None:
        h = hashlib.blake2b(digest_size=16)
        for array in (
            problem.P.indptr,
            problem.P.indices,
            problem.P.data,
            problem.A.indptr,
            problem.A.indices,
        ):
            h.update(np.ascontiguousarray(array).tobytes())
        pattern = h.digest()
    return (pattern, *problem.shapes, settings)


def _update_osqp(entry: CachedOsqp, problem: QuadraticProgram, rho: float) -> float:
    """A cached solver given the problem: the values of A where they changed (bit for bit), the
    vectors, and rho back to its initial value if the last solve changed it (setting the same
    rho again would refactorise the same matrix). Returns the time OSQP's calls took [s]."""
    solver = entry.solver
    a_changed = problem.A.data.tobytes() != entry.a_values.tobytes()
    start = time.perf_counter()
    if a_changed:
        solver.update(Ax=problem.A.data)
    solver.update(q=problem.q, l=problem.l, u=problem.u)
    if entry.rho_changed:
        solver.update_settings(rho=rho)
    spent = time.perf_counter() - start
    if a_changed:
        entry.a_values[:] = problem.A.data
    return spent


def _run_osqp(
    entry: CachedOsqp, x0: np.ndarray, y0: np.ndarray
) -> tuple[str, int, Any, Any, float]:
    """Warm-starts and solves; (status, iterations, x, y) with OSQP's own status text, and the
    time the warm start and the solve took [s]."""
    start = time.perf_counter()
    entry.solver.warm_start(x=x0, y=y0)
    result = entry.solver.solve(raise_error=False)
    spent = time.perf_counter() - start
    info = result.info
    # Without the count, assume rho changed: resetting it is then merely redundant.
    entry.rho_changed = int(getattr(info, "rho_updates", 1)) > 0
    return str(info.status), int(info.iter), result.x, result.y, spent


def _osqp_status(text: str) -> str:
    return _OSQP_STATUS.get(text.lower(), "error")


def solve_osqp(
    problem: QuadraticProgram,
    x0: np.ndarray,
    settings: SolverConfig,
    y0: np.ndarray | None = None,
) -> QPSolution:
    """Solves with a cached OSQP object, warm-started from x0 and y0 (zeros when None), with
    rho reset first. solve_time_s is the time of OSQP's own calls: its set-up or updates, the
    warm start and the solve."""
    key = _problem_key(problem, settings)
    y_start = np.zeros(problem.num_constraints) if y0 is None else y0
    cache = _osqp_cache()
    entry = cache.get(key)
    if entry is None:
        start = time.perf_counter()
        solver = osqp.OSQP()
        # Copies: the wrapper keeps the matrices it is set up with and, on update(Ax=...),
        # points the kept A's data at the array it is given; ours must stay ours.
        solver.setup(
            problem.P.copy(),
            problem.q,
            problem.A.copy(),
            problem.l,
            problem.u,
            verbose=False,
            eps_abs=settings.eps_abs,
            eps_rel=settings.eps_rel,
            max_iter=settings.max_iter,
            polishing=settings.polish,
            rho=settings.rho,
            adaptive_rho=True,
            adaptive_rho_interval=_ADAPTIVE_RHO_INTERVAL,
            warm_starting=True,
            check_termination=settings.check_termination,
            scaling=0,
        )
        spent = time.perf_counter() - start
        entry = CachedOsqp(solver, np.array(problem.A.data, dtype=float))
        cache[key] = entry
        if len(cache) > _OSQP_CACHE_SIZE:
            cache.popitem(last=False)
    else:
        cache.move_to_end(key)
        spent = _update_osqp(entry, problem, settings.rho)
    text, iterations, x_out, y_out, solving = _run_osqp(entry, x0, y_start)
    elapsed = spent + solving
    status = _osqp_status(text)
    x = np.asarray(x_out, dtype=float) if x_out is not None else None
    y = np.asarray(y_out, dtype=float) if y_out is not None else None
    if x is None or x.shape != (problem.num_variables,):
        x = np.full(problem.num_variables, np.nan)
    if y is None or y.shape != (problem.num_constraints,) or not np.isfinite(y).all():
        y = np.zeros(problem.num_constraints)
    return QPSolution(x=x, y=y, status=status, iterations=iterations, solve_time_s=elapsed)


def solve_qpsolvers(
    problem: QuadraticProgram, x0: np.ndarray, settings: SolverConfig
) -> QPSolution:
    """Hands the same problem to qpsolvers (rows with l == u become equalities)."""
    import qpsolvers

    no_duals = np.zeros(problem.num_constraints)
    if settings.name not in qpsolvers.available_solvers:
        return QPSolution(np.full(problem.num_variables, np.nan), no_duals, "error", 0, 0.0)
    A = problem.A.tocsr()
    eq = problem.l == problem.u
    upper = ~eq & np.isfinite(problem.u)
    lower = ~eq & np.isfinite(problem.l)
    G = sparse.vstack([A[upper], -A[lower]]).tocsc()
    h = np.concatenate([problem.u[upper], -problem.l[lower]])
    P = problem.P + sparse.triu(problem.P, k=1).T
    start = time.perf_counter()
    try:
        x = qpsolvers.solve_qp(
            P.tocsc(),
            problem.q,
            G=G,
            h=h,
            A=A[eq].tocsc(),
            b=problem.l[eq],
            solver=settings.name,
            initvals=x0,
        )
    except Exception:  # any backend failure is a failed solve, never an exception upstream
        x = None
    elapsed = time.perf_counter() - start
    if x is None:
        nan = np.full(problem.num_variables, np.nan)
        return QPSolution(nan, no_duals, "infeasible", 0, elapsed)
    return QPSolution(np.asarray(x, dtype=float), no_duals, "solved", 0, elapsed)


def solve(
    problem: QuadraticProgram,
    x0: np.ndarray,
    settings: SolverConfig,
    y0: np.ndarray | None = None,
) -> QPSolution:
    """Solves `problem` with the configured backend, warm-started from `x0` (n,) and, for
    OSQP, the duals `y0` (m,) (zeros when None). Both must come from the caller's input alone
    (or from an earlier solve of the same call) for results not to depend on call order."""
    if settings.name == "osqp":
        return solve_osqp(problem, x0, settings, y0)
    return solve_qpsolvers(problem, x0, settings)
