"""Command line: generate (or resume) the causal dataset.

    python -m counterfactual.generate --map town01_t --scenarios N --seed S --out DIR
        [--junction ID] [--workers K] [--executor local|ray] [--ray-address ADDR]
        [--scenarios-per-run R] [--progress | --no-progress]

Writes DIR/shards/part-*.parquet and DIR/_manifest.json (docs/counterfactual.md) and prints the
manifest's counts as one JSON line on stdout. Run again with the same arguments after an
interruption (SIGKILL included), it resumes and ends with exactly the rows of an uninterrupted
run. --junction ID places every ego on the approaches of that junction (e.g. 278, the paper's T
on CARLA's Town01); without it a junction is drawn per scenario. A --map path (a folder or a
.net.xml) is recorded as an absolute path, a map name under maps/ as given. Invalid input
(unknown map, a junction id that is not the map's or names a junction without a drivable
approach, bad numbers (--scenarios above 10 million, --workers above 4 per CPU), DIR a file or
not writable, DIR holding another dataset, Ray missing or unreachable): one line `error: ...`
on stderr, nothing on stdout, exit code 2. A worker process that died, or every scenario
failed: one line, exit code 1. Ctrl-C: the workers stop at once, the finished shards are kept,
one line, exit code 130. In each case the same command resumes. Workers die with the process
(kill -9 included). On resume every shard is checked against the manifest's record of it (rows,
size, SHA-256; docs/counterfactual.md) and a damaged one is regenerated.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Sequence
from pathlib import Path

from counterfactual.arguments import OneLineParser
from counterfactual.config import ConfigError, EgoConfig, ExecutorKind, GenerateConfig
from counterfactual.dataset import WorkerError, generate_dataset
from counterfactual.files import PathError, check_output_dir, one_line
from counterfactual.shards import MANIFEST, DatasetError, existing_units
from planner.cli import DefaultsHelpFormatter, fail
from planner.lanemap import MapError, resolve_map_path

MAX_WORKERS_PER_CPU = 4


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
    parser = OneLineParser(
        prog="python -m counterfactual.generate",
        description="SUMO traffic, random egos, counterfactual labels: the causal dataset.",
        formatter_class=DefaultsHelpFormatter,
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
    max_workers = MAX_WORKERS_PER_CPU * (os.cpu_count() or 1)
    if not 1 <= args.workers <= max_workers:
        fail(f"--workers must be in [1, {max_workers}] (4 per CPU), got {args.workers}")
    if args.ray_address and args.executor != ExecutorKind.RAY.value:
        fail("--ray-address needs --executor ray")
    try:
        check_output_dir(args.out)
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
    except (ConfigError, DatasetError, MapError, PathError) as e:
        fail(one_line(e))
    except WorkerError as e:
        fail(one_line(e), code=1)
    except KeyboardInterrupt:
        kept = len(existing_units(Path(args.out)))
        fail(f"interrupted: {kept} shards kept in {args.out}; run the same command to resume", 130)
    counts = manifest["counts"]
    if counts["scenarios"] and counts["failed"] == counts["scenarios"]:
        first = manifest["failures"][0]
        fail(
            f"all {counts['scenarios']} scenarios failed, no rows (the first at stage "
            f"{first['stage']}: {one_line(first['error'])}); see {args.out}/{MANIFEST}",
            code=1,
        )
    json.dump({"out": str(args.out), **counts}, sys.stdout)
    sys.stdout.write("\n")
    if counts["failed"]:
        sys.stderr.write(
            f"warning: {counts['failed']} of {counts['scenarios']} scenarios failed "
            f"(see {args.out}/{MANIFEST})\n"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
