"""Benchmarks run only with `pytest benchmarks --benchmark`; plain `pytest` skips them.

Each benchmark registers its target; the run ends with one table of measured vs target.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pytest


@dataclass(frozen=True)
class Measured:
    name: str
    value: float
    target: float
    unit: str

    @property
    def ok(self) -> bool:
        return self.value <= self.target


_RESULTS: list[Measured] = []


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--benchmark", action="store_true", default=False, help="run the benchmarks/ suite"
    )


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if config.getoption("--benchmark"):
        return
    skip = pytest.mark.skip(reason="benchmarks run with --benchmark")
    for item in items:
        if "benchmarks" in item.path.parts:
            item.add_marker(skip)


@pytest.fixture(scope="session")
def dataset(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A small town01_t dataset (100 scenarios, seed 3) for the model benchmarks, made once."""
    from counterfactual import GenerateConfig
    from counterfactual.dataset import generate_dataset

    out = tmp_path_factory.mktemp("bench") / "dataset"
    config = GenerateConfig(map="town01_t", scenarios=100, seed=3, scenarios_per_run=25)
    generate_dataset(config, out, workers=2, progress=False)
    return out


@pytest.fixture
def record_target():
    """record_target(name, median_seconds, target_seconds, unit='ms'|'us'|...)."""

    def record(name: str, value: float, target: float, unit: str = "ms") -> None:
        _RESULTS.append(Measured(name, value, target, unit))

    return record


_SCALE = {"%": 100.0, "ms": 1e3, "us": 1e6, "s": 1.0, "min": 1.0 / 60.0}


def pytest_terminal_summary(terminalreporter: Any) -> None:
    if not _RESULTS:
        return
    tr = terminalreporter
    tr.section("measured vs target")
    tr.write_line(f"{'benchmark':52s} {'measured':>12s} {'target':>12s}  ok")
    for m in _RESULTS:
        scale = _SCALE.get(m.unit, 1.0)
        tr.write_line(
            f"{m.name:52s} {m.value * scale:10.3f}{m.unit:>2s} {m.target * scale:10.3f}{m.unit:>2s}"
            f"  {'yes' if m.ok else 'NO'}"
        )
