"""The pass re-check: every `pass` decided again against the plan made with the other
objects (docs/planner.md, section 5); the objects it no longer passes first are yielded to or
followed."""

from __future__ import annotations

from collections.abc import Sequence

from planner.obstacles import (
    Decision,
    EgoTiming,
    ObjectConstraint,
    SceneAnalysis,
    continued_pass_decisions,
    nudged_part,
    object_constraints,
    object_decisions,
)
from planner.prepared import (
    PreparedScene,
)
from planner.scenario import ObjectTracks
from planner.speed_solve import (
    SpeedSolution,
    hardest_stop,
    tier_named,
)
from planner.timing import (
    _continuation,
    timing_of,
)


def _failed_passes(
    prepared: PreparedScene,
    analysis: SceneAnalysis,
    objects: ObjectTracks,
    solution: SpeedSolution,
) -> list[int]:
    """The objects of `analysis` (at their indices in `objects`) decided `pass` that the ego of
    `solution` no longer passes first: each decided again, as analyse decides it, with the
    timing of that plan instead of the free plan's."""
    passing = [j for j, p in enumerate(analysis.parts) if p.decision.decision is Decision.PASS]
    if not passing:
        return []
    cfg, road, ego = prepared.config, prepared.road, prepared.scenario.ego
    # Each decision asks when the ego reaches positions up to its zone's end (plus half the
    # ego's length); the continuation beyond the plan is built only when one lies beyond it.
    zones = [analysis.parts[j].decision.zone for j in passing]
    reach = max(z[1] for z in zones if z is not None) + 0.5 * ego.length
    continued = reach > solution.s[-1]
    # (Only the decisions are needed: all of them in one compiled call, with the plan's
    # continuation where it has the usual form.)
    continuation = _continuation(road, solution, cfg) if continued else None
    if continuation is not None:
        stop = hardest_stop(road, *prepared.initial, cfg, tier_named(cfg.limits, "hard").limits)
        decisions = continued_pass_decisions(
            prepared.context,
            analysis.occupancy,
            passing,
            continuation,
            (stop.t, stop.s),
            ego.length,
        )
    else:
        timing = timing_of(road, prepared.initial, solution, cfg, ego.length, ego.width, continued)
        decisions = object_decisions(prepared.context, analysis.occupancy, passing, timing)
    return [j for j, d in zip(passing, decisions, strict=True) if d is not Decision.PASS]


def _decide_again(
    prepared: PreparedScene,
    analysis: SceneAnalysis,
    objects: ObjectTracks,
    rows: Sequence[int],
    timing: EgoTiming,
    change: str,
) -> list[ObjectConstraint]:
    """The objects at `rows` of `analysis` (and of `objects`) decided again as analyse decides
    them, with the ego's `timing`: forced to yield ('force_yield', in one compiled call) or
    nudged ('nudged')."""
    if change == "nudged":
        return [nudged_part(objects.ids[j], prepared.t.size) for j in rows]
    assert change == "force_yield", change
    return object_constraints(
        prepared.context,
        analysis.occupancy,
        rows,
        [objects.ids[j] for j in rows],
        timing,
        [True] * len(rows),
    )
