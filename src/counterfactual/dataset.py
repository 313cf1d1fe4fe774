"""The causal dataset: SUMO snapshots, sampled egos, counterfactual labels, Parquet shards.

The work is split into units, one simulation run each (GenerateConfig.scenarios_per_run
snapshots). A unit is a pure function of the dataset's seed and its index:

    rng = default_rng(SeedSequence(seed, spawn_key=(unit,)))
    density ~ U(TrafficConfig.density_range) [veh/km^2]; SUMO seed = rng.integers(2^31 - 1)
    traffic rng, ego rng = rng.spawn(2)

so any executor and any number of workers give the same rows, and a unit is done exactly when
its shard exists (shards.py writes them atomically). A resumed run skips those units.

Per-scenario failures are recorded, never fatal: a SUMO error fails the rest of its run, an
ego that cannot be placed or a planner exception fails its scenario; each is a record in the
shard's metadata and the manifest. Plans that fall back (planner status 'fallback') keep their
rows, with the status in plan_status / plan_status_remove / reference_status(_remove).
"""

from __future__ import annotations

import dataclasses
import functools
import hashlib
import importlib.metadata
import os
import platform
import sys
import time
from collections import Counter, defaultdict
from collections.abc import Callable, Generator, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
import pyarrow as pa

from counterfactual import shards
from counterfactual.config import ExecutorKind, GenerateConfig
from counterfactual.files import SHARDS_KEY, shard_record, verified_shards
from counterfactual.labels import Labels, label
from counterfactual.network import edge_graph, map_area_km2, road_graph
from counterfactual.processes import pool_worker_init
from counterfactual.sampling import (
    EgoSample,
    SamplingError,
    build_scenario,
    ego_junctions,
    sample_ego,
    select_objects,
)
from counterfactual.shards import SCHEMA, DatasetError, StaleDatasetError
from counterfactual.snapshot import Snapshot
from planner.lanemap import load_map, resolve_map_path
from planner.scenario import EgoState, ObjectTracks, Scenario

FORMAT_VERSION = 1

# A work unit and its result, for the executors (this module's and counterfactual.closed_loop's).
U = TypeVar("U")
R = TypeVar("R")


class WorkerError(RuntimeError):
    """A worker process died; the dataset is incomplete but resumable."""


_SUMO_SEED_LIMIT = 2**31 - 1


@dataclass(frozen=True)
class WorkUnit:
    """One simulation run: the unit of work, of parallelism and of resumption.

    Attributes:
        index: Run index (the shard's number).
        first_scenario: scenario_id of its first snapshot.
        scenarios: Number of snapshots.
    """

    index: int
    first_scenario: int
    scenarios: int


def work_units(config: GenerateConfig) -> tuple[WorkUnit, ...]:
    """All units of a dataset: runs of scenarios_per_run snapshots, the last one shorter."""
    per = config.scenarios_per_run
    return tuple(
        WorkUnit(r, r * per, min(per, config.scenarios - r * per)) for r in range(config.runs)
    )


@dataclass(frozen=True)
class ScenarioRecord:
    """What became of one scenario.

    Attributes:
        scenario_id: Its id.
        status: 'labelled', 'no_objects' (no vehicle within range: no rows) or 'failed'.
        stage: For failures: 'sumo', 'ego' or 'planner'; else ''.
        error: For failures: the message; else ''.
        objects: Rows written.
        fallback: Whether any of its plans fell back to the emergency stop.
    """

    scenario_id: int
    status: str
    stage: str = ""
    error: str = ""
    objects: int = 0
    fallback: bool = False


@dataclass(frozen=True)
class UnitTiming:
    """Where a unit's time went [s].

    Attributes:
        sumo: Simulation (libsumo stepping and vehicle queries).
        sampling: Ego placement, object selection, scenario building.
        planning: Counterfactual labelling (planner calls and ADE).
        planning_qp: The part of planning spent in the planner's QP solver.
        table: Building the Arrow table.
        cpu: CPU time of the whole unit in its process (wall times above include waiting for
            a CPU on a busy machine; this does not).
        plans: Number of planner calls.
    """

    sumo: float = 0.0
    sampling: float = 0.0
    planning: float = 0.0
    planning_qp: float = 0.0
    table: float = 0.0
    cpu: float = 0.0
    plans: int = 0


@dataclass(frozen=True)
class UnitResult:
    """A finished unit, as the writer receives it.

    Attributes:
        unit: The unit.
        table: Its rows (SCHEMA).
        records: One per scenario, in scenario order.
        timing: Its time split.
        density: The run's density [veh/km^2].
        vehicles: The run's vehicle count.
        sumo_seed: SUMO's --seed.
    """

    unit: WorkUnit
    table: pa.Table
    records: tuple[ScenarioRecord, ...]
    timing: UnitTiming
    density: float
    vehicles: int
    sumo_seed: int

    def metadata(self) -> dict[str, Any]:
        """The JSON stored with the shard."""
        return {
            "unit": dataclasses.asdict(self.unit),
            "records": [dataclasses.asdict(r) for r in self.records],
            "timing": dataclasses.asdict(self.timing),
            "density_veh_per_km2": self.density,
            "vehicles": self.vehicles,
            "sumo_seed": self.sumo_seed,
        }


class _Rows:
    """Column lists of a unit's rows."""

    def __init__(self) -> None:
        self.columns: dict[str, list[Any]] = {name: [] for name in SCHEMA.names}

    def add_scenario(
        self,
        common: dict[str, Any],
        ego: EgoSample,
        snapshot: Snapshot,
        indices: np.ndarray,
        distances: np.ndarray,
        labels: Labels,
    ) -> None:
        n = indices.size
        scene = {
            **common,
            "junction_id": ego.junction_id,
            "junction_x": float(ego.junction_xy[0]),
            "junction_y": float(ego.junction_xy[1]),
            "ego_lane_id": ego.start.lane_id,
            "ego_route": list(ego.route),
            "ego_distance_to_junction_m": ego.distance_to_junction,
            "ego_x": ego.start.x,
            "ego_y": ego.start.y,
            "ego_heading": ego.start.heading,
            "ego_speed": ego.speed,
            "ego_length": ego.length,
            "ego_width": ego.width,
            "goal_x": ego.goal.x,
            "goal_y": ego.goal.y,
            "goal_lane_id": ego.goal.lane_id,
            "goal_distance_m": ego.goal_distance,
            "reference_status": labels.reference_status,
            "reference_status_remove": labels.full_status,
        }
        for key, value in scene.items():
            self.columns[key].extend([value] * n)
        c = self.columns
        for j, i in enumerate(indices):
            c["object_id"].append(snapshot.ids[i])
            c["obj_class"].append(snapshot.classes[i])
            c["obj_lane_id"].append(snapshot.lane_ids[i])
            for name, array in (
                ("obj_length", snapshot.length),
                ("obj_width", snapshot.width),
                ("obj_x", snapshot.x),
                ("obj_y", snapshot.y),
                ("obj_heading", snapshot.heading),
                ("obj_speed", snapshot.speed),
            ):
                c[name].append(float(array[i]))
            c["obj_distance_m"].append(float(distances[j]))
            c["obj_traj_dt_s"].append(snapshot.future_dt)
            c["obj_traj_x"].append(snapshot.future_xy[i, :, 0].tolist())
            c["obj_traj_y"].append(snapshot.future_xy[i, :, 1].tolist())
            c["obj_traj_valid"].append(snapshot.future_valid[i].tolist())
            c["obj_leaves_network"].append(not bool(snapshot.future_valid[i].all()))
            c["obj_decision"].append(labels.decisions[j])
            c["relevance"].append(float(labels.add[j]))
            c["relevance_remove"].append(float(labels.remove[j]))
            c["plan_status"].append(labels.add_status[j])
            c["plan_status_remove"].append(labels.remove_status[j])

    def table(self) -> pa.Table:
        return pa.table(self.columns, schema=SCHEMA)


def unit_seeds(seed: int, unit: int) -> tuple[float, int, np.random.Generator, np.random.Generator]:
    """A unit's density [veh/km^2] draw, SUMO seed, traffic and ego generators (module doc)."""
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(unit,)))
    u_density = float(rng.uniform())
    sumo_seed = int(rng.integers(_SUMO_SEED_LIMIT))
    traffic_rng, ego_rng = rng.spawn(2)
    return u_density, sumo_seed, traffic_rng, ego_rng


def run_unit(config: GenerateConfig, unit: WorkUnit) -> UnitResult:
    """Simulates one run, places an ego in each snapshot, labels its objects.

    Args:
        config: The dataset's configuration.
        unit: Which run.

    Returns:
        The unit's rows, records and timings; never raises for a per-scenario failure.
    """
    from counterfactual.traffic import TrafficError, simulate

    cpu_start = time.process_time()
    lane_map = load_map(config.map)
    edges = edge_graph(config.map)
    graph = road_graph(config.map)
    u_density, sumo_seed, traffic_rng, ego_rng = unit_seeds(config.seed, unit.index)
    low, high = config.traffic.density_range
    density = low + (high - low) * u_density
    vehicles = max(1, round(density * map_area_km2(lane_map)))
    rows = _Rows()
    records: list[ScenarioRecord] = []
    times: defaultdict[str, float] = defaultdict(float)
    plans = 0
    snapshots = simulate(
        resolve_map_path(config.map),
        edges,
        config.traffic,
        vehicles,
        sumo_seed,
        traffic_rng,
        unit.scenarios,
    )
    k = 0
    try:
        while k < unit.scenarios:
            scenario_id = unit.first_scenario + k
            t0 = time.perf_counter()
            snapshot = next(snapshots)
            t1 = time.perf_counter()
            times["sumo"] += t1 - t0
            k += 1
            try:
                ego = sample_ego(lane_map, config.map, snapshot, config.ego, ego_rng)
            except SamplingError as e:
                records.append(ScenarioRecord(scenario_id, "failed", "ego", str(e)))
                continue
            indices, distances = select_objects(graph, ego, snapshot, config.ego.object_range)
            scenario = build_scenario(config.map, ego, snapshot, indices)
            t2 = time.perf_counter()
            times["sampling"] += t2 - t1
            if not indices.size:
                records.append(ScenarioRecord(scenario_id, "no_objects"))
                continue
            try:
                labels = label(scenario, config=config.labels)
            except Exception as e:  # the planner's failure is this scenario's, not the run's
                times["planning"] += time.perf_counter() - t2
                records.append(
                    ScenarioRecord(scenario_id, "failed", "planner", f"{type(e).__name__}: {e}")
                )
                continue
            times["planning"] += time.perf_counter() - t2
            times["planning_qp"] += labels.solve_time_s
            plans += labels.plans
            statuses = (
                *labels.add_status,
                *labels.remove_status,
                labels.reference_status,
                labels.full_status,
            )
            common = {
                "scenario_id": scenario_id,
                "run_id": unit.index,
                "snapshot_index": k - 1,
                "sim_time_s": snapshot.time,
                "sumo_seed": sumo_seed,
                "map": config.map,
                "density_veh_per_km2": density,
                "vehicles_in_network": len(snapshot),
            }
            rows.add_scenario(common, ego, snapshot, indices, distances, labels)
            records.append(
                ScenarioRecord(
                    scenario_id,
                    "labelled",
                    objects=int(indices.size),
                    fallback="fallback" in statuses,
                )
            )
    except TrafficError as e:
        for j in range(len(records), unit.scenarios):
            records.append(ScenarioRecord(unit.first_scenario + j, "failed", "sumo", str(e)))
    finally:
        snapshots.close()
    t3 = time.perf_counter()
    table = rows.table()
    times["table"] += time.perf_counter() - t3
    timing = UnitTiming(
        sumo=times["sumo"],
        sampling=times["sampling"],
        planning=times["planning"],
        planning_qp=times["planning_qp"],
        table=times["table"],
        cpu=time.process_time() - cpu_start,
        plans=plans,
    )
    return UnitResult(unit, table, tuple(records), timing, density, vehicles, sumo_seed)


# ---------------------------------------------------------------------------------------------
# Executors


def local_executor(
    fn: Callable[[U], R], units: Sequence[U], workers: int
) -> Generator[R, None, None]:
    """In this process for one worker, else a pool of processes (spawned: each holds its own
    libsumo simulation); results in completion order. A worker that dies (a crash inside SUMO)
    stops the run with WorkerError; the same command then resumes it. Workers die with this
    process (processes.pool_worker_init) and ignore SIGINT: on Ctrl-C (or any early exit) this
    process kills them at once; every shard written so far is kept."""
    if workers <= 1 or len(units) <= 1:
        for unit in units:
            yield fn(unit)
        return
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed
    from concurrent.futures.process import BrokenProcessPool

    context = multiprocessing.get_context("spawn")
    before = set(multiprocessing.active_children())
    pool = ProcessPoolExecutor(
        min(workers, len(units)),
        mp_context=context,
        initializer=pool_worker_init,
        initargs=(os.getpid(),),
    )
    finished = False
    try:
        futures = [pool.submit(fn, unit) for unit in units]
        for future in as_completed(futures):
            yield future.result()
        finished = True
    except BrokenProcessPool as e:
        raise WorkerError(f"a worker process died ({e}); run again to resume") from None
    finally:
        if not finished:  # Ctrl-C, the generator closed early, an error: stop at once
            for worker in set(multiprocessing.active_children()) - before:
                worker.kill()
        pool.shutdown(wait=True, cancel_futures=True)


def _call(fn: Callable[[U], R], unit: U) -> R:
    return fn(unit)


def ray_executor(
    fn: Callable[[U], R],
    units: Sequence[U],
    workers: int,
    address: str | None,
) -> Generator[R, None, None]:
    """Ray tasks, one per unit (one CPU each), on a local Ray instance with `workers` CPUs or
    on the cluster at `address`; results in completion order."""
    try:
        import ray
    except ImportError:
        raise DatasetError(
            "--executor ray needs Ray: pip install -e '.[ray]' (ray>=2.9,<3)"
        ) from None
    import logging

    started = not ray.is_initialized()
    if started and address:
        _check_reachable(address)
    if started:
        options: dict[str, Any] = {"logging_level": logging.WARNING, "log_to_driver": False}
        try:
            if address:
                ray.init(address=address, **options)
            else:
                # "local": a new instance even when a cluster runs on this machine.
                ray.init(
                    address="local",
                    num_cpus=max(workers, 1),
                    include_dashboard=False,
                    **options,
                )
        except Exception as e:  # Ray raises ConnectionError, RuntimeError, ValueError, ...
            where = f"the Ray cluster at {address}" if address else "a local Ray instance"
            raise DatasetError(f"cannot start {where}: {type(e).__name__}: {e}") from None
    try:
        task: Any = ray.remote(num_cpus=1)(_call)
        fn_ref = ray.put(fn)
        pending = [task.remote(fn_ref, unit) for unit in units]
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            yield ray.get(done[0])
    finally:
        if started:
            ray.shutdown()


def _check_reachable(address: str, timeout_s: float = 5.0) -> None:
    """Fails fast on a cluster address nothing listens at (Ray itself retries for minutes).
    Addresses without a host:port ('auto', 'local') are left to Ray."""
    import socket

    host, sep, port = address.removeprefix("ray://").rpartition(":")
    if not sep or not port.isdigit() or not host:
        return
    try:
        socket.create_connection((host, int(port)), timeout=timeout_s).close()
    except OSError as e:
        raise DatasetError(f"cannot reach the Ray cluster at {address}: {e}") from None


# ---------------------------------------------------------------------------------------------
# The driver


def package_versions() -> dict[str, str | None]:
    """Versions of the packages the rows depend on (None: not installed)."""
    out: dict[str, str | None] = {"python": platform.python_version()}
    for name in (
        "relevance",
        "numpy",
        "scipy",
        "osqp",
        "ruckig",
        "pyarrow",
        "libsumo",
        "eclipse-sumo",
        "sumolib",
        "ray",
    ):
        try:
            out[name] = importlib.metadata.version(name)
        except importlib.metadata.PackageNotFoundError:
            out[name] = None
    return out


def _map_sha256(map_name: str) -> str:
    return hashlib.sha256(resolve_map_path(map_name).read_bytes()).hexdigest()


@functools.cache
def labeller_code_sha256() -> str:
    """SHA-256 of the source the labels depend on: every .py and .c file of the planner and
    counterfactual packages, by name and content (a resumed dataset must come from the same
    code: another planner gives other labels under the same configuration)."""
    import counterfactual
    import planner

    digest = hashlib.sha256()
    for package in (planner, counterfactual):
        root = Path(str(package.__file__)).resolve().parent
        files = sorted(p for p in root.rglob("*") if p.suffix in (".py", ".c") and p.is_file())
        for path in files:
            digest.update(f"{package.__name__}/{path.relative_to(root).as_posix()}\0".encode())
            digest.update(path.read_bytes())
            digest.update(b"\0")
    return digest.hexdigest()


def _identity(config: GenerateConfig) -> dict[str, Any]:
    """What must agree for a resumed run to continue an existing dataset."""
    return {
        "format": FORMAT_VERSION,
        "config": config.to_dict(),
        "map_sha256": _map_sha256(config.map),
        "code_sha256": labeller_code_sha256(),
    }


def _check_directory(out: Path, identity: dict[str, Any]) -> None:
    manifest = shards.manifest_path(out)
    if manifest.exists():
        existing = shards.read_json(manifest)
        old = {key: existing.get(key) for key in identity}
        if old["code_sha256"] != identity["code_sha256"] and old["config"] == identity["config"]:
            raise StaleDatasetError(
                f"{out} holds a dataset labelled by other planner or labeller code "
                "(code_sha256 differs); its labels would mix with this code's: use another --out"
            )
        if old != identity:
            differing = _first_difference(old, identity) or "format"
            raise DatasetError(
                f"{out} holds a dataset generated with another configuration "
                f"({differing} differs); use another --out or the same arguments"
            )
        return
    if out.exists() and any(out.iterdir()):
        raise DatasetError(f"{out} is not empty and holds no {shards.MANIFEST}")


def _first_difference(a: Any, b: Any, prefix: str = "") -> str | None:
    if isinstance(a, dict) and isinstance(b, dict):
        for key in sorted(set(a) | set(b)):
            found = _first_difference(a.get(key), b.get(key), f"{prefix}{key}.")
            if found:
                return found
        return None
    return None if a == b else prefix.rstrip(".")


class _Progress:
    """A tqdm bar on a terminal (scenarios/s, objects/s and ETA); nothing in CI or when piped."""

    def __init__(self, total: int, initial: int, enabled: bool | None) -> None:
        if enabled is None:
            enabled = sys.stderr.isatty() and not os.environ.get("CI")
        self.rows = 0
        self.bar: Any = None
        if enabled:
            from tqdm import tqdm

            self.bar = tqdm(
                total=total,
                initial=initial,
                unit="scenario",
                desc="generate",
                file=sys.stderr,
                dynamic_ncols=True,
                smoothing=0.1,
            )

    def update(self, scenarios: int, rows: int) -> None:
        if self.bar is None:
            return
        self.rows += rows
        self.bar.update(scenarios)
        elapsed = self.bar.format_dict.get("elapsed") or 0.0
        if elapsed > 0:
            self.bar.set_postfix_str(f"{self.rows / elapsed:.0f} objects/s", refresh=False)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def generate_dataset(
    config: GenerateConfig,
    out: str | Path,
    workers: int = 1,
    executor: ExecutorKind | str = ExecutorKind.LOCAL,
    ray_address: str | None = None,
    progress: bool | None = None,
) -> dict[str, Any]:
    """Generates (or resumes) a causal dataset.

    Args:
        config: What to generate; it alone determines the rows.
        out: The dataset directory; an existing one generated with the same config is resumed
            (units whose shard exists are skipped).
        workers: Parallel workers (processes for local; CPUs of a local Ray instance).
        executor: 'local' (a process pool) or 'ray'.
        ray_address: An existing Ray cluster (ray executor only); None starts a local one.
        progress: A progress bar on stderr; None = only on a terminal outside CI.

    Returns:
        The final manifest (also written to out/_manifest.json).

    Raises:
        DatasetError: out holds another dataset or is not a dataset directory; Ray is missing.
        planner.lanemap.MapError: the map does not exist.
        counterfactual.config.ConfigError: config.ego.junction is not a junction of the map an
            ego can approach.
    """
    started = time.perf_counter()
    kind = ExecutorKind(executor)
    root = Path(out)
    ego_junctions(load_map(config.map), config.map, config.ego)  # a junction egos can approach
    identity = _identity(config)
    _check_directory(root, identity)
    root.mkdir(parents=True, exist_ok=True)
    manifest_path = root / shards.MANIFEST
    legacy = shards.manifest_path(root)
    if legacy != manifest_path:  # a dataset written before the rename: resumed under the new name
        os.replace(legacy, manifest_path)
    previous = shards.read_json(manifest_path) if manifest_path.exists() else {}
    shards.remove_temporaries(root)
    units = work_units(config)
    records, damaged = verified_shards(root, _shard_records(previous))
    done = {shards.shard_unit(Path(name)) for name in records}
    todo = [u for u in units if u.index not in done]
    if todo or not previous:
        _write_progress(manifest_path, identity, records)
    bar = _Progress(config.scenarios, sum(u.scenarios for u in units if u.index in done), progress)
    fn = functools.partial(run_unit, config)
    results = (
        local_executor(fn, todo, workers)
        if kind is ExecutorKind.LOCAL
        else ray_executor(fn, todo, workers, ray_address)
    )
    write_s = 0.0
    try:
        for result in results:
            t0 = time.perf_counter()
            path = shards.shard_path(root, result.unit.index)
            shards.write_shard(path, result.table, result.metadata())
            records[path.name] = shard_record(path)
            _write_progress(manifest_path, identity, records)
            write_s += time.perf_counter() - t0
            bar.update(result.unit.scenarios, result.table.num_rows)
    finally:
        bar.close()
        results.close()
    manifest = {
        **identity,
        "status": "complete",
        **summarise(root, units),
        "versions": package_versions(),
        "last_invocation": {
            "executor": kind.value,
            "workers": workers,
            "units_run": len(todo),
            "units_resumed": len(units) - len(todo),
            "wall_s": time.perf_counter() - started,
            "write_s": write_s,
            "damaged_shards_regenerated": damaged,
        },
        SHARDS_KEY: dict(sorted(records.items())),
    }
    shards.write_json(manifest_path, manifest)
    return manifest


def _shard_records(manifest: dict[str, Any]) -> dict[str, Any]:
    records = manifest.get(SHARDS_KEY)
    return dict(records) if isinstance(records, dict) else {}


def _write_progress(path: Path, identity: dict[str, Any], records: dict[str, Any]) -> None:
    """The manifest of a run under way: its identity and the record of every shard written
    (files.py: what a resume verifies)."""
    progress = {**identity, "status": "incomplete", SHARDS_KEY: dict(sorted(records.items()))}
    shards.write_json(path, progress)


def summarise(root: Path, units: Sequence[WorkUnit]) -> dict[str, Any]:
    """Counts, failures and summed timings over all shards of a dataset."""
    records: list[dict[str, Any]] = []
    timing: defaultdict[str, float] = defaultdict(float)
    densities = []
    for unit in units:
        meta = shards.read_shard_metadata(shards.shard_path(root, unit.index))
        records.extend(meta["records"])
        for key, value in meta["timing"].items():
            timing[key] += value
        densities.append(meta["density_veh_per_km2"])
    status = Counter(r["status"] for r in records)
    failed = [r for r in records if r["status"] == "failed"]
    labelled = [r for r in records if r["status"] == "labelled"]
    rows = sum(r["objects"] for r in records)
    return {
        "counts": {
            "units": len(units),
            "scenarios": len(records),
            "labelled": status["labelled"],
            "no_objects": status["no_objects"],
            "failed": status["failed"],
            "failed_by_stage": dict(Counter(r["stage"] for r in failed)),
            "with_fallback": sum(1 for r in labelled if r["fallback"]),
            "rows": rows,
            "objects_per_labelled_scenario": rows / len(labelled) if labelled else 0.0,
            "plans": int(timing["plans"]),
        },
        "density_veh_per_km2": {
            "min": min(densities, default=0.0),
            "max": max(densities, default=0.0),
        },
        "failures": [
            {"scenario_id": r["scenario_id"], "stage": r["stage"], "error": r["error"]}
            for r in failed
        ],
        "timing_s": {k: v for k, v in timing.items() if k != "plans"},
    }


def scenarios_from_table(table: pa.Table) -> Iterator[tuple[int, Scenario]]:
    """The planner scenarios a dataset's rows were labelled on, one per scenario_id in row
    order (objects in row order): the rows hold everything needed to recompute the labels.

    Args:
        table: Rows with SCHEMA (e.g. read_dataset(DIR)), grouped by scenario.

    Yields:
        (scenario_id, scenario).
    """
    columns = table.to_pydict()
    ids = columns["scenario_id"]
    start = 0
    while start < len(ids):
        end = start
        while end < len(ids) and ids[end] == ids[start]:
            end += 1
        rows = range(start, end)
        c = columns
        n = end - start
        traj = np.stack(
            [np.stack([c["obj_traj_x"][i], c["obj_traj_y"][i]], axis=-1) for i in rows]
        ).reshape(n, -1, 2)
        objects = ObjectTracks(
            ids=tuple(c["object_id"][i] for i in rows),
            classes=tuple(c["obj_class"][i] for i in rows),
            length=np.array([c["obj_length"][i] for i in rows]),
            width=np.array([c["obj_width"][i] for i in rows]),
            x=np.array([c["obj_x"][i] for i in rows]),
            y=np.array([c["obj_y"][i] for i in rows]),
            heading=np.array([c["obj_heading"][i] for i in rows]),
            speed=np.array([c["obj_speed"][i] for i in rows]),
            traj_dt=np.array([c["obj_traj_dt_s"][i] for i in rows]),
            traj=traj,
            valid=np.array([c["obj_traj_valid"][i] for i in rows], dtype=bool).reshape(n, -1),
        )
        ego = EgoState(
            x=c["ego_x"][start],
            y=c["ego_y"][start],
            heading=c["ego_heading"][start],
            speed=c["ego_speed"][start],
            goal_x=c["goal_x"][start],
            goal_y=c["goal_y"][start],
            length=c["ego_length"][start],
            width=c["ego_width"][start],
        )
        yield int(ids[start]), Scenario(map=c["map"][start], ego=ego, objects=objects)
        start = end
