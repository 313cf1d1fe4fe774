"""Ablations: the same scenarios labelled by differently configured planners, and the model
trained on each.

    python -m counterfactual.ablate [--configs ablations/*.toml] --scenarios N --seed S --out DIR
        [--workers K] [--features paper|extended]

The traffic and the egos follow from the seed alone, not from the planner, so every
configuration labels exactly the same (scenario, object) rows. For the default planner and for
each TOML (planner overrides, as `python -m planner.plan --config`), it writes the dataset under
DIR/NAME, trains and evaluates the model (model.train's protocol, held-out scenarios), and
DIR/report.md holds one table: share of relevant objects, mean and max ADE, agreement of the
labels with the default planner's, model R^2 and RMSE, planner time; DIR/ablation.png plots them.
"""

from __future__ import annotations

import argparse
import glob
import json
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from counterfactual.compare import markdown_table
from counterfactual.config import GenerateConfig, LabelConfig
from counterfactual.dataset import DatasetError, generate_dataset
from counterfactual.shards import manifest_path, read_dataset
from planner.cli import DefaultsHelpFormatter, fail
from planner.config import ConfigError, PlannerConfig

REPO_ROOT = Path(__file__).resolve().parents[2]
DEFAULT_NAME = "default"


@dataclass(frozen=True)
class AblationResult:
    """One configuration's labels and model.

    Attributes:
        name: The configuration's name (its TOML file's stem, or 'default').
        objects: Labelled objects.
        share_relevant: Share with ADE > 0.
        mean_ade: Mean ADE over all objects [m].
        max_ade: Largest ADE [m].
        agreement: Share of objects whose relevant/irrelevant label equals the default
            planner's (1 for the default itself).
        mean_abs_difference: Mean |ADE - default ADE| [m].
        fallback_share: Share of add-one plans with status 'fallback'.
        r2: Model R^2 on held-out scenarios.
        rmse: Model RMSE on held-out scenarios [m].
        planning_ms_per_scenario: Planner time per scenario [ms].
    """

    name: str
    objects: int
    share_relevant: float
    mean_ade: float
    max_ade: float
    agreement: float
    mean_abs_difference: float
    fallback_share: float
    r2: float
    rmse: float
    planning_ms_per_scenario: float


def labels_of(directory: Path) -> tuple[dict[tuple[int, str], float], dict[str, Any]]:
    """{(scenario_id, object_id): add-one relevance} and the manifest of a dataset."""
    table = read_dataset(directory).to_pydict()
    manifest = json.loads(manifest_path(directory).read_text())
    keys = zip(table["scenario_id"], table["object_id"], strict=True)
    relevance = dict(zip(keys, table["relevance"], strict=True))
    return relevance, manifest


def summarise(
    name: str,
    directory: Path,
    reference: dict[tuple[int, str], float] | None,
    features: str,
    seed: int,
) -> AblationResult:
    """Label statistics, agreement with the reference labels, and the trained model's scores."""
    from model.config import FeatureSet, TrainConfig
    from model.data import load_data
    from model.train import train_model

    labels, manifest = labels_of(directory)
    keys = sorted(labels)
    values = np.array([labels[k] for k in keys])
    base = values if reference is None else np.array([reference.get(k, np.nan) for k in keys])
    common = np.isfinite(base)
    agreement = float(np.mean((values[common] > 0) == (base[common] > 0))) if common.any() else 0.0
    statuses = read_dataset(directory).column("plan_status").to_pylist()
    config = TrainConfig(feature_set=FeatureSet(features), seed=seed)
    result = train_model(load_data(directory, config.feature_set, config.features), config)
    timing = manifest.get("timing_s", {})
    scenarios = max(int(manifest.get("counts", {}).get("scenarios", 0)), 1)
    return AblationResult(
        name=name,
        objects=len(values),
        share_relevant=float(np.mean(values > 0)) if len(values) else 0.0,
        mean_ade=float(np.mean(values)) if len(values) else 0.0,
        max_ade=float(np.max(values, initial=0.0)),
        agreement=agreement,
        mean_abs_difference=float(np.mean(np.abs(values[common] - base[common])))
        if common.any()
        else 0.0,
        fallback_share=float(np.mean([s == "fallback" for s in statuses])) if statuses else 0.0,
        r2=float(result.metrics["r2"]),
        rmse=float(result.metrics["rmse"]),
        planning_ms_per_scenario=1e3 * float(timing.get("planning", 0.0)) / scenarios,
    )


def report(results: Sequence[AblationResult], scenarios: int, seed: int) -> str:
    """The markdown report: one row per configuration."""
    lines = [
        "# Planner ablations",
        "",
        f"{scenarios} scenarios (`--seed {seed}`), the same rows under every configuration; "
        "agreement is with the default planner's relevant/irrelevant labels; R^2 and RMSE of "
        "the model on held-out scenarios.",
        "",
    ]
    head = (
        "configuration",
        "objects",
        "relevant",
        "mean ADE [m]",
        "max ADE [m]",
        "agreement",
        "mean abs diff [m]",
        "fallbacks",
        "R^2",
        "RMSE [m]",
        "planning [ms/scenario]",
    )
    rows = [
        (
            r.name,
            r.objects,
            f"{100 * r.share_relevant:.1f}%",
            f"{r.mean_ade:.3f}",
            f"{r.max_ade:.2f}",
            f"{100 * r.agreement:.1f}%",
            f"{r.mean_abs_difference:.3f}",
            f"{100 * r.fallback_share:.1f}%",
            f"{r.r2:.3f}",
            f"{r.rmse:.3f}",
            f"{r.planning_ms_per_scenario:.1f}",
        )
        for r in results
    ]
    return "\n".join([*lines, *markdown_table(head, rows)]) + "\n"


def plot(results: Sequence[AblationResult], path: Path) -> None:
    """Bars of the share of relevant objects, label agreement and model R^2 per configuration."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = [r.name for r in results]
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.6))
    panels = [
        ("relevant objects [%]", [100 * r.share_relevant for r in results]),
        ("agreement with default [%]", [100 * r.agreement for r in results]),
        ("model R^2 (held out)", [r.r2 for r in results]),
    ]
    for ax, (title, values) in zip(axes, panels, strict=True):
        ax.bar(range(len(names)), values, color="tab:blue")
        ax.set_xticks(range(len(names)), names, rotation=35, ha="right", fontsize=8)
        ax.set_title(title, fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def run_ablation(
    configs: Sequence[Path],
    scenarios: int,
    seed: int,
    out: Path,
    workers: int = 1,
    features: str = "paper",
    progress: bool | None = None,
) -> list[AblationResult]:
    """Generates, labels, trains and evaluates under the default planner and each config."""
    planners: list[tuple[str, PlannerConfig]] = [(DEFAULT_NAME, PlannerConfig())]
    for path in configs:
        planners.append((path.stem, PlannerConfig.from_toml(path)))
    out.mkdir(parents=True, exist_ok=True)
    results: list[AblationResult] = []
    reference: dict[tuple[int, str], float] | None = None
    for name, planner in planners:
        target = out / name
        config = GenerateConfig(scenarios=scenarios, seed=seed, labels=LabelConfig(planner=planner))
        generate_dataset(config, target, workers=workers, progress=progress)
        result = summarise(name, target, reference, features, seed)
        if name == DEFAULT_NAME:
            reference, _ = labels_of(target)
        results.append(result)
        print(
            f"{name:24s} relevant {100 * result.share_relevant:5.1f}%  agreement "
            f"{100 * result.agreement:5.1f}%  R^2 {result.r2:6.3f}  RMSE {result.rmse:.3f} m",
            flush=True,
        )
    (out / "report.md").write_text(report(results, scenarios, seed))
    plot(results, out / "ablation.png")
    return results


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    parser = argparse.ArgumentParser(
        prog="python -m counterfactual.ablate",
        description="Label the same scenarios with differently configured planners; compare.",
        formatter_class=DefaultsHelpFormatter,
    )
    parser.add_argument(
        "--configs",
        nargs="*",
        default=None,
        help="planner TOML files (default: ablations/*.toml of the repository)",
    )
    parser.add_argument("--scenarios", type=int, required=True, help="dataset size [scenarios]")
    parser.add_argument("--seed", type=int, required=True, help="seed of the datasets")
    parser.add_argument("--out", required=True, type=Path, help="folder of the datasets")
    parser.add_argument("--workers", type=int, default=1, help="parallel processes")
    parser.add_argument(
        "--features",
        choices=["paper", "extended"],
        default="paper",
        help="feature set of the models trained on each dataset",
    )
    parser.add_argument(
        "--progress",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="progress bars on stderr (default: on a terminal outside CI)",
    )
    args = parser.parse_args(argv)
    if args.scenarios < 3:
        fail(f"--scenarios must be >= 3 (the model needs a split), got {args.scenarios}")
    if args.seed < 0 or args.workers < 1:
        fail("--seed must be >= 0 and --workers >= 1")
    names = args.configs
    if names is None:
        names = sorted(glob.glob(str(REPO_ROOT / "ablations" / "*.toml")))
    configs = [Path(n) for n in names]
    for path in configs:
        if not path.is_file():
            fail(f"--configs: no such file {path}")
        try:
            PlannerConfig.from_toml(path)
        except ConfigError as e:
            fail(f"{path}: {e}")
    try:
        run_ablation(
            configs,
            args.scenarios,
            args.seed,
            args.out,
            args.workers,
            args.features,
            args.progress,
        )
    except DatasetError as e:
        fail(str(e))
    print(f"wrote {args.out / 'report.md'} and {args.out / 'ablation.png'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
