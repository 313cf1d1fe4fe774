"""The closed loop's model filters with a real trained model (the extended model of
conftest.py) on the built-in map: real SUMO, planner and LightGBM."""

from __future__ import annotations

import math
from pathlib import Path

from counterfactual.closed_loop import TIMING_COLUMNS, ClosedLoopConfig, run_episode
from counterfactual.filters import FilterContext, parse_filter, select
from counterfactual.open_loop import evaluate, write_results
from model import RelevanceModel

SHORT = ClosedLoopConfig(map="town01_t", seed=5, time_limit=5.0)
_PLANNED = {"planned_mean", "planned_total", "planned_per_plan"}


def _differ(a: dict, b: dict) -> set[str]:
    skip = {*TIMING_COLUMNS, "filter"}
    return {
        k
        for k in a
        if k not in skip
        and a[k] != b[k]
        and not (isinstance(a[k], float) and math.isnan(a[k]) and math.isnan(b[k]))
    }


def test_model_filters_that_keep_everything_reproduce_all_and_tau_drops(
    extended_model: Path,
) -> None:
    context = FilterContext(model=RelevanceModel.load(extended_model))
    full = run_episode(SHORT, parse_filter("all"), 0, context)
    assert full["outcome"] != "failed", full["error"]
    for keep_all in ("model:-1", "topk:100000"):
        row = run_episode(SHORT, parse_filter(keep_all), 0, context)
        assert _differ(full, row) == set(), keep_all
    tau = run_episode(SHORT, parse_filter("model:0.1"), 0, context)
    top = run_episode(SHORT, parse_filter("topk:2"), 0, context)
    assert tau["outcome"] != "failed" and top["outcome"] != "failed"
    assert tau["planned_total"] < tau["perceived_total"]
    assert max(top["planned_per_plan"]) <= 2
    assert tau["filter_time_mean_s"] > 0.0


def test_open_loop_keep_everything_is_identical_and_oracle_reads_the_labels(
    causal_dataset: Path, extended_model: Path, tmp_path: Path
) -> None:
    context = FilterContext(model=RelevanceModel.load(extended_model))
    filters = [parse_filter(f) for f in ("distance:100000", "oracle:0.1", "topk:1", "model:0.1")]
    df = evaluate(causal_dataset, filters, context, scenarios=6)
    assert len(df) == 6 * len(filters)
    keep = df[df["filter"] == "distance:100000"]
    assert (keep["ade_m"] == 0.0).all() and (keep["kept"] == keep["objects"]).all()
    assert (keep["conflicts_with_dropped"] == 0).all()
    assert (df[df["filter"] == "topk:1"]["kept"] <= 1).all()
    summary = write_results(df, tmp_path)
    assert (tmp_path / "open_loop.md").read_text().count("| oracle:0.1 |") == 1
    assert list(summary["filter"]) == [f.name for f in filters]
    # The oracle keeps exactly the objects whose dataset label exceeds 0.1 m.
    from counterfactual.dataset import scenarios_from_table
    from counterfactual.shards import read_dataset

    table = read_dataset(causal_dataset)
    sid, scenario = next(iter(scenarios_from_table(table)))
    labels = table.column("relevance").to_numpy()[: len(scenario.objects)]
    oracle = df[(df["filter"] == "oracle:0.1") & (df["scenario_id"] == sid)]
    assert int(oracle["kept"].iloc[0]) == int((labels > 0.1).sum())
    # The online oracle (exact labels recomputed) agrees with the dataset's.
    online = select(parse_filter("oracle:0.1"), scenario, FilterContext())
    assert online.keep.size == int((labels > 0.1).sum())
