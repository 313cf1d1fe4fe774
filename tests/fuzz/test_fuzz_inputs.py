"""Fuzzing the planner's inputs: seeded mutations of the example scenes through the API and both
command lines, and every config key with hostile values (the contract: fuzz_support)."""

from __future__ import annotations

import json
import subprocess
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import pytest
from fuzz_support import (
    STOPPED_CAR,
    config_keys,
    examples,
    fuzz_cases,
    hostile_config_values,
    mutate,
    mutate_bytes,
    one_error_line,
    plan_violations,
    tally,
    toml_value,
)

from counterfactual.relevance import main as relevance_main
from planner import PlannerConfig, Scenario, plan
from planner import validation as bounds
from planner.config import ConfigError
from planner.plan import main as plan_main
from planner.scenario import ScenarioError

SEED = 2026


def test_api_mutants_are_rejected_or_planned_within_the_invariants() -> None:
    """Scenario.from_dict on mutated examples: ScenarioError (one line) or a plan that keeps the
    invariants; no other exception and no warning."""
    rng = np.random.default_rng(SEED)
    docs = examples()
    names = sorted(docs)
    config = PlannerConfig()
    failures: list[str] = []
    outcomes: dict[str, int] = {}
    for case in range(fuzz_cases(300)):
        name = names[case % len(names)]
        doc = mutate(docs[name], rng)
        start = time.perf_counter()
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            try:
                sc = Scenario.from_dict(doc)
                result = plan(sc, config)
            except ScenarioError as e:
                tally(outcomes, "rejected")
                if "\n" in str(e):
                    failures.append(f"{case} {name}: a message of several lines: {e}")
                continue
            except Exception as e:
                failures.append(f"{case} {name}: {type(e).__name__}: {e}")
                continue
        tally(outcomes, f"planned {result.status.value}")
        if time.perf_counter() - start > 2.0:
            print(
                f"slow: {case} {name} {len(sc.objects)} objects {time.perf_counter() - start:.1f} s"
            )
        failures += [f"{case} {name}: {v}" for v in plan_violations(sc, result, config, name)]
    print("API mutants:", sum(outcomes.values()), outcomes)
    assert not failures, "\n".join(failures[:20])
    assert outcomes.get("rejected", 0) > 0 and outcomes.get("planned ok", 0) > 0


def _cli_case(
    tmp_path: Path, case: int, rng: np.random.Generator, docs: dict
) -> tuple[str, list[str]]:
    """A mutated command line: a damaged scene (as a document or as bytes), a hostile config
    or a bad --plot path, for planner.plan (4 in 5) or counterfactual.relevance."""
    names = sorted(docs)
    name = names[case % len(names)]
    scene = tmp_path / f"scene{case}.json"
    op = int(rng.integers(10))
    if op <= 4:
        scene.write_text(json.dumps(mutate(docs[name], rng)))
    elif op <= 6:
        scene.write_bytes(mutate_bytes(json.dumps(docs[name]), rng))
    else:
        scene.write_text(json.dumps(docs[name]))
    argv = [str(scene)]
    if op == 7:
        table, key, kind = config_keys()[int(rng.integers(len(config_keys())))]
        values = hostile_config_values(kind)
        toml = tmp_path / f"c{case}.toml"
        toml.write_text(
            f"[{table}]\n{key} = {toml_value(values[int(rng.integers(len(values)))])}\n"
        )
        argv += ["--config", str(toml)]
    relevance = rng.random() < 0.2
    if op == 8 and not relevance:
        plot = rng.choice([str(tmp_path), str(tmp_path / "no" / "p.png"), str(tmp_path / "p.xyz")])
        argv += ["--plot", str(plot)]
    if op == 9:
        argv += [str(rng.choice(["--nonsense", "--mode=sideways", "--config"]))]
    return ("relevance" if relevance else "plan"), argv


def test_cli_mutants_exit_0_with_json_or_2_with_one_line(
    tmp_path: Path, capfd: pytest.CaptureFixture[str]
) -> None:
    """Both command lines in-process (stdout and stderr captured at the file descriptors, so
    C-level prints count): exit 0, JSON on stdout and nothing on stderr, or exit 2, nothing on
    stdout and one line on stderr."""
    rng = np.random.default_rng(SEED + 1)
    docs = examples()
    failures: list[str] = []
    outcomes: dict[str, int] = {}
    for case in range(fuzz_cases(100)):
        cli, argv = _cli_case(tmp_path, case, rng, docs)
        main = relevance_main if cli == "relevance" else plan_main
        try:
            code = main(argv)
        except SystemExit as e:
            code = e.code  # type: ignore[assignment]
        except Exception as e:
            code = f"{type(e).__name__}: {e}"  # type: ignore[assignment]
        out, err = capfd.readouterr()
        tally(outcomes, f"{cli} exit {code if code in (0, 2) else 'other'}")
        if code == 0:
            ok = err == "" and isinstance(json.loads(out), dict)
        else:
            ok = code == 2 and out == "" and one_error_line(err)
        if not ok:
            failures.append(f"{case} {cli} {argv[1:]}: exit {code}, stderr {err[-300:]!r}")
    print("CLI mutants (in-process):", sum(outcomes.values()), outcomes)
    assert not failures, "\n".join(failures[:20])


def test_cli_mutants_as_real_processes(tmp_path: Path) -> None:
    """A few of the same in real interpreters: no traceback, no signal, one line."""
    rng = np.random.default_rng(SEED + 2)
    docs = examples()
    failures: list[str] = []
    outcomes: dict[str, int] = {}
    for case in range(fuzz_cases(3)):
        cli, argv = _cli_case(tmp_path, case, rng, docs)
        module = "counterfactual.relevance" if cli == "relevance" else "planner.plan"
        proc = subprocess.run(
            [sys.executable, "-m", module, *argv],
            capture_output=True,
            text=True,
            check=False,
            timeout=120,
        )
        tally(outcomes, f"{cli} exit {proc.returncode}")
        if proc.returncode == 0:
            ok = proc.stderr == "" and isinstance(json.loads(proc.stdout), dict)
        else:
            ok = proc.returncode == 2 and proc.stdout == "" and one_error_line(proc.stderr)
        if not ok:
            failures.append(f"{case} {module} {argv[1:]}: exit {proc.returncode}, {proc.stderr!r}")
    print("CLI mutants (processes):", sum(outcomes.values()), outcomes)
    assert not failures, "\n".join(failures[:20])


def _bound_tables() -> dict[str, dict[str, bounds.Bound]]:
    return {
        "horizon": bounds.HORIZON_BOUNDS,
        "limits": bounds.LIMITS_BOUNDS,
        "cost": bounds.COST_BOUNDS,
        "obstacles": bounds.OBSTACLE_BOUNDS,
        "nudge": bounds.NUDGE_BOUNDS,
        "solver": bounds.SOLVER_BOUNDS,
        "numerics": bounds.NUMERICS_BOUNDS,
    }


def _config_cases() -> list[tuple[str, str, object]]:
    """Every numeric config key with each hostile value and both ends of its bound."""
    cases = []
    tables = _bound_tables()
    for table, key, kind in config_keys():
        values = list(hostile_config_values(kind))
        bound = tables[table][key]
        values += [int(bound.low), int(bound.high)] if kind is int else [bound.low, bound.high]
        cases += [(table, key, v) for v in values]
    return cases


@pytest.mark.parametrize("table", ["horizon", "limits", "cost", "obstacles", "nudge", "solver"])
def test_every_config_key_with_hostile_values_is_refused_or_keeps_the_invariants(
    tmp_path: Path, table: str
) -> None:
    """Each key alone at NaN, +-inf, negative, zero, tiny, huge and both ends of its bound: a
    ConfigError of one line naming the key, or plans of the stopped car (stop margin kept) and
    two more examples within the invariants."""
    docs = examples()
    scenes = {
        n: Scenario.from_dict(docs[n]) for n in (STOPPED_CAR, "parked_car_nudge", "free_road")
    }
    failures: list[str] = []
    outcomes: dict[str, int] = {}
    for _, key, value in [c for c in _config_cases() if c[0] == table]:
        path = tmp_path / f"{key}.toml"
        path.write_text(f"[{table}]\n{key} = {toml_value(value)}\n")
        try:
            config = PlannerConfig.from_toml(path)
        except ConfigError as e:
            tally(outcomes, "rejected")
            if (f"{table}.{key}" not in str(e) and table not in str(e)) or "\n" in str(e):
                failures.append(f"{table}.{key} = {value}: message {e}")
            continue
        tally(outcomes, "accepted")
        for name, sc in scenes.items():
            with warnings.catch_warnings():
                warnings.simplefilter("error")
                try:
                    result = plan(sc, config)
                except Exception as e:
                    failures.append(f"{table}.{key} = {value} {name}: {type(e).__name__}: {e}")
                    continue
            violations = plan_violations(sc, result, config, name)
            failures += [f"{table}.{key} = {value} {name}: {v}" for v in violations]
    print(f"config [{table}]:", outcomes)
    assert not failures, "\n".join(failures[:20])


def _random_config(rng: np.random.Generator) -> dict[str, dict[str, object]]:
    """Two to five keys at random values within their bounds (log-uniform where the range
    spans decades)."""
    tables = _bound_tables()
    keys = config_keys()
    data: dict[str, dict[str, object]] = {}
    for k in rng.choice(len(keys), size=int(rng.integers(2, 6)), replace=False):
        table, key, kind = keys[int(k)]
        bound = tables[table][key]
        low, high = bound.low, bound.high
        if low > 0 and high / low > 100:
            value = float(np.exp(rng.uniform(np.log(low), np.log(high))))
        elif high < 0 and low / high > 100:
            value = -float(np.exp(rng.uniform(np.log(-high), np.log(-low))))
        else:
            value = float(rng.uniform(low, high))
        data.setdefault(table, {})[key] = round(value) if kind is int else value
    return data


def test_random_configs_within_the_bounds_are_refused_or_keep_the_invariants() -> None:
    """Several keys at once anywhere within their bounds: the relations may refuse them (a
    ConfigError of one line), else the stopped car and two more examples plan within the
    invariants."""
    rng = np.random.default_rng(SEED + 3)
    docs = examples()
    scenes = {
        n: Scenario.from_dict(docs[n]) for n in (STOPPED_CAR, "parked_car_nudge", "free_road")
    }
    failures: list[str] = []
    outcomes: dict[str, int] = {}
    for case in range(fuzz_cases(40)):
        data = _random_config(rng)
        try:
            config = PlannerConfig.from_dict(data)
        except ConfigError as e:
            tally(outcomes, "rejected")
            if "\n" in str(e):
                failures.append(f"{case} {data}: message {e}")
            continue
        tally(outcomes, "accepted")
        for name, sc in scenes.items():
            with warnings.catch_warnings():
                warnings.simplefilter("error")
                try:
                    result = plan(sc, config)
                except Exception as e:
                    failures.append(f"{case} {data} {name}: {type(e).__name__}: {e}")
                    continue
            failures += [
                f"{case} {data} {name}: {v}" for v in plan_violations(sc, result, config, name)
            ]
    print("random configs:", sum(outcomes.values()), outcomes)
    assert not failures, "\n".join(failures[:20])
    assert outcomes.get("accepted", 0) > 0
