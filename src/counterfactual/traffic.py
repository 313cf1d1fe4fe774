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
from counterfactual.snapshot import Snapshot, VehicleStates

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


# ---------------------------------------------------------------------------------------------
# Closed loop: the simulation stepped one SUMO step at a time, with the ego as a SUMO vehicle
# (counterfactual.closed_loop). Everything it hands out is numpy and frozen dataclasses.

EGO_ID = "ego"
EGO_TYPE = "ego_car"


@dataclass(frozen=True)
class ScriptedVehicle:
    """A vehicle placed by hand (tests and hand-made scenes) instead of random traffic.

    Attributes:
        id: Its SUMO id.
        route: The edges it drives.
        depart_pos: Front-bumper position on the first edge's lane 0 [m].
        depart_speed: [m/s].
    """

    id: str
    route: tuple[str, ...]
    depart_pos: float
    depart_speed: float


@dataclass(frozen=True)
class EgoVehicle:
    """The ego as SUMO sees it.

    Attributes:
        route: The normal edges of its planned route.
        lane_index: Index of its start lane within the first edge.
        length: Box length [m].
        width: Box width [m].
    """

    route: tuple[str, ...]
    lane_index: int
    length: float
    width: float


def _sumo_pose(x: float, y: float, heading: float, length: float) -> tuple[float, float, float]:
    """A box centre (x, y) [m] and heading [rad] as SUMO's front bumper and compass angle
    [deg] (the inverse of the conversion in the module docstring)."""
    fx = x + 0.5 * length * math.cos(heading)
    fy = y + 0.5 * length * math.sin(heading)
    return fx, fy, (90.0 - math.degrees(heading)) % 360.0


class LiveTraffic:
    """One simulation run stepped by hand, with the ego as a SUMO vehicle that the other
    vehicles see and react to (a context manager: SUMO is closed on exit).

    Random traffic as `simulate` makes it (fill, top-up at the entries every sample period,
    warm-up), or none and only `scripted` vehicles. The ego is moved by `move_ego`
    (libsumo's moveToXY onto its route, its speed set, SUMO's own safety checks and lane
    changes off), so its position is the planner's.
    """

    def __init__(
        self,
        net_path: Path,
        edges: EdgeGraph,
        config: TrafficConfig,
        vehicles: int,
        seed: int,
        rng: np.random.Generator,
    ) -> None:
        config.validate()
        self.net_path = net_path
        self.edges = edges
        self.config = config
        self.vehicles = vehicles
        self.seed = seed
        self.rng = rng
        self.steps = 0
        self.ego: EgoVehicle | None = None
        self._run: _Run | None = None

    def __enter__(self) -> LiveTraffic:
        try:
            libsumo.start(sumo_command(self.net_path, self.config, self.seed))
        except _SUMO_ERRORS as e:
            raise TrafficError(f"SUMO did not start: {e}") from e
        try:
            self._run = _Run(self.edges, self.config, self.rng, self.vehicles)
        except _SUMO_ERRORS as e:
            self.close()
            raise TrafficError(f"SUMO failed at set-up: {e}") from e
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Closes SUMO (again: harmless)."""
        with contextlib.suppress(*_SUMO_ERRORS):
            libsumo.close()

    @property
    def run(self) -> _Run:
        if self._run is None:
            raise TrafficError("the simulation is not running (use LiveTraffic as a context)")
        return self._run

    def warm_up(self) -> None:
        """Random traffic: fill and warm up as `simulate` does (nothing with 0 vehicles but
        one sample period)."""
        try:
            self.run.warm_up()
        except _SUMO_ERRORS as e:
            raise TrafficError(f"SUMO failed at t = {_time():.1f} s: {e}") from e

    def add_scripted(self, vehicles: tuple[ScriptedVehicle, ...]) -> None:
        """Adds hand-placed vehicles (inserted at the next step)."""
        run = self.run
        try:
            for v in vehicles:
                libsumo.route.add(f"r_{v.id}", list(v.route))
                libsumo.vehicle.add(
                    v.id,
                    f"r_{v.id}",
                    typeID=run.config.vehicle.id,
                    departLane="0",
                    departPos=repr(v.depart_pos),
                    departSpeed=repr(v.depart_speed),
                )
        except _SUMO_ERRORS as e:
            raise TrafficError(f"SUMO refused a scripted vehicle: {e}") from e

    def insert_ego(self, ego: EgoVehicle) -> None:
        """Adds the ego on its route; its first `move_ego` places it."""
        vt = libsumo.vehicletype
        try:
            vt.copy(self.config.vehicle.id, EGO_TYPE)
            vt.setLength(EGO_TYPE, ego.length)
            vt.setWidth(EGO_TYPE, ego.width)
            libsumo.route.add(f"r_{EGO_ID}", list(ego.route))
            libsumo.vehicle.add(
                EGO_ID,
                f"r_{EGO_ID}",
                typeID=EGO_TYPE,
                departLane=str(ego.lane_index),
                departPos="0",
                departSpeed="0",
            )
            libsumo.vehicle.setSpeedMode(EGO_ID, 0)
            libsumo.vehicle.setLaneChangeMode(EGO_ID, 0)
        except _SUMO_ERRORS as e:
            raise TrafficError(f"SUMO refused the ego: {e}") from e
        self.ego = ego

    def move_ego(self, x: float, y: float, heading: float, speed: float) -> None:
        """Places the ego's box centre at (x, y) [m] with heading [rad] and speed [m/s] at the
        next step (onto its route: keepRoute=1)."""
        if self.ego is None:
            raise TrafficError("move_ego before insert_ego")
        fx, fy, angle = _sumo_pose(x, y, heading, self.ego.length)
        try:
            libsumo.vehicle.moveToXY(EGO_ID, "", -1, fx, fy, angle, keepRoute=1)
            libsumo.vehicle.setSpeed(EGO_ID, max(speed, 0.0))
        except _SUMO_ERRORS as e:
            raise TrafficError(f"SUMO could not move the ego at t = {_time():.1f} s: {e}") from e

    def step(self) -> None:
        """One SUMO step (TrafficConfig.step_length); the random traffic is topped up at every
        sample period."""
        try:
            libsumo.simulationStep()
            self.steps += 1
            if self.steps % self.config.steps_per_sample == 0:
                self.run.top_up()
        except _SUMO_ERRORS as e:
            raise TrafficError(f"SUMO failed at t = {_time():.1f} s: {e}") from e

    def states(self) -> VehicleStates:
        """Every vehicle but the ego now."""
        try:
            sample = self.run.sample()
            v = libsumo.vehicle
            keep = [i for i, vid in enumerate(sample.ids) if vid != EGO_ID]
            ahead = []
            for i in keep:
                vid = sample.ids[i]
                route = v.getRoute(vid)
                ahead.append(tuple(route[v.getRouteIndex(vid) + 1 :]))
        except _SUMO_ERRORS as e:
            raise TrafficError(f"SUMO failed at t = {_time():.1f} s: {e}") from e
        idx = np.array(keep, dtype=int)
        return VehicleStates(
            time=sample.time,
            ids=tuple(sample.ids[i] for i in keep),
            lane_ids=tuple(sample.lane_ids[i] for i in keep),
            lane_s=sample.lane_s[idx],
            x=sample.x[idx],
            y=sample.y[idx],
            heading=sample.heading[idx],
            speed=sample.speed[idx],
            length=sample.length[idx],
            width=sample.width[idx],
            route_ahead=tuple(ahead),
        )

    def ego_in_network(self) -> bool:
        """Whether SUMO has the ego on the road."""
        try:
            return EGO_ID in libsumo.vehicle.getIDList()
        except _SUMO_ERRORS as e:
            raise TrafficError(f"SUMO failed at t = {_time():.1f} s: {e}") from e
