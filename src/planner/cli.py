"""Shared command-line helpers: invalid input is one line on stderr and exit code 2."""

from __future__ import annotations

import sys
from typing import NoReturn

from planner.config import ConfigError, PlannerConfig
from planner.scenario import Scenario, ScenarioError

EXIT_INVALID_INPUT = 2


def fail(message: str, code: int = EXIT_INVALID_INPUT) -> NoReturn:
    """Prints `error: message` on stderr and exits."""
    sys.stderr.write(f"error: {message}\n")
    raise SystemExit(code)


def load_scenario(path: str) -> Scenario:
    """Reads and validates a scenario, or fails with exit code 2."""
    try:
        return Scenario.load(path)
    except ScenarioError as e:
        fail(f"{path}: {e}")


def load_config(path: str | None) -> PlannerConfig:
    """Reads a planner TOML (defaults when None), or fails with exit code 2."""
    if path is None:
        return PlannerConfig()
    try:
        return PlannerConfig.from_toml(path)
    except ConfigError as e:
        fail(str(e))
