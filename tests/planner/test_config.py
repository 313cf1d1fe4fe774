"""Planner config: defaults with sources, TOML overrides, unknown keys rejected."""

from __future__ import annotations

import dataclasses
import pickle
from pathlib import Path

import pytest

from planner.config import ConfigError, LimitsConfig, PlannerConfig


def test_defaults_are_autowares_normal_and_hard_limits() -> None:
    limits = PlannerConfig().limits
    assert (limits.min_accel, limits.max_accel) == (-1.0, 1.0)
    assert (limits.min_jerk, limits.max_jerk) == (-1.0, 1.0)
    assert (limits.hard_min_accel, limits.hard_max_accel) == (-2.5, 1.0)
    assert (limits.hard_min_jerk, limits.hard_max_jerk) == (-1.5, 1.5)
    assert limits.max_lateral_accel == 1.0 and limits.min_curve_speed == 2.0
    horizon = PlannerConfig().horizon
    assert horizon.steps == 50 and horizon.dt == 0.1 and horizon.duration == pytest.approx(5.0)


def test_toml_overrides_a_subset(tmp_path: Path) -> None:
    path = tmp_path / "p.toml"
    path.write_text('[cost]\njerk_weight = 0\n\n[solver]\nname = "clarabel"\n')
    config = PlannerConfig.from_toml(path)
    assert config.cost.jerk_weight == 0.0
    assert config.cost.speed_weight == PlannerConfig().cost.speed_weight
    assert config.solver.name == "clarabel"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("[limits]\nmax_acel = 1.0\n", "limits.max_acel"),
        ("[nonsense]\nx = 1\n", "nonsense"),
        ("[limits]\nmin_accel = 'hard'\n", "limits.min_accel"),
        ("[limits]\nmin_accel = 1.0\n", "limits"),
        ("[horizon]\nsteps = 1.5\n", "horizon.steps"),
        ("limits = 3\n", "limits"),
        ("[limits\n", "not valid TOML"),
    ],
)
def test_bad_toml_is_rejected_with_the_key_named(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "p.toml"
    path.write_text(text)
    with pytest.raises(ConfigError, match=message):
        PlannerConfig.from_toml(path)


def test_the_defaults_print_as_toml_that_reads_back(tmp_path: Path) -> None:
    path = tmp_path / "defaults.toml"
    path.write_text(PlannerConfig().to_toml())
    assert PlannerConfig.from_toml(path) == PlannerConfig()
    changed = PlannerConfig.from_toml(path).solver
    assert changed.name == "osqp"


def test_a_config_is_hashed_once_as_a_dataclass_and_pickled_without_its_hash() -> None:
    """Configs key the planner's caches: equal configs hash equal, by the dataclass's own rule
    (the fields' tuple), the hash kept after the first; a pickled config (sent to a worker
    process, where str hashes differ) carries no hash and computes its own."""
    config = PlannerConfig()
    expected = hash(tuple(getattr(config, f.name) for f in dataclasses.fields(config)))
    assert hash(config) == expected and hash(config) == hash(PlannerConfig())
    again = pickle.loads(pickle.dumps(config))
    assert "_hash" not in again.__dict__ and again == config and hash(again) == expected
    other = dataclasses.replace(config, limits=LimitsConfig(max_accel=0.9))
    assert other != config and hash(other) != hash(config)
    assert {config: 1}[PlannerConfig()] == 1
