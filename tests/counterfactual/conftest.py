"""Shared fixtures: a small causal dataset generated once per test session."""

from __future__ import annotations

from pathlib import Path

import pytest
from cf_support import SMALL

from counterfactual.config import GenerateConfig
from counterfactual.dataset import generate_dataset


@pytest.fixture(scope="session")
def small_config() -> GenerateConfig:
    """The configuration of the small dataset."""
    return GenerateConfig(**SMALL)  # type: ignore[arg-type]


@pytest.fixture(scope="session")
def small_dataset(tmp_path_factory: pytest.TempPathFactory, small_config: GenerateConfig) -> Path:
    """The small dataset, generated in this process with one worker (the reference run)."""
    out = tmp_path_factory.mktemp("dataset") / "small"
    generate_dataset(small_config, out, workers=1, progress=False)
    return out
