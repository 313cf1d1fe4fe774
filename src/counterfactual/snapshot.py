"""The traffic at one moment of a simulation run, with every vehicle's ground-truth future."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Snapshot:
    """All vehicles in the network at one time; N vehicles, K future points.

    Positions are box centres, headings radians (0 = +x, counter-clockwise): traffic.py has
    already converted SUMO's front-bumper positions and compass angles.

    Attributes:
        time: Simulation time [s].
        ids: (N,) vehicle ids.
        classes: (N,) object classes.
        lane_ids: (N,) the lane each vehicle is on (SUMO lane id, internal lanes included).
        lane_s: (N,) the centre's arc length along that lane [m]: SUMO's front-bumper lane
            position minus half the length (< 0 just after the front entered the lane).
        x: (N,) centre x [m].
        y: (N,) centre y [m].
        heading: (N,) [rad].
        speed: (N,) [m/s] >= 0.
        length: (N,) [m].
        width: (N,) [m].
        future_dt: Step of the future points [s].
        future_xy: (N, K, 2) centre positions at time + (k + 1) future_dt [m], read from the
            same run continuing past `time`.
        future_valid: (N, K) False from the step at which a vehicle had left the network;
            there future_xy holds its last position.
    """

    time: float
    ids: tuple[str, ...]
    classes: tuple[str, ...]
    lane_ids: tuple[str, ...]
    lane_s: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    speed: np.ndarray
    length: np.ndarray
    width: np.ndarray
    future_dt: float
    future_xy: np.ndarray
    future_valid: np.ndarray

    def __len__(self) -> int:
        return len(self.ids)

    def validate(self) -> None:
        """Raises ValueError when the arrays' shapes disagree."""
        n = len(self.ids)
        for name in ("lane_s", "x", "y", "heading", "speed", "length", "width"):
            if getattr(self, name).shape != (n,):
                raise ValueError(f"Snapshot.{name} must have shape ({n},)")
        if len(self.classes) != n or len(self.lane_ids) != n:
            raise ValueError("Snapshot.classes and lane_ids must have one entry per vehicle")
        if self.future_xy.ndim != 3 or self.future_xy.shape[0] != n:
            raise ValueError(f"Snapshot.future_xy must have shape ({n}, K, 2)")
        if self.future_valid.shape != self.future_xy.shape[:2]:
            raise ValueError("Snapshot.future_valid must have shape (N, K)")


@dataclass(frozen=True)
class VehicleStates:
    """The SUMO vehicles but the ego at one time (centres, radians), N vehicles.

    Attributes:
        time: Simulation time [s].
        ids: (N,) vehicle ids.
        lane_ids: (N,) the lane each is on (internal lanes included).
        lane_s: (N,) the centre's arc length along that lane [m] (front position minus half the
            length: < 0 just after the front entered the lane).
        x: (N,) centre x [m].
        y: (N,) centre y [m].
        heading: (N,) [rad], 0 = +x, counter-clockwise.
        speed: (N,) [m/s] >= 0.
        length: (N,) [m].
        width: (N,) [m].
        route_ahead: (N,) the edges of each vehicle's route after the one it is on (or, on an
            internal lane, after the one it came from).
    """

    time: float
    ids: tuple[str, ...]
    lane_ids: tuple[str, ...]
    lane_s: np.ndarray
    x: np.ndarray
    y: np.ndarray
    heading: np.ndarray
    speed: np.ndarray
    length: np.ndarray
    width: np.ndarray
    route_ahead: tuple[tuple[str, ...], ...]

    def __len__(self) -> int:
        return len(self.ids)

    def snapshot(self, object_class: str) -> Snapshot:
        """These states as a Snapshot without futures (K = 0), for ego sampling."""
        n = len(self.ids)
        return Snapshot(
            time=self.time,
            ids=self.ids,
            classes=(object_class,) * n,
            lane_ids=self.lane_ids,
            lane_s=self.lane_s,
            x=self.x,
            y=self.y,
            heading=self.heading,
            speed=self.speed,
            length=self.length,
            width=self.width,
            future_dt=0.5,
            future_xy=np.zeros((n, 0, 2)),
            future_valid=np.zeros((n, 0), dtype=bool),
        )
