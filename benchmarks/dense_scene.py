"""A dense 20-object scene on town01_t for the planner and labeller benchmarks."""

from __future__ import annotations

import numpy as np

from planner import Scenario
from planner.lanemap import load_map
from planner.predict import along_route, ego_dict, object_dict
from planner.town01_t import APPROACHES, EXITS, SOUTH


def dense_scene(count: int = 20, seed: int = 3) -> Scenario:
    """The ego 60 m north of the junction at 12 m/s going straight south, with `count` cars on
    every lane (the ego's own lane only well ahead of it), predicted along their lanes."""
    rng = np.random.default_rng(seed)
    lane_map = load_map("town01_t")
    slots = [("top", 150.0), ("top", 190.0)]  # behind the ego
    slots += [(k, u) for k in ("bottom", "left") for u in (12.0, 40.0, 75.0, 110.0, 150.0)]
    slots += [(k, u) for k in EXITS for u in (15.0, 45.0, 80.0)]
    slots += [("top", 20.0)]
    objects = []
    for i, (lane, u) in enumerate(slots[:count]):
        speed = float(rng.uniform(3.0, 13.0))
        if lane in APPROACHES:
            at, heading, exits = APPROACHES[lane]
            goal = exits[i % 2]
        else:
            at, heading = EXITS[lane]
            goal = at(260.0)
        x, y = at(u)
        pts = along_route(lane_map, (x, y), heading, goal, speed)
        objects.append(object_dict(f"o{i}", x, y, heading, speed, pts))
    ego = ego_dict(-2.0, 60.0, SOUTH, 12.0, (-2.0, -250.0))
    return Scenario.from_dict({"map": "town01_t", "ego": ego, "objects": objects})
