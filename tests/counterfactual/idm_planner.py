"""A planner of our own for the labeller: constant speed along the ego's lane route, slowing
behind a lead by the Intelligent Driver Model (docs/counterfactual.md shows this file)."""

from dataclasses import dataclass

import numpy as np

from planner import Scenario
from planner.lanemap import load_map
from planner.predict import along_route


@dataclass(frozen=True)
class Points:
    x: np.ndarray  # (50,) ego centre x [m] at t = 0.1, ..., 5.0 s
    y: np.ndarray  # (50,) ego centre y [m]


@dataclass(frozen=True)
class IDMPlan:
    trajectory: Points
    status: str = "ok"


@dataclass(frozen=True)
class IDMPlanner:
    """The IDM (Treiber, Hennecke and Helbing 2000; a, b, T, s0 of their Table 1) with the
    ego's own speed as the desired one: a = a_max (1 - (v / v0)^4 - (s* / gap)^2),
    s* = s0 + v T + v dv / (2 sqrt(a_max b)). A lead is the nearest object ahead whose centre
    is within lane_half_width of the route."""

    a_max: float = 0.73  # [m/s^2]
    b: float = 1.67  # comfortable deceleration [m/s^2]
    headway: float = 1.6  # T [s]
    s0: float = 2.0  # standstill gap [m]
    max_decel: float = 9.0  # [m/s^2] (SUMO's emergency deceleration)
    lane_half_width: float = 1.5  # [m]

    def plan(self, scenario: Scenario) -> IDMPlan:
        ego, objects = scenario.ego, scenario.objects
        ahead = along_route(
            load_map(scenario.map), ego.xy, ego.heading, ego.goal_xy, speed=1.0, grid=(0.5, 400)
        )  # the route every 0.5 m, 200 m
        route = np.vstack([ego.xy, ahead])  # (R, 2) [m]
        arc = np.r_[0.0, np.cumsum(np.hypot(*np.diff(route, axis=0).T))]  # (R,) [m]
        points = objects.positions_at(0.1 * np.arange(51))  # (N, 51, 2) at t = 0..5 s
        dist = np.linalg.norm(points[:, :, None] - route, axis=-1)  # (N, 51, R)
        s_obj, in_lane = arc[dist.argmin(-1)], dist.min(-1) < self.lane_half_width
        half = (ego.length + objects.length) / 2.0
        s, v, v0, travelled = 0.0, ego.speed, max(ego.speed, 0.1), []
        for k in range(50):
            accel = 1.0 - (v / v0) ** 4
            leads = np.flatnonzero(in_lane[:, k] & (s_obj[:, k] > s))
            if leads.size:
                n = leads[np.argmin(s_obj[leads, k])]
                gap = max(s_obj[n, k] - s - half[n], 0.1)
                dv = v - (s_obj[n, k + 1] - s_obj[n, k]) / 0.1
                s_star = self.s0 + v * self.headway + v * dv / (2 * np.sqrt(self.a_max * self.b))
                accel -= (max(s_star, 0.0) / gap) ** 2
            v_next = max(v + max(self.a_max * accel, -self.max_decel) * 0.1, 0.0)
            s, v = s + 0.05 * (v + v_next), v_next
            travelled.append(s)
        x, y = (np.interp(travelled, arc, route[:, i]) for i in (0, 1))
        return IDMPlan(Points(x, y))
