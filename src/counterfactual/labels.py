"""Counterfactual relevance: how much one object changes the ego's plan (pure numpy on top of
``planner.plan``).

For a scenario with N objects:

- add (the paper's eq. 2): plan in the empty scene (the reference), then once per object with
  only that object added; relevance_n = ADE(plan({n}), plan({})).
- remove (the baseline of earlier work): plan with all objects, then with all but object n;
  relevance_n = ADE(plan(all \\ {n}), plan(all)). It shows confounding: when two objects each
  make the ego stop, removing either one changes nothing.

ADE is the mean over the planned steps of the Euclidean distance between the ego positions of
the two plans. Every counterfactual is a masked copy of the one immutable scenario
(``Scenario.with_objects``), never a mutation.

Pruning (``LabelConfig.prune``, on by default) makes the same labels with fewer plans. The
planner decides about each object from that object's predicted occupancy and the ego's plan in
the empty scene alone (planner.obstacles), and an object it ignores adds no constraint at all.
So one plan of the full scene tells, through ``PlanResult.decisions``, which objects the planner
ignores; for those, plan({n}) is the reference plan (add: ADE exactly 0) and removing n, or any
other ignored object, leaves the plan as it is (remove: ADE exactly 0, and
plan(all \\ {n}) = plan(active \\ {n}) for the others). The labels are bit-identical to the
definition's: tests/counterfactual/test_labels.py compares both on a hand-made scene and
test_dataset.py on generated traffic, so a planner change that broke the argument fails there.

Any planner can make the labels (``label(..., planner=...)``): an object with a
``plan(scenario) -> PlanLike`` method (:class:`Planner`), whose result's trajectory has x, y of
the horizon's 50 points. The default is ours, :class:`DefaultPlanner` (``planner.plan``). Pruning
needs our planner's decisions and the argument above, which holds for our planner only: another
planner plans every counterfactual scene (each distinct set of objects once), and its labels are
never shortcut to 0.
"""

from __future__ import annotations

import time
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

from counterfactual.config import LabelConfig, Mode
from planner import PlannerConfig, PlanResult, Scenario, plan, plan_prepared, prepare
from planner.obstacles import Decision

_DEFAULT = LabelConfig()


class TrajectoryLike(Protocol):
    """What the labeller reads of a planned trajectory (planner.Trajectory is one).

    Attributes:
        x: (T,) ego centre x [m] at t = dt, 2 dt, ..., T dt; T = the horizon's steps
            (LabelConfig.planner.horizon: 50 steps of 0.1 s, the paper's 5 s).
        y: (T,) ego centre y [m] at the same times.
    """

    @property
    def x(self) -> np.ndarray: ...

    @property
    def y(self) -> np.ndarray: ...


class PlanLike(Protocol):
    """What the labeller reads of a plan (planner.PlanResult is one).

    Attributes:
        trajectory: The planned ego trajectory.

    A plan may also have ``status``, a string or a string enum such as planner.PlanStatus
    ('ok', 'fallback'); the labels record it, and 'ok' where a plan has none.
    """

    @property
    def trajectory(self) -> TrajectoryLike: ...


@runtime_checkable
class Planner(Protocol):
    """A planner the labeller can call: one plan per scenario, no state that changes a plan.

    The labeller calls ``plan`` with masked copies of one scenario (``Scenario.with_objects``):
    the empty scene, each object alone, the full scene and all-but-one, as the modes need.
    """

    def plan(self, scenario: Scenario) -> PlanLike:
        """The ego's plan in `scenario` (its trajectory: TrajectoryLike)."""
        ...


@dataclass(frozen=True)
class DefaultPlanner:
    """Our planner, ``planner.plan`` with a configuration: the labeller's default.

    The labeller recognises it (this class exactly, not a subclass) and then plans from one
    prepared scene and prunes the objects the planner ignores (module docstring), with the same
    labels as calling ``plan`` on every counterfactual scene.

    Attributes:
        config: The planner's configuration.
    """

    config: PlannerConfig = field(default_factory=PlannerConfig)

    def plan(self, scenario: Scenario) -> PlanResult:
        """planner.plan(scenario, self.config)."""
        return plan(scenario, self.config)


def ade(a: TrajectoryLike, b: TrajectoryLike) -> float:
    """Average displacement error [m] between two planned trajectories (the paper's eq. 2).

    Args:
        a: A plan; x, y of shape (T,).
        b: A plan on the same time grid; x, y of shape (T,).

    Returns:
        mean_k ||(a.x_k, a.y_k) - (b.x_k, b.y_k)||, >= 0; exactly 0 for identical plans.
    """
    if a.x.shape != b.x.shape:
        raise ValueError(f"trajectories differ in length: {a.x.shape} vs {b.x.shape}")
    return float(np.mean(np.hypot(a.x - b.x, a.y - b.y)))


@dataclass(frozen=True)
class Labels:
    """Counterfactual labels of one scenario, N objects in the scenario's order.

    Attributes:
        object_ids: (N,) object ids.
        add: (N,) add-one relevance [m] (NaN when the add mode was not asked for).
        remove: (N,) removal relevance [m] (NaN when the remove mode was not asked for).
        add_status: (N,) status of each add-one plan ('ok' | 'fallback'; '' when not run).
        remove_status: (N,) status of each all-but-one plan ('' when not run).
        decisions: (N,) the planner's decision about each object in the full scene
            ('ignore', 'stop', 'follow', 'yield', 'pass'; '' when the full scene was not
            planned or the planner is not ours).
        reference_status: Status of the empty-scene plan (the add mode's reference).
        full_status: Status of the full-scene plan (the remove mode's reference; '' when not
            planned).
        plans: Number of planner calls made.
        plan_time_s: Their summed wall time [s].
        solve_time_s: Time in our planner's QP solver [s], each solve once: the empty-scene
            plan's (solved when the scene is prepared, then reused) and those of the plans
            that differ from it; 0 with another planner.
    """

    object_ids: tuple[str, ...]
    add: np.ndarray
    remove: np.ndarray
    add_status: tuple[str, ...]
    remove_status: tuple[str, ...]
    decisions: tuple[str, ...]
    reference_status: str
    full_status: str
    plans: int
    plan_time_s: float = 0.0
    solve_time_s: float = 0.0

    def relevance(self, mode: Mode | str = Mode.ADD) -> dict[str, float]:
        """{object id: relevance [m]} for one mode."""
        values = self.add if Mode(mode) is Mode.ADD else self.remove
        return {oid: float(v) for oid, v in zip(self.object_ids, values, strict=True)}


def label(
    scenario: Scenario,
    modes: Iterable[Mode | str] = (Mode.ADD, Mode.REMOVE),
    config: LabelConfig | None = None,
    planner: Planner | None = None,
) -> Labels:
    """Labels every object of a scenario by its counterfactual relevance.

    Each distinct set of objects is planned once: with one or two objects the removal and the
    add-one scenes coincide, and with our planner the set of objects it does not ignore plans
    like the full scene (module docstring).

    Args:
        scenario: A validated scenario (it is never modified).
        modes: The counterfactuals to compute.
        config: Pruning and our planner's configuration; defaults to LabelConfig().
        planner: The planner whose plans are compared; defaults to
            DefaultPlanner(config.planner). Another planner is called on every counterfactual
            scene (no pruning); config.planner.horizon then only sets the number of points
            its trajectories must have.

    Returns:
        The labels; objects in the scenario's order.

    Raises:
        ValueError: When another planner's trajectory does not have x and y of shape
            (horizon steps,) with finite values.
    """
    cfg = config or _DEFAULT
    wanted = {Mode(m) for m in modes}
    n = len(scenario.objects)
    ids = scenario.objects.ids
    chosen = planner if planner is not None else DefaultPlanner(cfg.planner)
    plans: _PreparedPlans | _ProtocolPlans
    if type(chosen) is DefaultPlanner:
        plans = _PreparedPlans(scenario, chosen.config)
    else:
        plans = _ProtocolPlans(scenario, chosen, cfg.planner.horizon.steps)
    prune = cfg.prune and isinstance(plans, _PreparedPlans)
    reference = plans.plan(())
    add = np.full(n, np.nan)
    remove = np.full(n, np.nan)
    add_status = [""] * n
    remove_status = [""] * n
    decisions = [""] * n
    full: PlanLike | None = None
    if n and (prune or Mode.REMOVE in wanted):
        full = plans.plan(tuple(range(n)))
        if isinstance(full, PlanResult):
            by_id = {d.object_id: d.decision.value for d in full.decisions}
            decisions = [by_id.get(oid, "") for oid in ids]
    # The objects whose counterfactual plans must be made; our planner ignores the others.
    if prune and full is not None:
        active = tuple(i for i in range(n) if decisions[i] != Decision.IGNORE.value)
        if active:
            plans.known.setdefault(active, full)
    else:
        active = tuple(range(n))
    if Mode.ADD in wanted:
        for i in range(n):
            alone = plans.plan((i,)) if i in active else reference
            add[i] = ade(alone.trajectory, reference.trajectory) if i in active else 0.0
            add_status[i] = status_of(alone)
    if Mode.REMOVE in wanted and full is not None:
        for i in range(n):
            without = plans.plan(tuple(j for j in active if j != i)) if i in active else full
            remove[i] = ade(without.trajectory, full.trajectory) if i in active else 0.0
            remove_status[i] = status_of(without)
    return Labels(
        object_ids=ids,
        add=add,
        remove=remove,
        add_status=tuple(add_status),
        remove_status=tuple(remove_status),
        decisions=tuple(decisions),
        reference_status=status_of(reference),
        full_status=status_of(full) if full is not None else "",
        plans=plans.calls,
        plan_time_s=plans.plan_time_s,
        solve_time_s=plans.solve_time_s,
    )


def relevance(
    scenario: Scenario,
    mode: Mode | str = Mode.ADD,
    config: LabelConfig | None = None,
    planner: Planner | None = None,
) -> dict[str, float]:
    """{object id: relevance [m]} of every object in a scenario.

    Args:
        scenario: A validated scenario.
        mode: 'add' (the paper's add-one ADE) or 'remove' (the removal baseline).
        config: Pruning and our planner's configuration; defaults to LabelConfig().
        planner: Any Planner; defaults to ours, DefaultPlanner(config.planner) (see label).

    Returns:
        The relevance of each object [m], >= 0, in the scenario's order.
    """
    return label(scenario, modes=(mode,), config=config, planner=planner).relevance(mode)


def status_of(result: PlanLike) -> str:
    """A plan's status as a string: its `status` (a string or a string enum's value), or 'ok'
    for a plan that has none."""
    status = getattr(result, "status", "ok")
    return str(getattr(status, "value", status))


class _PreparedPlans:
    """Our planner's plans of subsets of one scenario's objects, each distinct subset once,
    from one prepared scene (planner.prepare: the route, the empty-scene plan and every
    object's analysis are made once; plan_prepared gives the same plans as fresh scenes, bit
    for bit)."""

    def __init__(self, scenario: Scenario, config: PlannerConfig) -> None:
        self.prepared = prepare(scenario, config)
        self.known: dict[tuple[int, ...], PlanLike] = {}
        self.calls = 0
        self.plan_time_s = 0.0
        self.solve_time_s = self.prepared.free.solve_time_s

    def plan(self, objects: tuple[int, ...]) -> PlanLike:
        """The plan with the objects at these indices (ascending) only."""
        if objects not in self.known:
            result = plan_prepared(self.prepared, list(objects))
            self.calls += 1
            self.plan_time_s += result.plan_time_s
            # A plan the objects leave unchanged reuses the empty-scene plan, whose solve
            # was counted when the scene was prepared.
            if not result.speed_reused:
                self.solve_time_s += result.solve_time_s
            self.known[objects] = result
        return self.known[objects]


class _ProtocolPlans:
    """Another planner's plans of subsets of one scenario's objects, each distinct subset
    once, each checked: x and y of shape (steps,), finite."""

    def __init__(self, scenario: Scenario, planner: Planner, steps: int) -> None:
        self.scenario = scenario
        self.planner = planner
        self.steps = steps
        self.known: dict[tuple[int, ...], PlanLike] = {}
        self.calls = 0
        self.plan_time_s = 0.0
        self.solve_time_s = 0.0

    def plan(self, objects: tuple[int, ...]) -> PlanLike:
        """The plan with the objects at these indices (ascending) only."""
        if objects not in self.known:
            start = time.perf_counter()
            result = self.planner.plan(self.scenario.with_objects(list(objects)))
            self.plan_time_s += time.perf_counter() - start
            self.calls += 1
            self._check(result)
            self.known[objects] = result
        return self.known[objects]

    def _check(self, result: PlanLike) -> None:
        """Raises ValueError unless the plan's x and y are finite arrays of shape (steps,)."""
        name = type(self.planner).__name__
        for axis in ("x", "y"):
            values = np.asarray(getattr(result.trajectory, axis), dtype=float)
            if values.shape != (self.steps,):
                raise ValueError(
                    f"planner {name} returned trajectory.{axis} of shape {values.shape}; "
                    f"the labeller needs ({self.steps},)"
                )
            if not np.isfinite(values).all():
                raise ValueError(f"planner {name} returned a non-finite trajectory.{axis}")
