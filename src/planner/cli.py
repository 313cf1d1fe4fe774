"""Shared command-line helpers: invalid input is one line on stderr and exit code 2."""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
from pathlib import Path
from typing import NoReturn

from planner.config import ConfigError, PlannerConfig
from planner.scenario import Scenario, ScenarioError

EXIT_INVALID_INPUT = 2


class DefaultsHelpFormatter(
    argparse.RawDescriptionHelpFormatter, argparse.ArgumentDefaultsHelpFormatter
):
    """--help that shows each option's default, except for required options and options
    without one (default None, or a flag that is off); descriptions keep their lines."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = action.help or ""
        if action.required or action.default is None or action.default is False:
            return text
        if "(default" in text:
            return text
        return super()._get_help_string(action)


def fail(message: str, code: int = EXIT_INVALID_INPUT) -> NoReturn:
    """Prints `error: message` on stderr and exits."""
    sys.stderr.write(f"error: {message}\n")
    raise SystemExit(code)


class ArgumentParser(argparse.ArgumentParser):
    """argparse's parser whose usage errors are one line on stderr and exit code 2, as every
    other invalid input (argparse's own prints the usage first)."""

    def error(self, message: str) -> NoReturn:
        fail(" ".join(f"{self.prog}: {message}".split()))


def print_json(value: object) -> int:
    """Writes `value` as one JSON line to stdout; returns the exit code: 0, or 1 when the reader
    closed the pipe first (`... | head`), quietly, as a shell's own tools do."""
    try:
        json.dump(value, sys.stdout)
        sys.stdout.write("\n")
        sys.stdout.flush()
    except BrokenPipeError:
        # Python would report the pipe again when it flushes stdout at exit.
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 1
    return 0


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


def output_path_problem(path: str, suffixes: frozenset[str] | None = None) -> str | None:
    """Why a file cannot be written at `path` (None when it can): it is a directory, its folder
    does not exist or is not writable, it exists and is not writable, or its suffix is not one
    of `suffixes` (lower case, with the dot; None accepts any)."""
    target = Path(path)
    folder = target.parent
    if path == "" or target.is_dir():
        return f"{path!r} is a directory"
    if not folder.is_dir():
        return f"folder {str(folder)!r} does not exist"
    try:  # a real probe: permission bits do not tell for root or a read-only file system
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as e:
        return f"in folder {str(folder)!r}: {e.strerror}"
    if target.exists() and not target.is_file():
        return f"{path!r} exists and is not a regular file"
    if suffixes is not None and target.suffix.lower() not in suffixes:
        return f"{path!r} must end in one of {', '.join(sorted(suffixes))}"
    return None


def check_output_path(path: str, option: str, suffixes: frozenset[str] | None = None) -> None:
    """Fails with exit code 2 unless a file can be written at `path` (output_path_problem);
    called before any work starts."""
    problem = output_path_problem(path, suffixes)
    if problem is not None:
        fail(f"{option}: cannot write {problem}")
