"""`make reproduce`: the paper's experiment at its size, side by side with the paper's numbers.

    python -m model.reproduce [--out artifacts/reproduce] [--scenarios 10000] [--seed 0]
        [--workers K] [--map town01] [--junction 278] [--reference CSV]
        [--generalisation-scenarios 200]

1. generates (or resumes) the causal dataset: SUMO traffic at 50-400 veh/km^2, the
   counterfactual labels of every object (OUT/dataset; a killed run loses no finished shard);
2. trains the paper's (12) and our extended (59) features on the same grouped split and
   evaluates both on the held-out scenarios: RMSE, R^2, F1 (OUT/models, OUT/predictions);
3. latency on a sample of held-out scenes: the model per object (single, batched, and with
   its features from the scene) against online counterfactual analysis (a planner call per
   object) on the same objects; heatmap time per grid;
4. figures (OUT/figures): the paper's Fig. 3 and 4 (the ego's plan with and without one car),
   Fig. 5 and 6 (heatmaps), predicted against labelled relevance, error by distance;
5. our labels beside the authors' released sample (counterfactual.compare) and the sample's
   rows relabelled at the paper's junction (counterfactual.compare --relabel), skipped with a
   note when the CSV is absent (default ../shared/reference/ beside the repository);
6. with egos at one junction, the trained models scored at the map's other T-junctions
   (model.generalisation: --generalisation-scenarios each, OUT/generalisation/; at Town01 the
   11 T's besides 278);
7. OUT/report.md (a table "quantity | paper | this run", the comparison, the figures, the
   settings and the wall time per step) and OUT/report.json with the same numbers.

The default map is CARLA's Town01 (`maps/town01`) with every ego at junction 278, the paper's T
(README, "Maps"); `--map town01_t` runs the built-in map (egos at its one junction),
`--junction ID` samples every ego at another junction. Fig. 3-6 are placed at the run's
junction (model.paper_scenes; on the built-in map the example scenes and PAPER_FIGURES).
Re-running with the same arguments resumes the dataset (generated anew when another version of
the planner or labeller made it) and redoes the rest. Invalid arguments: one line `error: ...` on
stderr, exit code 2.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import os
import platform
import subprocess
import sys
import time
from collections import Counter
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa

from counterfactual.compare import RELEVANT, comparison_columns, markdown, markdown_table
from model.config import FeatureSet, LightGBMConfig
from model.paper_scenes import (
    PAIR_FIGURES,
    PAPER_JUNCTION,
    PAPER_MAP,
    SceneError,
    default_junction,
    pair_scenes,
)
from model.pipeline import (
    Evaluated,
    draw_heatmaps,
    generate_step,
    step,
    train_and_evaluate,
)

REPO_ROOT = Path(__file__).resolve().parents[2]
DEFAULT_MAP = PAPER_MAP
DEFAULT_REFERENCE = REPO_ROOT.parent / "shared" / "reference" / "authors-causal-dataset-sample.csv"
BUDGET_S = 30 * 60.0  # [s] the whole run's target on these 2-core machines (issue #6)
LATENCY_SCENES = 100  # held-out scenes timed per object (online analysis ~0.4 ms per object)
# Scenarios at each of the map's other T-junctions the trained models are scored at
# (model.generalisation; 0: none).
GENERALISATION_SCENARIOS = 200
SINGLE_CALLS = 300  # single-object predictions timed
HEATMAP_POSES = 10  # new ego poses per figure ego state timed
LOW_DENSITY = (50.0, 100.0)  # [veh/km^2] the extra column of the comparison with the authors
NEAR_M = 40.0  # [m] objects this close to the junction centre: nearer the authors' selection

# The paper's numbers (Self-Supervised Relevance Modelling in Autonomous Driving via
# Counterfactual Analysis) and of the authors' released data (../shared/reference/README.md).
PAPER: dict[str, Any] = {
    "map": "CARLA Town01, one T-junction (centre (336.7, 197.0))",
    "scenarios": 10_000,
    "objects": 30_400,
    "objects_per_scenario": 3.0,
    "density_veh_per_km2": (50.0, 400.0),
    "ade_range_m": (0.0, 10.4),
    "share_relevant_sample": 0.111,
    "rmse_m": 0.5,
    "r2": 0.79,
    "ms_per_object": 0.9,
    "heatmap_hz": 1.0,
}


def git_commit() -> dict[str, Any]:
    """{"commit": HEAD or "unknown", "dirty": uncommitted changes to tracked files,
    "changed": their paths}."""
    try:
        head = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=REPO_ROOT, capture_output=True, text=True, check=True
        ).stdout.strip()
        status = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=REPO_ROOT,
            capture_output=True,
            text=True,
            check=True,
        ).stdout
    except (OSError, subprocess.CalledProcessError):
        return {"commit": "unknown", "dirty": None, "changed": []}
    changed = sorted(line[3:] for line in status.splitlines() if line.strip())
    return {"commit": head, "dirty": bool(changed), "changed": changed}


def dataset_summary(table: pa.Table, manifest: dict[str, Any]) -> dict[str, Any]:
    """Size, densities and the label distribution of the dataset's rows."""
    relevance = np.asarray(table.column("relevance").to_numpy(), dtype=float)
    finite = relevance[np.isfinite(relevance)]
    counts = manifest["counts"]
    drawn = manifest["density_veh_per_km2"]
    config = manifest["config"]
    return {
        "scenarios": counts["scenarios"],
        "labelled": counts["labelled"],
        "failed": counts["failed"],
        "failed_by_stage": counts["failed_by_stage"],
        "failure_reasons": dict(
            Counter(f"{f['stage']}: {f['error']}" for f in manifest["failures"]).most_common(3)
        ),
        "objects": counts["rows"],
        "objects_per_scenario": counts["objects_per_labelled_scenario"],
        "with_fallback": counts["with_fallback"],
        "density_range_veh_per_km2": list(config["traffic"]["density_range"]),
        "density_drawn_veh_per_km2": [drawn["min"], drawn["max"]],
        "ade_range_m": [float(finite.min()), float(finite.max())],
        "share_zero": float(np.mean(finite == 0.0)),
        "share_relevant": float(np.mean(finite > RELEVANT)),
        "share_above_1m": float(np.mean(finite > 1.0)),
        "units_run": manifest["last_invocation"]["units_run"],
        "units_resumed": manifest["last_invocation"]["units_resumed"],
        "generate_wall_s": manifest["last_invocation"]["wall_s"],
    }


def model_summary(result: Evaluated) -> dict[str, Any]:
    """Test metrics of one feature set, with the F1 of objects relevant above 0.1 m and the
    metrics of the objects within NEAR_M of the junction centre."""
    from model.metrics import f1_relevant, regression_metrics

    truth, predicted = result.test.relevance, result.predicted
    distance = result.test.features[:, result.test.names.index("obj_initial_distance")]
    near = distance < NEAR_M
    return {
        "features": len(result.model.feature_names),
        "rmse_m": result.metrics["rmse"],
        "r2": result.metrics["r2"],
        "mae_m": result.metrics["mae"],
        "f1_relevant_0_1m": f1_relevant(truth, predicted, RELEVANT, RELEVANT),
        "f1_relevant_ade_gt_0": result.metrics["f1_relevant"],
        "test_objects": result.metrics["n"],
        "test_scenarios": len(result.test_scenarios),
        "near": regression_metrics(truth[near], predicted[near]),
        "test_ade_range_m": [float(truth.min()), float(truth.max())],
        "predicted_range_m": [float(predicted.min()), float(predicted.max())],
        "ap_relevant": result.metrics["ap_relevant"],
        "recall_at_1": result.metrics["recall_at_1"],
        "recall_at_3": result.metrics["recall_at_3"],
        "num_trees": result.num_trees,
        "compiled": result.model.compiled,
        "train_s": result.train_s,
        "compile_s": result.compile_s,
        "by_ego_side": result.metrics.get("by_ego_side"),
        "by_ego_speed": result.metrics.get("by_ego_speed"),
    }


def _median_time(fn: Any, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def measure_latency(
    table: pa.Table, models: dict[FeatureSet, Evaluated], scenes: int = LATENCY_SCENES
) -> dict[str, Any]:
    """Per-object time of the models against online counterfactual analysis, on the objects
    of the first `scenes` held-out scenes (by scenario id).

    Online analysis is counterfactual.label in add mode without pruning: one empty-scene plan
    per scene and one planner call per object (the paper's offline labeller run online). The
    dataset's labeller prunes (it plans only the objects the planner reacts to); its time is
    given too. Each model is timed three ways: model.predict(scene) (its features from the
    scene, the extended set's free plan included, and the prediction), predict_features of
    one object, and of all the sample's objects in one batch.
    """
    import pyarrow.compute as pc

    from counterfactual import LabelConfig, Mode, label
    from counterfactual.dataset import scenarios_from_table

    reference = models[FeatureSet.EXTENDED]
    ids = np.sort(reference.test_scenarios)[:scenes]
    sample = table.filter(pc.is_in(table.column("scenario_id"), value_set=pa.array(ids)))
    scenarios = [s for _, s in scenarios_from_table(sample)]
    objects = sum(len(s.objects) for s in scenarios)
    stored = np.asarray(sample.column("relevance").to_numpy(), dtype=float)
    out: dict[str, Any] = {"scenes": len(scenarios), "objects": objects}

    online_cfg, pruned_cfg = LabelConfig(prune=False), LabelConfig()
    values, online_s, plans = [], 0.0, 0
    for scene in scenarios:
        t0 = time.perf_counter()
        labels = label(scene, modes=(Mode.ADD,), config=online_cfg)
        online_s += time.perf_counter() - t0
        values.append(labels.add)
        plans += labels.plans
    t0 = time.perf_counter()
    for scene in scenarios:
        label(scene, modes=(Mode.ADD,), config=pruned_cfg)
    pruned_s = time.perf_counter() - t0
    online = np.concatenate(values) if values else np.zeros(0)
    out["online"] = {
        "ms_per_object": 1e3 * online_s / objects,
        "planner_calls": plans,
        "max_abs_diff_to_dataset_m": float(np.max(np.abs(online - stored), initial=0.0)),
    }
    out["online_pruned_ms_per_object"] = 1e3 * pruned_s / objects

    for kind, result in models.items():
        model = result.model
        rows = np.isin(result.test.scenario_id, ids)
        x = np.ascontiguousarray(result.test.features[rows])

        def scenes_predicted(m: Any = model) -> None:
            m.ego_cache.clear()  # each scene's first call: its route and plan are computed
            for scene in scenarios:
                m.predict(scene)

        single = []
        for i in range(min(SINGLE_CALLS, len(x))):
            one = x[i : i + 1]
            t0 = time.perf_counter()
            model.predict_features(one)
            single.append(time.perf_counter() - t0)
        batch_s = _median_time(lambda m=model, x=x: m.predict_features(x), 5)
        scene_s = _median_time(scenes_predicted, 3)
        out[kind.value] = {
            "compiled": model.compiled,
            "predict_scene_ms_per_object": 1e3 * scene_s / objects,
            "single_ms": 1e3 * float(np.median(single)),
            "batch_ms_per_object": 1e3 * batch_s / len(x),
            "batch_size": len(x),
            "speed_up_vs_online": online_s / scene_s,
        }
    return out


def measure_heatmaps(result: Evaluated, map_name: str, junction: str | None) -> dict[str, Any]:
    """Time per heatmap grid with a fresh builder: the first (cold: the map window's cells and
    hypothetical objects), a new ego pose each time (the per-cycle case: each ego state of the
    paper's Fig. 5 and 6 moved forward 1.4 m at a time), the same pose again (warm)."""
    from model.heatmap import HeatmapBuilder
    from model.paper_scenes import figure_egos

    egos = figure_egos(map_name, junction)
    builder = HeatmapBuilder(result.model)
    first = next(iter(egos.values()))
    t0 = time.perf_counter()
    grid = builder.grid(map_name, first, junction)
    cold_s = time.perf_counter() - t0
    new_pose, warm = [], []
    for ego in egos.values():
        for k in range(1, HEATMAP_POSES + 1):
            d = 1.4 * k
            moved = dataclasses.replace(
                ego, x=ego.x + d * math.cos(ego.heading), y=ego.y + d * math.sin(ego.heading)
            )
            t0 = time.perf_counter()
            builder.grid(map_name, moved, junction)
            new_pose.append(time.perf_counter() - t0)
        warm.append(_median_time(lambda e=moved: builder.grid(map_name, e, junction), 3))
    per_grid = float(np.median(new_pose))
    return {
        "cells": int(np.isfinite(grid.relevance).sum()),
        "hypotheticals": grid.hypotheticals,
        "cold_ms": 1e3 * cold_s,
        "new_pose_ms": 1e3 * per_grid,
        "warm_ms": 1e3 * float(np.median(warm)),
        "hz": 1.0 / per_grid,
        "grids_timed": len(new_pose),
    }


def draw_figures(
    out: Path, models: dict[FeatureSet, Evaluated], map_name: str, junction: str | None
) -> dict[str, Any]:
    """OUT/figures: Fig. 3 and 4 (planner), Fig. 5 and 6 (heatmaps, extended model), at the
    run's junction (model.paper_scenes), predicted against labelled relevance and RMSE by
    distance (both models)."""
    from model.figures import (
        error_by_distance,
        plot_counterfactual_pair,
        plot_error_by_distance,
        plot_predicted_vs_label,
    )

    folder = out / "figures"
    folder.mkdir(parents=True, exist_ok=True)
    report: dict[str, Any] = {"files": {}}
    try:
        scenes = pair_scenes(map_name, junction)
    except SceneError as e:  # no T to place the figures at
        print(f"Fig. 3-6 skipped: {e}")
        scenes = {}
    for name, scenario in scenes.items():
        title = PAIR_FIGURES[name][0]
        report[name] = plot_counterfactual_pair(scenario, folder / f"{name}.png", title)
        report["files"][name] = f"figures/{name}.png"
        print(f"{name:34s} ADE {report[name]['ade_m']:5.2f} m  {report[name]['decisions']}")
    heatmaps = (
        draw_heatmaps(models[FeatureSet.EXTENDED].model, folder, map_name, junction)
        if scenes
        else None
    )
    report["heatmaps"] = heatmaps
    report["files"] |= {name: f"figures/{name}.png" for name in heatmaps or {}}
    truth = models[FeatureSet.EXTENDED].test.relevance
    predicted = {kind.value: r.predicted for kind, r in models.items()}
    for r in models.values():
        if not np.array_equal(r.test.relevance, truth):
            raise ValueError("the feature sets' test rows differ")
    plot_predicted_vs_label(truth, predicted, folder / "predicted_vs_label.png")
    test = models[FeatureSet.EXTENDED].test
    distance = test.features[:, test.names.index("obj_initial_distance")]
    rows = error_by_distance(truth, predicted, distance)
    plot_error_by_distance(rows, list(predicted), folder / "error_by_distance.png")
    report["error_by_distance"] = rows
    report["files"]["predicted_vs_label"] = "figures/predicted_vs_label.png"
    report["files"]["error_by_distance"] = "figures/error_by_distance.png"
    return report


def relabel_agreement(reference: Path) -> dict[str, Any]:
    """The authors' rows rebuilt as one-object scenes at the paper's junction and labelled
    (counterfactual.compare --relabel): the agreement overall and beyond NEAR_CENTRE."""
    from counterfactual.authors import (
        NEAR_CENTRE,
        RebuildConfig,
        agreement_groups,
        read_authors_csv,
        relabel,
    )

    result = relabel(read_authors_csv(reference), RebuildConfig())
    groups = agreement_groups(result)
    return {
        "rows": len(result.reasons),
        "rebuilt": int(result.rebuilt.sum()),
        "all": dataclasses.asdict(groups["all"]),
        "beyond_near_centre": dataclasses.asdict(groups[f"object beyond {NEAR_CENTRE:g} m"]),
        "near_centre_m": NEAR_CENTRE,
    }


def authors_comparison(table: pa.Table, reference: Path, seed: int) -> dict[str, Any]:
    """Our labels beside the authors' released sample (counterfactual.compare), and the
    paper's features trained and tested with our protocol on the sample itself."""
    from model.config import TrainConfig
    from model.data import load_data
    from model.train import train_model

    if not reference.is_file():
        return {"available": False, "reference": str(reference)}
    try:  # the low densities are closest to the authors' share of relevant objects
        columns = comparison_columns(table, reference, density=LOW_DENSITY)
    except ValueError:  # no run drew a density that low (a small dataset)
        columns = comparison_columns(table, reference)
    data = load_data(reference, FeatureSet.PAPER)
    lightgbm = LightGBMConfig()
    result = train_model(
        data, TrainConfig(feature_set=FeatureSet.PAPER, seed=seed, lightgbm=lightgbm)
    )
    return {
        "available": True,
        "reference": str(reference),
        "relabel": relabel_agreement(reference),
        "markdown": markdown(columns),
        "columns": {name: dataclasses.asdict(s) for name, s in columns.items()},
        "sample_model": {
            "rows": len(data),
            "test_objects": result.metrics["n"],
            "rmse_m": result.metrics["rmse"],
            "r2": result.metrics["r2"],
            "num_trees": result.best_iteration,
        },
    }


def run_reproduce(
    out: Path,
    scenarios: int,
    seed: int,
    workers: int,
    map_name: str = DEFAULT_MAP,
    reference: Path = DEFAULT_REFERENCE,
    junction: str | None = PAPER_JUNCTION,
    generalisation: int = GENERALISATION_SCENARIOS,
) -> dict[str, Any]:
    """Runs the whole experiment (module doc); returns the report's numbers (report.json).
    With egos at one `junction` and `generalisation` > 0, also the models at the map's other
    T-junctions, that many scenarios each (model.generalisation)."""
    from model.data import read_rows

    started = time.perf_counter()
    out.mkdir(parents=True, exist_ok=True)
    wall: dict[str, float] = {}
    report: dict[str, Any] = {
        "settings": {
            "scenarios": scenarios,
            "seed": seed,
            "workers": workers,
            "map": map_name,
            "junction": junction,
            **git_commit(),
            "started": time.strftime("%Y-%m-%d %H:%M:%S %z"),
            "host": platform.node(),
            "cpus": os.cpu_count(),
            "load_average_start": list(os.getloadavg()),
            "python": platform.python_version(),
        },
        "paper": PAPER,
        "max_trees": LightGBMConfig().max_rounds,
    }

    t0 = step(f"1. causal dataset: {scenarios} scenarios on {map_name}, {workers} workers")
    dataset = out / "dataset"
    manifest = generate_step(dataset, map_name, scenarios, seed, workers, junction)
    table, manifest = read_rows(dataset)
    report["dataset"] = dataset_summary(table, manifest)
    wall["1_dataset"] = time.perf_counter() - t0
    d = report["dataset"]
    print(
        f"{d['objects']} objects in {d['labelled']} scenarios ({d['units_resumed']} shards"
        f" resumed, {d['units_run']} generated), {wall['1_dataset']:.0f} s"
    )

    models: dict[FeatureSet, Evaluated] = {}
    report["models"] = {}
    for kind in (FeatureSet.PAPER, FeatureSet.EXTENDED):
        t0 = step(f"2. train and evaluate: {kind.value} features")
        models[kind] = train_and_evaluate(dataset, out, kind, seed, compile_trees=True)
        report["models"][kind.value] = model_summary(models[kind])
        wall[f"2_train_{kind.value}"] = time.perf_counter() - t0
        print(f"{wall[f'2_train_{kind.value}']:.0f} s")
    report["same_split"] = bool(
        np.array_equal(
            models[FeatureSet.PAPER].test_scenarios, models[FeatureSet.EXTENDED].test_scenarios
        )
    )
    # The trivial predictors on the same held-out rows (model.ranking).
    report["baselines"] = models[FeatureSet.PAPER].metrics["baselines"]

    t0 = step(f"3. latency: model against online counterfactual analysis ({LATENCY_SCENES} scenes)")
    report["latency"] = measure_latency(table, models)
    try:
        report["heatmap"] = measure_heatmaps(models[FeatureSet.EXTENDED], map_name, junction)
    except SceneError as e:  # no T to place the figures at: reported as skipped
        print(f"heatmaps skipped: {e}")
        report["heatmap"] = None
    wall["3_latency"] = time.perf_counter() - t0
    print(json.dumps(report["latency"]))
    print(json.dumps(report["heatmap"]))

    t0 = step("4. figures (the paper's Fig. 3-6, predictions, error by distance)")
    report["figures"] = draw_figures(out, models, map_name, junction)
    wall["4_figures"] = time.perf_counter() - t0

    t0 = step(f"5. the authors' released labels: {reference}")
    report["authors"] = authors_comparison(table, reference, seed)
    if not report["authors"]["available"]:
        print(f"not found: {reference}; the comparison is skipped")
    wall["5_authors"] = time.perf_counter() - t0

    report["generalisation"] = None
    if junction is not None and generalisation > 0:
        from model.generalisation import evaluate_junctions

        t0 = step(f"6. the models at the map's other T-junctions, {generalisation} scenarios each")
        report["generalisation"] = evaluate_junctions(
            {kind: out / "models" / kind.value for kind in models},
            out / "generalisation",
            (map_name, junction),
            (generalisation, seed + 1),
            workers,
        )
        wall["6_generalisation"] = time.perf_counter() - t0
        print(f"{len(report['generalisation'])} junctions, {wall['6_generalisation']:.0f} s")

    wall["total"] = time.perf_counter() - started
    report["wall_s"] = wall
    report["settings"]["load_average_end"] = list(os.getloadavg())
    report["within_budget"] = wall["total"] <= BUDGET_S
    step("7. report")
    (out / "report.json").write_text(json.dumps(_jsonable(report), indent=1) + "\n")
    (out / "report.md").write_text(render_report(report))
    return report


def _jsonable(value: Any) -> Any:
    """Tuples to lists, NaN and infinities to None (strict JSON)."""
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, np.generic):
        return _jsonable(value.item())
    return value


# --- report.md


def _num(x: float | None, digits: int = 3) -> str:
    return "-" if x is None or not math.isfinite(x) else f"{x:.{digits}f}"


def _pct(x: float) -> str:
    return f"{100.0 * x:.1f}%"


def _minutes(seconds: float) -> str:
    return f"{seconds / 60.0:.1f} min ({seconds:.0f} s)"


def _map_text(map_name: str, junction: str | None) -> str:
    text = f"`{map_name}`"
    if map_name == "town01_t":
        text += ", the built-in T-junction modelled on it"
    return text + (f", egos at junction {junction}" if junction else "")


def comparison_rows(report: dict[str, Any]) -> list[tuple[str, str, str]]:
    """The rows (quantity, paper, this run) of the report's main table."""
    p, d, m = report["paper"], report["dataset"], report["models"]
    s = report["settings"]
    paper_m, ext_m = m["paper"], m["extended"]
    lat = report["latency"]
    heat = report["heatmap"]
    lo, hi = p["density_veh_per_km2"]
    rows = [
        ("map", p["map"], _map_text(s["map"], s.get("junction"))),
        ("scenarios", f"{p['scenarios']:,}", f"{d['labelled']:,} labelled of {d['scenarios']:,}"),
        (
            "labelled objects (per scenario)",
            f"~{p['objects']:,} (~{p['objects_per_scenario']:.0f})",
            f"{d['objects']:,} ({d['objects_per_scenario']:.1f})",
        ),
        (
            "traffic density [veh/km^2]",
            f"{lo:g}-{hi:g}",
            "{:g}-{:g} (drawn {:.0f}-{:.0f})".format(
                *d["density_range_veh_per_km2"], *d["density_drawn_veh_per_km2"]
            ),
        ),
        (
            "ADE label range [m]",
            "[{:g}, {:g}]".format(*p["ade_range_m"]),
            "[{:g}, {:.1f}]".format(*d["ade_range_m"]),
        ),
        (
            f"share relevant (ADE > {RELEVANT:g} m)",
            f"{_pct(p['share_relevant_sample'])} (authors' released sample)",
            _pct(d["share_relevant"]),
        ),
        ("RMSE [m], paper features (12)", f"{p['rmse_m']:g}", _num(paper_m["rmse_m"])),
        ("RMSE [m], extended features (59)", "-", _num(ext_m["rmse_m"])),
        ("R^2, paper features", f"{p['r2']:g}", _num(paper_m["r2"])),
        ("R^2, extended features", "-", _num(ext_m["r2"])),
        (
            f"RMSE [m] / R^2, objects within {NEAR_M:g} m of the junction, paper / extended",
            "-",
            f"{_num(paper_m['near']['rmse'])} / {_num(paper_m['near']['r2'])},"
            f" {_num(ext_m['near']['rmse'])} / {_num(ext_m['near']['r2'])}",
        ),
        (
            f"F1 relevant (> {RELEVANT:g} m), paper / extended",
            "-",
            f"{_num(paper_m['f1_relevant_0_1m'])} / {_num(ext_m['f1_relevant_0_1m'])}",
        ),
        (
            "model inference per object [ms] (features from the scene + prediction, extended)",
            f"{p['ms_per_object']:g}",
            _num(lat["extended"]["predict_scene_ms_per_object"], 4),
        ),
        (
            "model prediction per object [ms], single / batched (extended)",
            "-",
            f"{_num(lat['extended']['single_ms'], 4)} / "
            f"{_num(lat['extended']['batch_ms_per_object'], 4)}",
        ),
        (
            "online counterfactual analysis per object [ms] (a planner call each)",
            "-",
            _num(lat["online"]["ms_per_object"], 3),
        ),
        (
            "heatmap rate [Hz] (time per grid)",
            f"~{p['heatmap_hz']:g} (~1 s)",
            f"{heat['hz']:.0f} ({heat['new_pose_ms']:.0f} ms)" if heat else "- (not this map)",
        ),
        ("wall time of the whole run", "-", _minutes(report["wall_s"]["total"])),
    ]
    return rows


_BASELINE_NAMES = {
    "remove_one": "remove-one labels",
    "nearest_to_ego": "nearest to the ego",
    "nearest_to_junction": "nearest to the junction",
    "always_zero": "always zero",
}


def ranking_section(report: dict[str, Any]) -> list[str]:
    """report.md's table of ranking metrics, both feature sets beside the baselines."""
    m = report["models"]
    rows = [
        (f"{kind} features", r.get("ap_relevant"), r.get("recall_at_1"), r.get("recall_at_3"))
        for kind, r in m.items()
    ]
    for name, label in _BASELINE_NAMES.items():
        if name in report.get("baselines", {}):
            b = report["baselines"][name]
            rows.append((label, b["ap_relevant"], b["recall_at_1"], b["recall_at_3"]))
    return [
        "## Ranking, beside trivial predictors",
        "",
        "On the same held-out objects (`model.ranking`): average precision of the objects"
        " relevant above 0.1 m, and per scene with such an object the share of its truly most"
        " relevant 1 (3) among its 1 (3) highest scores.",
        "",
        *markdown_table(
            ("predictor", "AP relevant (> 0.1 m)", "recall@1", "recall@3"),
            [(name, _num(ap), _num(r1), _num(r3)) for name, ap, r1, r3 in rows],
        ),
        "",
    ]


def render_report(report: dict[str, Any]) -> str:
    """report.md from the report's numbers."""
    s, d, m = report["settings"], report["dataset"], report["models"]
    lat, heat, figs = report["latency"], report["heatmap"], report["figures"]
    lines = [
        "# The paper reproduced",
        "",
        f"`python -m model.reproduce --scenarios {s['scenarios']} --seed {s['seed']}"
        f" --workers {s['workers']} --map {s['map']}"
        + (f" --junction {s['junction']}" if s.get("junction") else "")
        + "`: the experiment of *Self-Supervised"
        " Relevance Modelling in Autonomous Driving via Counterfactual Analysis* at its size,"
        " on this project's planner, traffic and map.",
        "",
        "## The paper and this run",
        "",
        *markdown_table(("quantity", "paper", "this run"), comparison_rows(report)),
        "",
        "## Both feature sets on the same held-out scenarios",
        "",
        f"Split 80/20 grouped by scenario (seed {s['seed']}); the same"
        f" {m['extended']['test_scenarios']:,} held-out scenarios"
        f" ({m['extended']['test_objects']:,} objects) for both:"
        f" {'yes' if report['same_split'] else 'NO'}. F1 at ADE > 0 is the paper's definition"
        " (prediction > 0.05 m); F1 at 0.1 m counts both label and prediction above 0.1 m.",
        "",
        *markdown_table(
            (
                "features",
                "RMSE [m]",
                "R^2",
                "MAE [m]",
                "F1 (> 0.1 m)",
                "F1 (ADE > 0)",
                "trees",
                "train [s]",
            ),
            [
                (
                    f"{kind} ({r['features']})",
                    _num(r["rmse_m"]),
                    _num(r["r2"]),
                    _num(r["mae_m"]),
                    _num(r["f1_relevant_0_1m"]),
                    _num(r["f1_relevant_ade_gt_0"]),
                    str(r["num_trees"]),
                    f"{r['train_s']:.0f}",
                )
                for kind, r in m.items()
            ],
        ),
        "",
        *ranking_section(report),
        "## Latency",
        "",
        f"On the {lat['objects']:,} objects of {lat['scenes']} held-out scenes. Online"
        " counterfactual analysis: `counterfactual.label` in add mode without pruning"
        f" ({lat['online']['planner_calls']:,} planner calls; {_agreement(lat)});"
        " the dataset's labeller, which plans only the objects the planner reacts to, takes"
        f" {lat['online_pruned_ms_per_object']:.3f} ms per object.",
        "",
        *markdown_table(
            ("per object [ms]", "paper features", "extended features"),
            [
                (
                    "model.predict(scene): features from the scene + prediction",
                    _num(lat["paper"]["predict_scene_ms_per_object"], 4),
                    _num(lat["extended"]["predict_scene_ms_per_object"], 4),
                ),
                (
                    "prediction, one object",
                    _num(lat["paper"]["single_ms"], 4),
                    _num(lat["extended"]["single_ms"], 4),
                ),
                (
                    f"prediction, batch of {lat['extended']['batch_size']:,}",
                    _num(lat["paper"]["batch_ms_per_object"], 4),
                    _num(lat["extended"]["batch_ms_per_object"], 4),
                ),
                (
                    "online counterfactual analysis / model.predict",
                    f"{lat['paper']['speed_up_vs_online']:.1f} x",
                    f"{lat['extended']['speed_up_vs_online']:.1f} x",
                ),
                (
                    "trees compiled (lleaves, not inlined)",
                    "yes" if lat["paper"]["compiled"] else "no",
                    "yes" if lat["extended"]["compiled"] else "no",
                ),
            ],
        ),
        "",
    ]
    if heat:
        lines += [
            f"Heatmaps (extended model, {heat['cells']} road cells, {heat['hypotheticals']:,}"
            f" hypothetical cars): {heat['new_pose_ms']:.1f} ms per grid for a new ego pose"
            f" (median of {heat['grids_timed']}), i.e. {heat['hz']:.0f} Hz against the paper's"
            f" ~1 Hz; the first grid {heat['cold_ms']:.0f} ms (map window), the same pose again"
            f" {heat['warm_ms']:.1f} ms.",
            "",
        ]
    lines += _authors_section(report["authors"])
    lines += _generalisation_section(report)
    lines += ["## Figures", ""]
    captions = {
        "fig3_crossing_left_turn": "Fig. 3: the ego's plan without and with a car crossing"
        " to turn left (ADE {ade:.2f} m).",
        "fig4_waiting_at_stop_line": "Fig. 4: a car waiting at the stop line: the plans"
        " coincide (ADE {ade:.2f} m).",
    }
    for name, caption in captions.items():
        if name not in figs:  # skipped (no T at the run's junction)
            continue
        lines += [
            f"![{name}]({figs['files'][name]})",
            "",
            caption.format(ade=figs[name]["ade_m"]),
            "",
        ]
    if figs.get("heatmaps"):
        names = list(figs["heatmaps"])
        lines += [
            "Fig. 5 (ego from the top going straight at 50 and 20 km/h) and Fig. 6 (from the"
            " stem turning right, from the bottom turning left, 50 km/h), extended model:",
            "",
            "| | |",
            "|---|---|",
        ]
        for k in range(0, len(names), 2):
            pair = names[k : k + 2]
            cells = [f"![{n}]({figs['files'][n]})" for n in pair]
            lines.append("| " + " | ".join(cells) + " |")
        lines.append("")
    lines += [
        f"![predicted vs label]({figs['files']['predicted_vs_label']})",
        "",
        f"![error by distance]({figs['files']['error_by_distance']})",
        "",
        *markdown_table(
            ("object distance", "n", "share > 0.1 m", *(f"RMSE {k} [m]" for k in m)),
            [
                (r["bin"], f"{r['n']:,}", _pct(r["share_relevant"]), *(_num(r[k]) for k in m))
                for r in figs["error_by_distance"]
            ],
        ),
        "",
        "## Settings and wall time",
        "",
        f"Seed {s['seed']}, {s['scenarios']:,} scenarios, {s['workers']} workers, map"
        f" `{s['map']}`, commit `{s['commit']}`"
        + (
            f" with uncommitted changes to {', '.join(f'`{c}`' for c in s['changed'])}"
            if s["dirty"]
            else ""
        )
        + f", started {s['started']} on {s['host']} ({s['cpus']} CPUs, load average"
        f" {s['load_average_start'][0]:.1f} at the start, {s['load_average_end'][0]:.1f} at the"
        f" end). Dataset: {d['units_run']} shards generated, {d['units_resumed']} resumed.",
        "",
        *markdown_table(
            ("step", "wall time"),
            [(STEP_NAMES.get(name, name), _minutes(sec)) for name, sec in report["wall_s"].items()],
        ),
        "",
        f"Target: the whole run within {BUDGET_S / 60:.0f} minutes on these 2-core machines:"
        f" {'met' if report['within_budget'] else 'NOT met'}. The machines are shared;"
        " a higher load average means inflated times.",
        "",
        "## Where this setting differs from the paper's",
        "",
        _map_note(s["map"], s.get("junction")),
        "- **Which objects are labelled.** Our labeller labels every car within 300 m of road"
        f" distance ({d['objects_per_scenario']:.0f} per scenario, most far away and exactly"
        " irrelevant); the authors' data holds ~3 per scenario near the junction. Our share of"
        " relevant objects is therefore lower, and RMSE and R^2 are taken over a different"
        " label distribution: they compare the two feature sets on the same split, not our"
        " numbers with the paper's.",
        "- **Planner.** Our Autoware-like speed-QP planner, not the authors' planner: the"
        " labels are that planner's reactions (ADE between 5 s plans, the paper's eq. 2).",
        "- **Latency.** Measured in Python on a shared 2-core machine; the paper's hardware is"
        " not the same. Model times include the per-scene features (one empty-scene plan for"
        " the extended set) where stated.",
        *_notes(report),
        "",
    ]
    return "\n".join(lines)


def _map_note(map_name: str, junction: str | None) -> str:
    if map_name == "town01_t":
        return (
            "- **Map.** The paper ran CARLA's Town01 and analysed one T-junction; this run uses"
            " the built-in `town01_t`, a T-junction modelled on it (one 4 m lane per direction,"
            " 13.89 m/s, the through road has the right of way), with SUMO traffic instead of"
            " CARLA's."
        )
    at = f" at junction {junction}" if junction else " at junctions drawn per scenario"
    paper = (
        " (CARLA's Town01 imported by netconvert; junction 278 is the authors' T, its centre"
        " 5.4 m from theirs)"
        if map_name == DEFAULT_MAP and junction == PAPER_JUNCTION
        else ""
    )
    return (
        f"- **Map.** This run's dataset and models are on `{map_name}`{at}{paper}, with SUMO"
        " traffic over the whole map instead of CARLA's. Fig. 3-6 are placed on the"
        " junction's arms by the paper's description (model.paper_scenes)."
    )


STEP_NAMES = {
    "1_dataset": "1. causal dataset (generated or resumed)",
    "2_train_paper": "2. paper features: load, train, compile, evaluate",
    "2_train_extended": "2. extended features: load, train, compile, evaluate",
    "3_latency": "3. latency",
    "4_figures": "4. figures",
    "5_authors": "5. the authors' labels",
    "total": "total",
}


def _notes(report: dict[str, Any]) -> list[str]:
    """Further notes on this run: failed scenarios, models that reached the tree cap."""
    d, m = report["dataset"], report["models"]
    notes = []
    if d["failed"]:
        reasons = "; ".join(f"{n} x {why}" for why, n in d["failure_reasons"].items())
        notes.append(
            f"- **Failed scenarios.** {d['failed']:,} of {d['scenarios']:,} scenarios have no"
            f" labels ({reasons}); dataset/_manifest.json lists each."
        )
    capped = [kind for kind, r in m.items() if r["num_trees"] >= report["max_trees"] - 5]
    if capped:
        notes.append(
            f"- **Tree cap.** {', '.join(capped)}: {report['max_trees']} trees at most (the"
            " latency grows with them), reached before early stopping (50 rounds) ended the"
            " fit."
        )
    return notes


def _agreement(latency: dict[str, Any]) -> str:
    diff = latency["online"]["max_abs_diff_to_dataset_m"]
    if diff == 0.0:
        return "its labels are the dataset's, bit for bit"
    return f"its labels differ from the dataset's by up to {diff:.2g} m"


def _generalisation_section(report: dict[str, Any]) -> list[str]:
    """The models at the map's other T-junctions, beside their test scores at their own."""
    rows = report.get("generalisation")
    if not rows:
        return []
    s, m = report["settings"], report["models"]
    own = {"paper": m["paper"], "extended": m["extended"]}

    def cells(r: dict[str, Any]) -> list[str]:
        return [
            f"{_num(r['r2'])} / {_num(r['f1_relevant_0_1m'])} / {_num(r['ap_relevant'])}"
            for r in (r["paper"], r["extended"])
        ]

    table = [
        (
            f"{s['junction']} (trained here; its test split)",
            f"{own['extended']['test_objects']:,}",
            "-",
            *cells(own),
        )
    ]
    for row in rows:
        table.append(
            (
                row["junction"],
                f"{row['extended']['objects']:,}",
                _pct(row["extended"]["relevant_share"]),
                *cells(row),
            )
        )
    return [
        "",
        "## The models at the map's other T-junctions",
        "",
        f"The models trained at {s['junction']}, scored on datasets with every ego approaching"
        " another T-junction of the map (the features centred there; `model.generalisation`,"
        f" OUT/generalisation/). R^2 / F1 / AP of the relevant (> 0.1 m).",
        "",
        *markdown_table(
            ("junction", "objects", "relevant", "paper features", "extended features"), table
        ),
        "",
    ]


def _relabel_lines(r: dict[str, Any]) -> list[str]:
    a, far = r["all"], r["beyond_near_centre"]
    return [
        f"**The authors' rows relabelled** (`counterfactual.compare --relabel`: each row rebuilt"
        f" as a one-object scene at Town01 junction {PAPER_JUNCTION} and labelled by our planner;"
        f" {r['rebuilt']:,} of {r['rows']:,} rows rebuilt):",
        "",
        "| rows | n | relevant theirs / ours / both | precision | recall | F1 | Spearman |"
        " RMSE [m] |",
        "|---|---|---|---|---|---|---|---|",
        *(
            f"| {name} | {g['n']:,} | {g['relevant_theirs']} / {g['relevant_ours']} /"
            f" {g['relevant_both']} | {_num(g['precision'], 2)} | {_num(g['recall'], 2)} |"
            f" {_num(g['f1'], 2)} | {_num(g['spearman'], 2)} | {_num(g['rmse'], 2)} |"
            for name, g in (("all", a), (f"object beyond {r['near_centre_m']:g} m", far))
        ),
        "",
    ]


def _authors_section(authors: dict[str, Any]) -> list[str]:
    head = "## Our labels beside the authors' released sample"
    if not authors["available"]:
        return [
            head,
            "",
            f"Skipped: `{authors['reference']}` is absent (the authors' sample is not part of"
            " the project; see ../shared/reference/README.md).",
            "",
        ]
    sm = authors["sample_model"]
    return [
        head,
        "",
        f"`counterfactual.compare` on the dataset and the authors' {sm['rows']:,}-row sample of"
        " their `Town01_intersection.csv` (the full file has ~30,400 rows). Distances are from"
        " the junction centre.",
        "",
        authors["markdown"],
        "",
        *_relabel_lines(authors["relabel"]),
        "The paper's features trained with our protocol on the authors' sample itself"
        f" ({sm['test_objects']} test objects): RMSE {_num(sm['rmse_m'])} m, R^2"
        f" {_num(sm['r2'])} (the paper, on the full file: 0.5 m, 0.79); the sample is small,"
        " so this says little beyond that the protocol runs on their data.",
        "",
    ]


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    from counterfactual import ConfigError, DatasetError, EgoConfig
    from counterfactual.sampling import ego_junctions
    from model.data import DataError
    from model.inference import ModelError
    from planner.cli import DefaultsHelpFormatter, fail
    from planner.lanemap import MapError, load_map

    parser = argparse.ArgumentParser(
        prog="python -m model.reproduce",
        description="The paper's experiment at its size, beside the paper's numbers.",
        formatter_class=DefaultsHelpFormatter,
    )
    parser.add_argument(
        "--out", default=REPO_ROOT / "artifacts" / "reproduce", type=Path, help="folder"
    )
    parser.add_argument("--scenarios", type=int, default=10_000, help="dataset size [scenarios]")
    parser.add_argument("--seed", type=int, default=0, help="seed of every random choice")
    parser.add_argument(
        "--workers", type=int, default=os.cpu_count() or 1, help="processes (default: the CPUs)"
    )
    parser.add_argument(
        "--map", default=DEFAULT_MAP, help="map name or .net.xml (town01: CARLA's Town01)"
    )
    parser.add_argument(
        "--junction",
        metavar="ID",
        help=f"junction every ego approaches (default: {PAPER_JUNCTION} on {DEFAULT_MAP}, the"
        " paper's T; on another map one drawn per scenario)",
    )
    parser.add_argument(
        "--generalisation-scenarios",
        type=int,
        default=GENERALISATION_SCENARIOS,
        metavar="N",
        help="scenarios at each of the map's other T-junctions the models are scored at (0: none)",
    )
    parser.add_argument(
        "--reference",
        type=Path,
        default=DEFAULT_REFERENCE,
        help="the authors' released CSV (its comparison is skipped when absent)",
    )
    args = parser.parse_args(argv)
    args.junction = default_junction(args.map, args.junction)
    if args.scenarios < 10:
        fail(
            f"--scenarios must be >= 10 (the split needs test and validation scenarios),"
            f" got {args.scenarios}"
        )
    if args.seed < 0:
        fail(f"--seed must be >= 0, got {args.seed}")
    if args.generalisation_scenarios < 0:
        fail(f"--generalisation-scenarios must be >= 0, got {args.generalisation_scenarios}")
    if args.workers < 1:
        fail(f"--workers must be >= 1, got {args.workers}")
    if args.out.exists() and not args.out.is_dir():
        fail(f"--out {args.out} is not a directory")
    try:
        ego_junctions(load_map(args.map), args.map, EgoConfig(junction=args.junction))
    except (MapError, ConfigError) as e:
        fail(str(e))
    start = time.perf_counter()
    try:
        report = run_reproduce(
            args.out,
            args.scenarios,
            args.seed,
            args.workers,
            args.map,
            args.reference,
            args.junction,
            args.generalisation_scenarios,
        )
    except (DatasetError, ConfigError, DataError, ModelError) as e:
        fail(str(e))
    print(f"\n== done in {_minutes(time.perf_counter() - start)}: {args.out / 'report.md'}")
    for quantity, paper, ours in comparison_rows(report):
        print(f"  {quantity}: paper {paper}; this run {ours}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
