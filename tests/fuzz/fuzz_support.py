"""Seeded mutations of the example scenes and the planner config, and the contract they are
checked against (tests/fuzz).

The contract: an input is either rejected (ScenarioError or ConfigError in the API; exit code 2,
nothing on stdout and one line `error: ...` on stderr from the command lines) or planned, and a
plan keeps the invariants: finite, 0 <= v <= max(the path's limit, v0) + 0.3 m/s, within the
config's hard acceleration and jerk limits when it is `ok`, every overlap with an object's
predicted boxes reported, and the stopped car of examples/stopped_car_ahead.json stopped for
with the config's stop margin.

RELEVANCE_FUZZ_CASES scales the number of cases (CI's default is small; `make fuzz` runs more).
"""

from __future__ import annotations

import copy
import dataclasses
import json
import math
import os
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

import numpy as np
import shapely

from planner import PlannerConfig, PlanResult, PlanStatus, Scenario
from planner.obstacles import Decision
from planner.scenario import box_corners

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
STOPPED_CAR = "stopped_car_ahead"


def fuzz_cases(default: int) -> int:
    """`default` times RELEVANCE_FUZZ_CASES / 100 (RELEVANCE_FUZZ_CASES is a percentage of the
    CI run's size; unset, 100)."""
    scale = float(os.environ.get("RELEVANCE_FUZZ_CASES", "100")) / 100.0
    return max(1, round(default * scale))


def examples() -> dict[str, dict[str, Any]]:
    """The example scenes' JSON documents by name."""
    return {p.stem: json.loads(p.read_text()) for p in sorted(EXAMPLES.glob("*.json"))}


# --- Scenario mutations -----------------------------------------------------------------------

HOSTILE_NUMBERS: tuple[Any, ...] = (
    math.nan,
    math.inf,
    -math.inf,
    0,
    -1,
    -1e-9,
    1e-9,
    1e300,
    -1e300,
    1e15,
    1e6,
    -1e308,
    10**400,
    -(10**400),
    71.0,
    30.5,
    0.05,
    True,
    None,
    "12",
    "",
    [],
    {},
    [1.0, 2.0],
)


def leaves(doc: Any, path: tuple[Any, ...] = ()) -> Iterator[tuple[Any, ...]]:
    """The paths (keys and indices) of every value in a JSON document, containers included."""
    yield path
    if isinstance(doc, dict):
        for k, v in doc.items():
            yield from leaves(v, (*path, k))
    elif isinstance(doc, list):
        for i, v in enumerate(doc):
            yield from leaves(v, (*path, i))


def _parent(doc: Any, path: tuple[Any, ...]) -> Any:
    for k in path[:-1]:
        doc = doc[k]
    return doc


def mutate(doc: dict[str, Any], rng: np.random.Generator) -> dict[str, Any]:
    """One to three random mutations of a scene's document (a copy): a hostile or scaled
    number, a deleted or unknown key, then perhaps copies of objects or of predicted points."""
    out = copy.deepcopy(doc)
    paths = [p for p in leaves(out) if p]
    ops = sorted(int(rng.integers(10)) for _ in range(int(rng.integers(1, 4))))
    for op in ops:
        path = paths[int(rng.integers(len(paths)))]
        try:
            parent = _parent(out, path)
            value = parent[path[-1]]
        except (KeyError, IndexError, TypeError):  # an earlier mutation removed it
            continue
        objects = out.get("objects")
        objects = objects if isinstance(objects, list) and objects else None
        if op <= 3:
            parent[path[-1]] = HOSTILE_NUMBERS[int(rng.integers(len(HOSTILE_NUMBERS)))]
        elif op <= 5 and isinstance(value, float | int) and abs(value) < 1e300:
            scale = float(10.0 ** rng.uniform(-3, 3)) * rng.choice([1, -1])
            parent[path[-1]] = float(value) * scale if not isinstance(value, bool) else value
        elif op == 6 and isinstance(parent, dict):
            del parent[path[-1]]
        elif op == 7 and isinstance(parent, dict):
            parent["unexpected"] = 1.0
        elif op == 8 and objects is not None:
            count = int(rng.choice([1, 5, 520]))
            for k in range(count):
                extra = copy.deepcopy(objects[int(rng.integers(len(objects)))])
                if isinstance(extra, dict) and rng.random() < 0.9:
                    extra["id"] = f"copy{k}"
                objects.append(extra)
        elif op == 9 and objects is not None:
            obj = objects[int(rng.integers(len(objects)))]
            traj = obj.get("predicted_trajectory") if isinstance(obj, dict) else None
            if isinstance(traj, dict) and isinstance(traj.get("points"), list) and traj["points"]:
                traj["points"] = traj["points"] * int(rng.choice([2, 40, 1100]))
    return out


def mutate_bytes(text: str, rng: np.random.Generator) -> bytes:
    """A damaged file: non-UTF-8 bytes, a truncation, deep nesting, a 400-digit integer, a
    flipped byte or an empty file."""
    raw = text.encode()
    op = int(rng.integers(6))
    at = int(rng.integers(max(len(raw), 1)))
    if op == 0:
        return raw[:at] + bytes([int(rng.integers(0x80, 0x100))]) + raw[at:]
    if op == 1:
        return raw[:at]
    if op == 2:
        return b"[" * int(rng.choice([1000, 100_000])) + raw
    if op == 3:
        return raw.replace(b"13.89", b"1" * 400, 1).replace(b"0.0", b"9" * 400, 1)
    if op == 4:
        flipped = bytearray(raw)
        flipped[at] = int(rng.integers(256))
        return bytes(flipped)
    return b""


# --- Config mutations -------------------------------------------------------------------------


def config_keys() -> list[tuple[str, str, type]]:
    """(table, key, type) of every numeric config field."""
    keys = []
    for top in dataclasses.fields(PlannerConfig):
        section = getattr(PlannerConfig(), top.name)
        for f in dataclasses.fields(section):
            value = getattr(section, f.name)
            if isinstance(value, int | float) and not isinstance(value, bool):
                keys.append((top.name, f.name, type(value)))
    return keys


def hostile_config_values(kind: type) -> list[Any]:
    """NaN, infinities, negative, zero, tiny and huge values (TOML can write them all)."""
    if kind is int:
        return [0, -1, -(2**63), 2**63 - 1, 10**9, 1]
    return [math.nan, math.inf, -math.inf, -5.0, -1e-9, 0.0, 1e-9, 1e9, 1e300, -1e300]


def toml_value(value: Any) -> str:
    if isinstance(value, float) and math.isnan(value):
        return "nan"
    if isinstance(value, float) and math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return repr(value)


# --- The invariants of a plan -----------------------------------------------------------------


def _boxes(x: np.ndarray, y: np.ndarray, h: np.ndarray, length: float, width: float) -> Any:
    return shapely.polygons(
        [box_corners(*pose, length, width) for pose in zip(x, y, h, strict=True)]
    )


def plan_violations(
    sc: Scenario, result: PlanResult, config: PlannerConfig, name: str = ""
) -> list[str]:
    """The invariants a plan breaks (module docstring); empty when it keeps them all."""
    tr = result.trajectory
    bad = []
    for field in ("x", "y", "heading", "speed", "accel"):
        if not np.all(np.isfinite(getattr(tr, field))):
            bad.append(f"{field} not finite")
    if bad:
        return bad
    limit = max(float(result.path.speed_limit.max()), sc.ego.speed)
    if np.any(tr.speed < -1e-6) or np.any(tr.speed > limit + 0.3):
        bad.append(f"speed in [{tr.speed.min():.3f}, {tr.speed.max():.3f}], limit {limit:.2f}")
    lim = config.limits
    if result.status is PlanStatus.OK and sc.ego.speed <= float(result.path.speed_limit[0]):
        jerk = np.diff(np.concatenate([[0.0], tr.accel])) / config.horizon.dt
        if np.any(tr.accel < lim.hard_min_accel - 0.05) or np.any(
            tr.accel > lim.hard_max_accel + 0.05
        ):
            bad.append(f"accel in [{tr.accel.min():.3f}, {tr.accel.max():.3f}]")
        if np.any(jerk < lim.hard_min_jerk - 0.2) or np.any(jerk > lim.hard_max_jerk + 0.2):
            bad.append(f"jerk in [{jerk.min():.3f}, {jerk.max():.3f}]")
    objs = sc.objects
    if len(objs):
        ego = _boxes(tr.x, tr.y, tr.heading, sc.ego.length, sc.ego.width)
        pos = objs.positions_at(tr.t)
        heads = objs.headings_at(objs.positions_at(np.concatenate([[0.0], tr.t])))[:, 1:]
        for i, oid in enumerate(objs.ids):
            boxes = _boxes(pos[i, :, 0], pos[i, :, 1], heads[i], objs.length[i], objs.width[i])
            if np.any(shapely.intersects(ego, boxes)) and oid not in result.collisions:
                bad.append(f"{oid} overlaps the plan unreported")
    if name == STOPPED_CAR:
        bad += stop_margin_violations(sc, result, config)
    return bad


def stop_margin_violations(sc: Scenario, result: PlanResult, config: PlannerConfig) -> list[str]:
    """The stopped car ahead (straight south on x = -2) is stopped for: never ignored within
    the perception range (beyond it it is not perceived), and a plan that stops keeps the
    ego's front `stop_margin` (0.5 m tolerance) behind its rear, now and after the hardest
    braking from the last planned speed."""
    decisions = {d.object_id: d.decision for d in result.decisions}
    i = sc.objects.ids.index("o1") if "o1" in sc.objects.ids else None
    if i is None or sc.ego.heading != -math.pi / 2 or abs(sc.objects.x[i] - sc.ego.x) > 0.5:
        return []
    if sc.objects.y[i] >= sc.ego.y or sc.objects.speed[i] > 0.0:
        return []
    perceived = sc.ego.y - sc.objects.y[i] <= config.obstacles.perception_range
    if decisions.get("o1") is Decision.IGNORE and perceived:
        return ["the stopped car ahead is ignored"]
    if decisions.get("o1") is not Decision.STOP or result.status is not PlanStatus.OK:
        return []
    tr = result.trajectory
    rear = sc.objects.y[i] + 0.5 * sc.objects.length[i]
    gap = tr.y - 0.5 * sc.ego.length - rear
    braking = tr.speed[-1] ** 2 / (2.0 * -config.limits.hard_min_accel)
    margin = config.obstacles.stop_margin - 0.5
    if gap.min() < margin or gap[-1] - braking < margin:
        return [f"stop margin: gap {gap.min():.2f} m, {gap[-1] - braking:.2f} m after braking"]
    return []


def one_error_line(err: str) -> bool:
    """Whether stderr is exactly one line `error: ...`."""
    return err.startswith("error: ") and err.count("\n") == 1 and err.endswith("\n")


def tally(outcomes: dict[str, int], key: str) -> None:
    outcomes[key] = outcomes.get(key, 0) + 1


Check = Callable[[], list[str]]
