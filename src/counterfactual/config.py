"""Configuration of the counterfactual labeller and the dataset generator.

One frozen dataclass per component, nested in :class:`GenerateConfig`. Every physical field
carries its unit; every default names its source (the paper, its released data, the issue that
specified it, or SUMO's own default).

The SUMO vehicle type of all traffic lives in one place, :class:`VehicleType`.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from planner.config import PlannerConfig


class ConfigError(ValueError):
    """An invalid generator or labeller configuration. The message is one line."""


class Mode(StrEnum):
    """Which counterfactual the relevance of an object is measured by.

    ADD: the paper's add-one counterfactual: the empty scene against the scene with only this
        object (eq. 2).
    REMOVE: the removal baseline of earlier work: all objects against all but this one.
    """

    ADD = "add"
    REMOVE = "remove"


class ExecutorKind(StrEnum):
    """Where the generator's work units run."""

    LOCAL = "local"
    RAY = "ray"


@dataclass(frozen=True)
class VehicleType:
    """The SUMO vehicle type of all traffic: the paper's single object type, a passenger car.

    The car-following model is SUMO's default, Krauss. Driver imperfection and the per-vehicle
    speed deviation are off, so that a simulation is a deterministic function of its seed and a
    replay is exact (docs/counterfactual.md, "Seeding").

    Attributes:
        id: SUMO vType id.
        vehicle_class: SUMO vClass; the lanes must allow it.
        object_class: The object class written to scenarios and the dataset.
        length: Box length [m] (the paper: a 5.0 x 2.1 m car).
        width: Box width [m].
        min_gap: Gap to the leader at standstill [m] (SUMO default).
        max_speed: The vehicle's own top speed [m/s] (SUMO default 200 km/h; the lanes' speed
            limit binds first).
        accel: Maximum acceleration [m/s^2] (SUMO default for passenger cars).
        decel: Comfortable deceleration [m/s^2] > 0 (SUMO default).
        emergency_decel: Maximum deceleration [m/s^2] > 0 (SUMO default).
        tau: Desired time headway [s] (SUMO default).
        sigma: Krauss driver imperfection in [0, 1]; 0 = deterministic (SUMO default 0.5).
        speed_factor: Multiplier of the lane speed limit a driver aims for (SUMO default 1.0).
        speed_dev: Standard deviation of the per-vehicle speed factor; 0 = all drivers alike
            (SUMO default 0.1).
    """

    id: str = "car"
    vehicle_class: str = "passenger"
    object_class: str = "vehicle"
    length: float = 5.0
    width: float = 2.1
    min_gap: float = 2.5
    max_speed: float = 55.56
    accel: float = 2.6
    decel: float = 4.5
    emergency_decel: float = 9.0
    tau: float = 1.0
    sigma: float = 0.0
    speed_factor: float = 1.0
    speed_dev: float = 0.0

    def validate(self) -> None:
        """Raises ConfigError on non-positive sizes or limits."""
        positive = {
            "length": self.length,
            "width": self.width,
            "max_speed": self.max_speed,
            "accel": self.accel,
            "decel": self.decel,
            "emergency_decel": self.emergency_decel,
            "tau": self.tau,
            "speed_factor": self.speed_factor,
        }
        for name, value in positive.items():
            if not (math.isfinite(value) and value > 0.0):
                raise ConfigError(f"traffic.vehicle.{name} must be > 0, got {value}")
        if not 0.0 <= self.sigma <= 1.0:
            raise ConfigError(f"traffic.vehicle.sigma must be in [0, 1], got {self.sigma}")
        if self.min_gap < 0.0 or self.speed_dev < 0.0:
            raise ConfigError("traffic.vehicle.min_gap and speed_dev must be >= 0")


@dataclass(frozen=True)
class TrafficConfig:
    """The SUMO traffic of one simulation run.

    Attributes:
        vehicle: The vehicle type of all traffic.
        density_range: (low, high) traffic density [veh/km^2], drawn uniformly once per run
            (the paper: 50 to 400). The area is the map's bounding box (docs/counterfactual.md).
        step_length: SUMO's simulation step [s].
        sample_period: Period at which vehicle states are recorded [s]; also the step of the
            ground-truth predicted trajectories (the paper's released data: 0.5 s).
        future_steps: Points of each predicted trajectory (20 x 0.5 s = 10 s).
        warmup_min: Warm-up of at least this long [s], so that queues and gaps form.
        warmup_max: The warm-up ends at the latest here [s] even if the density is not reached
            (the count reached is recorded).
        snapshot_interval: Time between the snapshots of one run [s]; a multiple of
            sample_period.
        max_route_length: Random routes stop growing beyond this length [m] (they end at a
            dead end first on maps that have them).
        extra_sumo_args: Further SUMO command-line options, appended last.
    """

    vehicle: VehicleType = field(default_factory=VehicleType)
    density_range: tuple[float, float] = (50.0, 400.0)
    step_length: float = 0.1
    sample_period: float = 0.5
    future_steps: int = 20
    warmup_min: float = 30.0
    warmup_max: float = 300.0
    snapshot_interval: float = 5.0
    max_route_length: float = 2000.0
    extra_sumo_args: tuple[str, ...] = ()

    @property
    def future_horizon(self) -> float:
        """Length of the ground-truth predicted trajectories [s]."""
        return self.sample_period * self.future_steps

    @property
    def steps_per_sample(self) -> int:
        """SUMO steps between two recorded samples."""
        return round(self.sample_period / self.step_length)

    @property
    def samples_per_snapshot(self) -> int:
        """Recorded samples between two snapshots."""
        return round(self.snapshot_interval / self.sample_period)

    def validate(self) -> None:
        """Raises ConfigError when the time grid is inconsistent or a range is empty."""
        self.vehicle.validate()
        low, high = self.density_range
        if not (0.0 < low <= high and math.isfinite(high)):
            raise ConfigError(f"traffic.density_range must be 0 < low <= high, got {low, high}")
        if self.step_length <= 0.0 or self.sample_period <= 0.0 or self.snapshot_interval <= 0.0:
            raise ConfigError("traffic: step_length, sample_period, snapshot_interval must be > 0")
        if not _is_multiple(self.sample_period, self.step_length):
            raise ConfigError("traffic.sample_period must be a multiple of step_length")
        if not _is_multiple(self.snapshot_interval, self.sample_period):
            raise ConfigError("traffic.snapshot_interval must be a multiple of sample_period")
        if self.future_steps < 1:
            raise ConfigError("traffic.future_steps must be >= 1")
        if not 0.0 <= self.warmup_min <= self.warmup_max:
            raise ConfigError("traffic: need 0 <= warmup_min <= warmup_max")
        if self.max_route_length <= 0.0:
            raise ConfigError("traffic.max_route_length must be > 0")


@dataclass(frozen=True)
class EgoConfig:
    """How the ego is placed in a snapshot (the paper and its released data).

    The ego is not a SUMO vehicle: traffic does not see it.

    Attributes:
        junction: Id of the junction every ego approaches (e.g. '278', the paper's T on CARLA's
            Town01); None: a junction drawn uniformly per scenario among those an ego can
            approach (the paper's one junction on the built-in map). Checked against the map
            when a dataset is generated.
        distance_range: (low, high) driving distance [m] from the ego's centre to the junction
            centre, drawn uniformly (the paper's data: 15 to 50 m).
        goal_distance_range: (low, high) driving distance [m] from the ego to its goal along a
            random route, drawn uniformly; low is the paper's D_goal = 200 m.
        object_range: Vehicles within this road distance [m] of the ego are the scenario's
            objects (the paper's D_max = 300 m).
        length: Ego box length [m].
        width: Ego box width [m].
        clearance: A sampled ego whose box comes closer than this [m], lengthwise, to a
            vehicle's box in the same lane is drawn again (the ego does not sit on a car).
        headway: [s] A sampled ego is also drawn again where a vehicle in its lane is closer
            than clearance plus this many seconds at the speed of the one behind (the ego's to
            a car ahead, the car's to one behind). 0 (the dataset's, as the paper's
            data places its egos): no such check. The closed loop uses 1 s, so that an
            episode does not start where no plan avoids the car ahead or the car behind cannot
            avoid the ego (counterfactual.closed_loop).
        max_attempts: Draws per snapshot before the scenario is recorded as failed.
        attempts_per_lane: Position draws on one drawn lane before another lane is drawn: a
            lane is redrawn only when it has no room, so that lanes with queues (the stem's
            stop line) are not under-represented.
    """

    junction: str | None = None
    distance_range: tuple[float, float] = (15.0, 50.0)
    goal_distance_range: tuple[float, float] = (200.0, 250.0)
    object_range: float = 300.0
    length: float = 5.0
    width: float = 2.1
    clearance: float = 1.0
    headway: float = 0.0
    max_attempts: int = 200
    attempts_per_lane: int = 20

    def validate(self) -> None:
        """Raises ConfigError on empty ranges, non-positive sizes or an empty junction id."""
        if self.junction is not None and (
            not isinstance(self.junction, str) or not self.junction.strip()
        ):
            raise ConfigError(f"ego.junction must be a non-empty id, got {self.junction!r}")
        for name, (low, high) in (
            ("distance_range", self.distance_range),
            ("goal_distance_range", self.goal_distance_range),
        ):
            if not (0.0 <= low <= high and math.isfinite(high)):
                raise ConfigError(f"ego.{name} must be 0 <= low <= high, got {low, high}")
        if self.object_range <= 0.0 or self.length <= 0.0 or self.width <= 0.0:
            raise ConfigError("ego: object_range, length and width must be > 0")
        if self.clearance < 0.0 or self.max_attempts < 1 or self.attempts_per_lane < 1:
            raise ConfigError(
                "ego: need clearance >= 0, max_attempts >= 1 and attempts_per_lane >= 1"
            )
        if not (math.isfinite(self.headway) and self.headway >= 0.0):
            raise ConfigError(f"ego.headway must be >= 0 s, got {self.headway}")


@dataclass(frozen=True)
class LabelConfig:
    """The counterfactual labeller.

    Attributes:
        planner: The planner's configuration.
        prune: Skip the counterfactual plans of objects the planner ignores in the full scene
            (their plans are provably the reference plans: see counterfactual.labels). The
            labels are bit-identical either way; a test proves it.
    """

    planner: PlannerConfig = field(default_factory=PlannerConfig)
    prune: bool = True


# Bounds of a dataset's size: 10 million scenarios is 1,000 times the paper's experiment (its
# work units and manifest fit in memory); a run holds all of its rows until its shard is written.
MAX_SCENARIOS = 10_000_000
MAX_SCENARIOS_PER_RUN = 10_000


@dataclass(frozen=True)
class GenerateConfig:
    """A whole causal dataset. Everything here determines the rows; how the work is run
    (workers, executor) does not and is not part of it.

    Attributes:
        map: Map name under maps/ or a path to a SUMO .net.xml.
        scenarios: Number of scenarios (snapshots), failed ones included; at most
            MAX_SCENARIOS.
        seed: Seed of the whole dataset.
        scenarios_per_run: Snapshots taken from one simulation run; a run is one work unit
            and one shard; at most MAX_SCENARIOS_PER_RUN.
        traffic: The SUMO traffic.
        ego: The ego's placement.
        labels: The labeller.
    """

    map: str = "town01_t"
    scenarios: int = 100
    seed: int = 0
    scenarios_per_run: int = 25
    traffic: TrafficConfig = field(default_factory=TrafficConfig)
    ego: EgoConfig = field(default_factory=EgoConfig)
    labels: LabelConfig = field(default_factory=LabelConfig)

    def __post_init__(self) -> None:
        if not 1 <= self.scenarios <= MAX_SCENARIOS:
            raise ConfigError(f"scenarios must be in [1, {MAX_SCENARIOS}], got {self.scenarios}")
        if not 1 <= self.scenarios_per_run <= MAX_SCENARIOS_PER_RUN:
            raise ConfigError(
                f"scenarios_per_run must be in [1, {MAX_SCENARIOS_PER_RUN}], "
                f"got {self.scenarios_per_run}"
            )
        if self.seed < 0:
            raise ConfigError(f"seed must be >= 0, got {self.seed}")
        self.traffic.validate()
        self.ego.validate()

    @property
    def runs(self) -> int:
        """Number of simulation runs (work units)."""
        return -(-self.scenarios // self.scenarios_per_run)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict of every field (tuples become lists)."""
        return _jsonable(dataclasses.asdict(self))


def _is_multiple(value: float, step: float) -> bool:
    ratio = value / step
    return abs(ratio - round(ratio)) < 1.0e-9 and round(ratio) >= 1


def _jsonable(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    return value
