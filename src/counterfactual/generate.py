"""Command line: generate (or resume) the causal dataset.

    python -m counterfactual.generate --map town01_t --scenarios N --seed S --out DIR
        [--junction ID] [--workers K] [--executor local|ray] [--ray-address ADDR]
        [--scenarios-per-run R] [--progress | --no-progress]

Writes DIR/shards/part-*.parquet and DIR/manifest.json (docs/counterfactual.md) and prints the
manifest's counts as one JSON line on stdout. Run again with the same arguments after an
interruption (SIGKILL included), it resumes and ends with exactly the rows of an uninterrupted
run. --junction ID places every ego on the approaches of that junction (e.g. 278, the paper's T
on CARLA's Town01); without it a junction is drawn per scenario. A --map path (a folder or a
.net.xml) is recorded as an absolute path, a map name under maps/ as given. Invalid input
(unknown map, a junction id that is not the map's or names a junction without a drivable
approach, bad numbers, DIR holding another dataset, Ray missing or unreachable): one line
`error: ...` on stderr, exit code 2; a worker process that died: one line, exit code 1 (run
the same command again).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Sequence
from pathlib import Path

from counterfactual.config import ConfigError, EgoConfig, ExecutorKind, GenerateConfig
from counterfactual.dataset import WorkerError, generate_dataset
from counterfactual.shards import DatasetError
from planner.cli import fail
from planner.lanemap import MapError, resolve_map_path


def map_argument(text: str) -> str:
    """--map as the dataset records it: a map name under maps/ as given, a path (a folder
    holding one .net.xml, or the file) made absolute, so that the rows' `map` resolves from
    any working directory (training, heatmaps).

    Raises:
        planner.lanemap.MapError: no such map.
    """
    net = resolve_map_path(text)
    path = Path(text).expanduser()
    if path.exists() and path.resolve() in (net, net.parent):
        return str(path.resolve())
    return text


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the exit code."""
    parser = argparse.ArgumentParser(
        prog="python -m counterfactual.generate",
        description="SUMO traffic, random egos, counterfactual labels: the causal dataset.",
    )
    parser.add_argument(
        "--map",
        default="town01_t",
        help="map name under maps/, a folder holding one .net.xml, or a .net.xml file",
    )
    parser.add_argument(
        "--junction",
        metavar="ID",
        help="id of the junction every ego approaches (default: one drawn per scenario among "
        "the map's junctions with an approach)",
    )
    parser.add_argument("--scenarios", type=int, required=True, help="number of scenarios")
    parser.add_argument("--seed", type=int, required=True, help="seed of the whole dataset")
    parser.add_argument("--out", required=True, help="dataset directory (created or resumed)")
    parser.add_argument(
        "--workers", type=int, default=os.cpu_count() or 1, help="parallel workers (default: CPUs)"
    )
    parser.add_argument(
        "--executor",
        choices=[e.value for e in ExecutorKind],
        default=ExecutorKind.LOCAL.value,
        help="local: a pool of processes (default); ray: one Ray task per simulation run",
    )
    parser.add_argument("--ray-address", help="an existing Ray cluster (default: start one)")
    parser.add_argument(
        "--scenarios-per-run",
        type=int,
        default=GenerateConfig.scenarios_per_run,
        help="snapshots per simulation run (one shard each)",
    )
    parser.add_argument(
        "--progress",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="progress bar on stderr (default: on a terminal outside CI)",
    )
    args = parser.parse_args(argv)
    if args.workers < 1:
        fail(f"--workers must be >= 1, got {args.workers}")
    if args.ray_address and args.executor != ExecutorKind.RAY.value:
        fail("--ray-address needs --executor ray")
    try:
        config = GenerateConfig(
            map=map_argument(args.map),
            scenarios=args.scenarios,
            seed=args.seed,
            scenarios_per_run=args.scenarios_per_run,
            ego=EgoConfig(junction=args.junction),
        )
        manifest = generate_dataset(
            config,
            args.out,
            workers=args.workers,
            executor=args.executor,
            ray_address=args.ray_address,
            progress=args.progress,
        )
    except (ConfigError, DatasetError, MapError) as e:
        fail(str(e))
    except WorkerError as e:
        fail(str(e), code=1)
    counts = manifest["counts"]
    json.dump({"out": str(args.out), **counts}, sys.stdout)
    sys.stdout.write("\n")
    if counts["failed"]:
        sys.stderr.write(
            f"warning: {counts['failed']} of {counts['scenarios']} scenarios failed "
            f"(see {args.out}/manifest.json)\n"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
