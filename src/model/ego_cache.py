"""What a per-frame prediction reuses from the frames before: the ego's route and reference.

A perception stack asks for every frame's relevance; between frames the objects change, the
ego's route to its goal and (while the ego holds its state) its free plan do not. An
:class:`EgoCache` keeps, in least-recently-used order and bounded in size:

- the junction the features are centred on (from the ego's route: one route search), keyed by
  the loaded map, the ego's position and heading, its goal, and the junction asked for;
- the ego's route and reference plan in the empty scene (:class:`model.features.EgoMotion`,
  the extended features' only planner call), keyed by the loaded map, the whole ego state
  (position, heading, speed, size, goal) and the junction.

Each key holds every input its value is computed from (routing and planning are pure
functions of them on a loaded map), compared exactly, so a cached value is the value a new
computation would give: the cache can make a prediction faster, never different.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from collections.abc import Callable
from typing import Any, TypeVar

import numpy as np

from planner import EgoState
from planner.lanemap import load_map

DEFAULT_SIZE = 64  # entries of each kind: egos (or ego states) held at once

_V = TypeVar("_V")


class _LRU:
    """A bounded least-recently-used mapping; thread-safe."""

    def __init__(self, size: int) -> None:
        if size < 0:
            raise ValueError(f"cache size must be >= 0, got {size}")
        self.size = size
        self._items: OrderedDict[tuple[Any, ...], Any] = OrderedDict()
        self._lock = threading.Lock()
        self.hits = 0
        self.misses = 0

    def get(self, key: tuple[Any, ...], compute: Callable[[], _V]) -> _V:
        with self._lock:
            if key in self._items:
                self._items.move_to_end(key)
                self.hits += 1
                return self._items[key]
            self.misses += 1
        value = compute()  # outside the lock: an error is raised, never cached
        if self.size:
            with self._lock:
                self._items[key] = value
                while len(self._items) > self.size:
                    self._items.popitem(last=False)
        return value

    def __len__(self) -> int:
        return len(self._items)

    def clear(self) -> None:
        with self._lock:
            self._items.clear()
            self.hits = self.misses = 0


def _route_key(map_name: str, ego: EgoState, junction: str | None) -> tuple[Any, ...]:
    """Every input of the route search (the map as loaded: one object per file, compared by
    identity; ego position and heading; goal) and the junction asked for."""
    lane_map = load_map(map_name)
    return (lane_map, map_name, ego.x, ego.y, ego.heading, ego.goal_x, ego.goal_y, junction)


def _state_key(map_name: str, ego: EgoState, junction: str) -> tuple[Any, ...]:
    """Every input of the empty-scene plan (the map as loaded, the whole ego state) and the
    junction."""
    state = (ego.x, ego.y, ego.heading, ego.speed, ego.goal_x, ego.goal_y, ego.length, ego.width)
    return (load_map(map_name), map_name, *state, ego.acceleration, junction)


class EgoCache:
    """The ego's approached junction and reference plan of the latest egos (module doc).

    Args:
        size: Entries of each kind held at once; 0 keeps nothing (every call computes).
    """

    def __init__(self, size: int = DEFAULT_SIZE) -> None:
        self._junctions = _LRU(size)
        self._motions = _LRU(size)

    def junction(
        self, map_name: str, ego: EgoState, junction: str | None = None
    ) -> tuple[str, np.ndarray]:
        """model.features.select_junction of the ego on the map, cached.

        Returns:
            (junction id, its centre (2,) [m], read-only).

        Raises:
            planner.route.RouteError, model.features.FeatureError: as select_junction (never
                cached: the next call searches again).
        """
        from model.features import select_junction

        def compute() -> tuple[str, np.ndarray]:
            found, centre = select_junction(load_map(map_name), ego, junction)
            centre = np.array(centre, dtype=float)
            centre.setflags(write=False)
            return found, centre

        return self._junctions.get(_route_key(map_name, ego, junction), compute)

    def motion(self, map_name: str, ego: EgoState, junction: str) -> Any:
        """model.features.ego_motion of one ego (its route and free plan), cached.

        Returns:
            The EgoMotion of one scene (read it, never write it).
        """
        from model.features import ego_motion

        def compute() -> Any:
            return ego_motion(map_name, [ego], [junction])

        return self._motions.get(_state_key(map_name, ego, junction), compute)

    def stats(self) -> dict[str, int]:
        """Hits, misses and entries of each kind."""
        out: dict[str, int] = {}
        for name, lru in (("junction", self._junctions), ("motion", self._motions)):
            out |= {f"{name}_hits": lru.hits, f"{name}_misses": lru.misses}
            out[f"{name}_entries"] = len(lru)
        return out

    def clear(self) -> None:
        """Forgets every entry."""
        self._junctions.clear()
        self._motions.clear()
