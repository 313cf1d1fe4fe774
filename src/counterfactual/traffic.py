"""SUMO traffic through libsumo: the only module of the project that imports libsumo or traci.

One simulation run (:func:`simulate`):

1. SUMO starts on the map's .net.xml with ``--seed`` (the run's SUMO seed), no teleports, and the
   vehicle type of config.VehicleType (no driver imperfection, no speed deviation).
2. The network is filled with the run's vehicle count at once: each vehicle gets a random route
   (a random walk over the edges from a start edge drawn with probability proportional to its
   length, counterfactual.network.EdgeGraph.random_route), inserted at a free random position of
   its first edge (SUMO's ``departPos="random_free"``) at the largest safe speed. On the
   built-in map a route starting on an incoming arm is one of the junction's six movements; one
   starting on an outgoing arm leaves the network at its dead end.
3. Every sample period (0.5 s) the count is topped up: as many vehicles as are missing (pending
   insertions counted) are added at the network's entries (edges no route reaches), on random
   routes, so that every movement keeps being driven.
4. Warm-up: until at least TrafficConfig.warmup_min has passed and the count is reached, or
   TrafficConfig.warmup_max. The first snapshot is taken then, one every snapshot_interval
   after it.
5. Every sample period the states of all vehicles go into a rolling buffer of the last
   future_steps + 1 samples (10 s). A snapshot at time t is emitted once the run has reached
   t + 10 s: its vehicles' futures are read from the buffer, no extra simulation. A vehicle that
   has left the network (the end of its route) holds its last position, marked invalid.

SUMO gives a vehicle's front-bumper position and its angle in degrees clockwise from north; here
they become the box centre and a heading in radians (0 = +x, counter-clockwise):
h = radians(90 - angle), centre = front - (length / 2) (cos h, sin h).

The only randomness is the run's numpy Generator (routes, start edges) and SUMO's own RNG, seeded
with ``--seed`` (departPos="random_free"); with sigma = 0 and speedDev = 0 nothing else in SUMO
draws random numbers, so a run is a deterministic function of its two seeds.

libsumo holds one simulation per process: runs in one process are sequential, and each run
closes SUMO when it ends, fails or is abandoned.
"""

from __future__ import annotations

import contextlib
import io
import math
from collections import deque
from collections.abc import Generator, Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from counterfactual.config import TrafficConfig, VehicleType
from counterfactual.network import EdgeGraph
from counterfactual.snapshot import Snapshot

# libsumo prints a warning about the installed pyarrow version on import (harmless: we do not
# use SUMO's Parquet output).
with contextlib.redirect_stdout(io.StringIO()):
    import libsumo

_SUMO_ERRORS: tuple[type[Exception], ...] = (libsumo.TraCIException, libsumo.FatalTraCIError)
_EPS = 1.0e-6


class TrafficError(RuntimeError):
    """SUMO failed (a bad option, a broken network, an error during the run)."""


def sumo_version() -> str:
    """The libsumo version."""
    return str(getattr(libsumo, "__version__", "unknown"))


def sumo_command(net_path: Path, config: TrafficConfig, seed: int) -> list[str]:
    """The SUMO command line of a run."""
    return [
        "sumo",
        "--net-file",
        str(net_path),
        "--step-length",
        repr(config.step_length),
        "--seed",
        str(seed),
        "--time-to-teleport",
        "-1",
        "--collision.action",
        "warn",
        "--no-step-log",
        "true",
        "--no-warnings",
        "true",
        "--duration-log.disable",
        "true",
        *config.extra_sumo_args,
    ]


def simulate(
    net_path: Path,
    edges: EdgeGraph,
    config: TrafficConfig,
    vehicles: int,
    seed: int,
    rng: np.random.Generator,
    snapshots: int,
) -> Generator[Snapshot, None, None]:
    """Runs one simulation and yields its snapshots (module docstring).

    Args:
        net_path: The map's SUMO network.
        edges: Its edge graph (counterfactual.network.edge_graph).
        config: Traffic parameters.
        vehicles: Vehicle count to reach and keep.
        seed: SUMO's seed (--seed), in [0, 2^31).
        rng: Routes and start edges.
        snapshots: Number of snapshots to take.

    Yields:
        Snapshots in time order.

    Raises:
        TrafficError: when SUMO fails; SUMO is closed again.
    """
    config.validate()
    try:
        libsumo.start(sumo_command(net_path, config, seed))
    except _SUMO_ERRORS as e:
        raise TrafficError(f"SUMO did not start: {e}") from e
    try:
        run = _Run(edges, config, rng, vehicles)
        yield from run.snapshots(snapshots)
    except _SUMO_ERRORS as e:
        raise TrafficError(f"SUMO failed at t = {_time():.1f} s: {e}") from e
    finally:
        with contextlib.suppress(*_SUMO_ERRORS):
            libsumo.close()


def _time() -> float:
    with contextlib.suppress(*_SUMO_ERRORS):
        return float(libsumo.simulation.getTime())
    return math.nan


def _add_vehicle_type(vtype: VehicleType) -> None:
    """Defines the run's vehicle type (config.VehicleType, the one documented place)."""
    vt = libsumo.vehicletype
    vt.copy("DEFAULT_VEHTYPE", vtype.id)
    vt.setVehicleClass(vtype.id, vtype.vehicle_class)
    vt.setLength(vtype.id, vtype.length)
    vt.setWidth(vtype.id, vtype.width)
    vt.setMinGap(vtype.id, vtype.min_gap)
    vt.setMaxSpeed(vtype.id, vtype.max_speed)
    vt.setAccel(vtype.id, vtype.accel)
    vt.setDecel(vtype.id, vtype.decel)
    vt.setEmergencyDecel(vtype.id, vtype.emergency_decel)
    vt.setTau(vtype.id, vtype.tau)
    vt.setImperfection(vtype.id, vtype.sigma)
    vt.setSpeedFactor(vtype.id, vtype.speed_factor)
    vt.setSpeedDeviation(vtype.id, vtype.speed_dev)


@dataclass(frozen=True)
class _Sample:
    """All vehicles at one time (centres, radians), N vehicles."""

    time: float
    ids: tuple[str, ...]
    lane_ids: tuple[str, ...]
    lane_s: np.ndarray  # (N,) [m]
    x: np.ndarray  # (N,) [m]
    y: np.ndarray  # (N,) [m]
    heading: np.ndarray  # (N,) [rad]
    speed: np.ndarray  # (N,) [m/s]
    length: np.ndarray  # (N,) [m]
    width: np.ndarray  # (N,) [m]
    row: dict[str, int]


class _Run:
    """The state of one running simulation."""

    def __init__(
        self, edges: EdgeGraph, config: TrafficConfig, rng: np.random.Generator, target: int
    ) -> None:
        self.edges = edges
        self.config = config
        self.rng = rng
        self.target = target
        self.added = 0
        self.sizes: dict[str, tuple[float, float]] = {}
        self.weights = edges.length / edges.length.sum()
        _add_vehicle_type(config.vehicle)

    def add(self, start: str, depart_pos: str) -> None:
        route = self.edges.random_route(start, self.rng, self.config.max_route_length)
        name = f"v{self.added}"
        self.added += 1
        libsumo.route.add(f"r_{name}", list(route))
        libsumo.vehicle.add(
            name,
            f"r_{name}",
            typeID=self.config.vehicle.id,
            departLane="best",
            departPos=depart_pos,
            departSpeed="max",
        )

    def fill(self) -> None:
        """All vehicles at once, anywhere on the network."""
        for _ in range(self.target):
            start = self.edges.edges[int(self.rng.choice(len(self.edges.edges), p=self.weights))]
            self.add(start, "random_free")

    def top_up(self) -> None:
        """The missing vehicles at the network's entries."""
        missing = self.target - libsumo.vehicle.getIDCount()
        missing -= len(libsumo.simulation.getPendingVehicles())
        sources = self.edges.sources
        for _ in range(max(missing, 0)):
            if sources:
                self.add(sources[int(self.rng.integers(len(sources)))], "base")
            else:
                start = self.edges.edges[
                    int(self.rng.choice(len(self.edges.edges), p=self.weights))
                ]
                self.add(start, "random_free")

    def advance(self) -> None:
        """One sample period of simulation, then the top-up."""
        for _ in range(self.config.steps_per_sample):
            libsumo.simulationStep()
        self.top_up()

    def sample(self) -> _Sample:
        v = libsumo.vehicle
        ids = tuple(v.getIDList())
        n = len(ids)
        front = np.empty((n, 2))
        angle = np.empty(n)
        speed = np.empty(n)
        lane_pos = np.empty(n)
        size = np.empty((n, 2))
        lanes = []
        for i, vid in enumerate(ids):
            front[i] = v.getPosition(vid)
            angle[i] = v.getAngle(vid)
            speed[i] = v.getSpeed(vid)
            lane_pos[i] = v.getLanePosition(vid)
            lanes.append(v.getLaneID(vid))
            if vid not in self.sizes:
                self.sizes[vid] = (v.getLength(vid), v.getWidth(vid))
            size[i] = self.sizes[vid]
        heading = np.radians(90.0 - angle)
        heading = (heading + math.pi) % (2.0 * math.pi) - math.pi
        half = 0.5 * size[:, 0]
        return _Sample(
            time=float(libsumo.simulation.getTime()),
            ids=ids,
            lane_ids=tuple(lanes),
            lane_s=lane_pos - half,
            x=front[:, 0] - half * np.cos(heading),
            y=front[:, 1] - half * np.sin(heading),
            heading=heading,
            speed=np.maximum(speed, 0.0),
            length=size[:, 0].copy(),
            width=size[:, 1].copy(),
            row={vid: i for i, vid in enumerate(ids)},
        )

    def warm_up(self) -> None:
        """Until warmup_min has passed and the count is reached, or warmup_max."""
        cfg = self.config
        self.fill()
        while True:
            self.advance()
            t = float(libsumo.simulation.getTime())
            reached = libsumo.vehicle.getIDCount() >= self.target
            if (t >= cfg.warmup_min - _EPS and reached) or t >= cfg.warmup_max - _EPS:
                return

    def snapshots(self, count: int) -> Iterator[Snapshot]:
        cfg = self.config
        self.warm_up()
        buffer: deque[_Sample] = deque(maxlen=cfg.future_steps + 1)
        buffer.append(self.sample())
        index, emitted = 0, 0
        while emitted < count:
            if index == emitted * cfg.samples_per_snapshot + cfg.future_steps:
                yield self.snapshot(buffer)
                emitted += 1
                continue
            self.advance()
            buffer.append(self.sample())
            index += 1

    def snapshot(self, buffer: deque[_Sample]) -> Snapshot:
        """The oldest sample of a full buffer with its futures from the rest."""
        now = buffer[0]
        n, k = len(now.ids), len(buffer) - 1
        future = np.empty((n, k, 2))
        valid = np.zeros((n, k), dtype=bool)
        last = np.stack([now.x, now.y], axis=-1)
        alive = np.ones(n, dtype=bool)
        for j in range(k):
            later = buffer[j + 1]
            rows = np.array([later.row.get(vid, -1) for vid in now.ids], dtype=int)
            alive &= rows >= 0
            here = np.where(alive)[0]
            last[here, 0] = later.x[rows[here]]
            last[here, 1] = later.y[rows[here]]
            future[:, j] = last
            valid[:, j] = alive
        return Snapshot(
            time=now.time,
            ids=now.ids,
            classes=(self.config.vehicle.object_class,) * n,
            lane_ids=now.lane_ids,
            lane_s=now.lane_s,
            x=now.x,
            y=now.y,
            heading=now.heading,
            speed=now.speed,
            length=now.length,
            width=now.width,
            future_dt=self.config.sample_period,
            future_xy=future,
            future_valid=valid,
        )
