"""The built-in map's known geometry (maps/town01_t), for building scenes by hand: tests,
benchmarks and examples.

The junction centre is (0, 0); lane centres: southbound x = -2, northbound x = +2, eastbound
(the stem) y = -2, westbound y = +2. Headings [rad]: 0 = +x, counter-clockwise.
"""

from __future__ import annotations

import math
from collections.abc import Callable

SOUTH, NORTH, EAST, WEST = -math.pi / 2, math.pi / 2, 0.0, math.pi
Point = tuple[float, float]

# Approach lanes: the lane-centre point at distance u [m] before the junction centre, the
# heading, and a goal on each exit the lane leads to.
APPROACHES: dict[str, tuple[Callable[[float], Point], float, list[Point]]] = {
    "top": (lambda u: (-2.0, u), SOUTH, [(-2.0, -250.0), (-250.0, 2.0)]),
    "bottom": (lambda u: (2.0, -u), NORTH, [(2.0, 250.0), (-250.0, 2.0)]),
    "left": (lambda u: (-u, -2.0), EAST, [(2.0, 250.0), (-2.0, -250.0)]),
}
# Exit lanes: the lane-centre point at distance u [m] after the junction centre, the heading.
EXITS: dict[str, tuple[Callable[[float], Point], float]] = {
    "top_out": (lambda u: (2.0, u), NORTH),
    "bottom_out": (lambda u: (-2.0, -u), SOUTH),
    "left_out": (lambda u: (-u, 2.0), WEST),
}
