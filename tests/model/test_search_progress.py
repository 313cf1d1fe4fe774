"""model.train --search: a progress bar with the best validation RMSE so far."""

from __future__ import annotations

import numpy as np
import pytest

from model import LightGBMConfig
from model.data import LabelledData, grouped_split
from model.features import PAPER_FEATURES
from model.train import search_config


def data(n_scenarios: int = 60, seed: int = 0) -> LabelledData:
    rng = np.random.default_rng(seed)
    n = 4 * n_scenarios
    x = rng.uniform(0.0, 50.0, (n, len(PAPER_FEATURES)))
    y = np.clip(3.0 - x[:, 6] / 10.0, 0.0, None)  # obj_initial_distance: nearer, more relevant
    return LabelledData(
        features=x,
        names=PAPER_FEATURES,
        relevance=y,
        scenario_id=np.repeat(np.arange(n_scenarios), 4),
        object_id=np.arange(n).astype(str),
        ego_side=np.zeros(n),
        obj_side=np.zeros(n),
        ego_speed=x[:, 2],
        source="dataset",
        manifest=None,
    )


def test_the_search_shows_its_trials_and_best_score(capsys: pytest.CaptureFixture[str]) -> None:
    rows = data()
    fit, valid = grouped_split(rows.scenario_id, 0.2, 0)
    cfg = LightGBMConfig(max_rounds=30)
    _, history = search_config(rows, fit, valid, cfg, trials=3, seed=0, progress=True)
    err = capsys.readouterr().err
    best = min(t["valid_rmse"] for t in history)
    assert "search" in err and "3/3" in err
    assert f"best valid RMSE {best:.4f} m" in err
    # Off: nothing on stderr, the same trials.
    _, again = search_config(rows, fit, valid, cfg, trials=3, seed=0, progress=False)
    assert capsys.readouterr().err == ""
    assert [t["valid_rmse"] for t in again] == [t["valid_rmse"] for t in history]
