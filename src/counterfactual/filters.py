"""Which perceived objects the planner is given: the filters of the closed-loop and open-loop
evaluations (pure, on top of the planner, the labeller and the relevance model).

A filter is written NAME or NAME:VALUE:

- ``all``: every perceived object (the reference);
- ``model:TAU``: the objects whose predicted relevance (model.RelevanceModel) exceeds TAU [m];
- ``topk:K``: the K objects of highest predicted relevance (ties in the scene's order);
- ``distance:R``: the objects whose centre lies within R [m] (Euclidean) of the ego's centre;
  ``distance:match`` (closed_loop's command line) is R chosen so that it keeps, on average over
  the scenes of the model's dataset, as many objects as ``model:TAU`` (matching_radius; the
  TAU of the first model filter given, else 0.1);
- ``oracle:TAU``: the objects whose exact add-one relevance (counterfactual.labels, computed
  on the spot from the same predicted scene) exceeds TAU [m].

``model`` and ``topk`` need a model directory; the others do not.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from enum import StrEnum
from typing import TYPE_CHECKING

import numpy as np

from counterfactual.config import ConfigError, LabelConfig, Mode
from counterfactual.labels import label
from planner.scenario import Scenario

if TYPE_CHECKING:
    from model.inference import RelevanceModel


class FilterKind(StrEnum):
    """The filters (module docstring)."""

    ALL = "all"
    MODEL = "model"
    TOPK = "topk"
    DISTANCE = "distance"
    ORACLE = "oracle"


_NEEDS_VALUE = {FilterKind.MODEL, FilterKind.TOPK, FilterKind.DISTANCE, FilterKind.ORACLE}


@dataclass(frozen=True)
class FilterSpec:
    """A parsed filter.

    Attributes:
        kind: Which filter.
        value: TAU [m], K (an integer) or R [m]; 0 for `all`.
    """

    kind: FilterKind
    value: float = 0.0

    @property
    def name(self) -> str:
        """The canonical text, e.g. 'model:0.1', 'topk:3', 'all'."""
        if self.kind is FilterKind.ALL:
            return "all"
        if self.kind is FilterKind.TOPK:
            return f"topk:{int(self.value)}"
        return f"{self.kind.value}:{self.value:g}"

    @property
    def slug(self) -> str:
        """The name as a file-name part ('model-0.1')."""
        return self.name.replace(":", "-")

    @property
    def needs_model(self) -> bool:
        """Whether the filter predicts relevance with a model."""
        return self.kind in (FilterKind.MODEL, FilterKind.TOPK)


def parse_filter(text: str) -> FilterSpec:
    """A filter from its text (module docstring).

    Raises:
        ConfigError: an unknown name, a missing or bad value (K must be an integer >= 0, R
            and TAU finite, R >= 0).
    """
    name, sep, raw = text.strip().partition(":")
    try:
        kind = FilterKind(name)
    except ValueError:
        choices = ", ".join(k.value for k in FilterKind)
        raise ConfigError(f"unknown filter {text!r} (one of {choices}, e.g. model:0.1)") from None
    if kind is FilterKind.ALL:
        if sep:
            raise ConfigError(f"filter 'all' takes no value, got {text!r}")
        return FilterSpec(kind)
    if kind in _NEEDS_VALUE and not raw:
        raise ConfigError(f"filter {name!r} needs a value, e.g. {name}:{_EXAMPLE[kind]}")
    try:
        value = float(raw)
    except ValueError:
        raise ConfigError(f"filter {text!r}: {raw!r} is not a number") from None
    if not np.isfinite(value):
        raise ConfigError(f"filter {text!r}: the value must be finite")
    if kind is FilterKind.TOPK and (value < 0 or value != int(value)):
        raise ConfigError(f"filter {text!r}: K must be an integer >= 0")
    if kind is FilterKind.DISTANCE and value < 0:
        raise ConfigError(f"filter {text!r}: R must be >= 0")
    return FilterSpec(kind, value)


_EXAMPLE = {
    FilterKind.MODEL: "0.1",
    FilterKind.TOPK: "3",
    FilterKind.DISTANCE: "30",
    FilterKind.ORACLE: "0.1",
}


@dataclass(frozen=True)
class FilterContext:
    """What the filters need besides the scene.

    Attributes:
        model: The relevance model (model and topk filters), else None.
        junction: Id of the junction the model's features are centred on (the episode's).
        labels: The labeller's configuration (the oracle; its planner is the one that drives).
    """

    model: RelevanceModel | None = None
    junction: str | None = None
    labels: LabelConfig = field(default_factory=LabelConfig)


@dataclass(frozen=True)
class Selection:
    """What a filter kept of N objects.

    Attributes:
        keep: (M,) indices of the kept objects, ascending.
        scores: (N,) the relevance each object was judged by [m] (predicted, exact, or the
            distance for `distance`); NaN for `all`.
        time_s: Wall time the filter took [s] (model inference, online labels).
    """

    keep: np.ndarray
    scores: np.ndarray
    time_s: float


def select(spec: FilterSpec, scenario: Scenario, context: FilterContext) -> Selection:
    """The objects of `scenario` that the filter keeps.

    Raises:
        ConfigError: a model or topk filter without a model.
    """
    start = time.perf_counter()
    objects = scenario.objects
    n = len(objects)
    if spec.kind is FilterKind.ALL or n == 0:
        return Selection(np.arange(n), np.full(n, np.nan), time.perf_counter() - start)
    if spec.kind is FilterKind.DISTANCE:
        ego = scenario.ego
        scores = np.hypot(objects.x - ego.x, objects.y - ego.y)
        keep = np.flatnonzero(scores <= spec.value)
        return Selection(keep, scores, time.perf_counter() - start)
    if spec.kind is FilterKind.ORACLE:
        labels = label(scenario, modes=(Mode.ADD,), config=context.labels)
        scores = np.asarray(labels.add, dtype=float)
        return Selection(np.flatnonzero(scores > spec.value), scores, time.perf_counter() - start)
    if context.model is None:
        raise ConfigError(f"filter {spec.name} needs a model (--model DIR)")
    predicted = context.model.predict(scenario, junction=context.junction)
    scores = np.array([predicted[oid] for oid in objects.ids], dtype=float)
    if spec.kind is FilterKind.MODEL:
        keep = np.flatnonzero(scores > spec.value)
    else:
        order = np.argsort(-scores, kind="stable")
        keep = np.sort(order[: int(spec.value)])
    return Selection(keep, scores, time.perf_counter() - start)


MATCH = "match"  # distance:match, resolved by matching_radius
MATCH_SCENES = 500  # scenes of the model's dataset the radius is matched on


def matching_radius(counts: np.ndarray, distances: list[np.ndarray], step: float = 1.0) -> float:
    """The least radius R [m] on a `step` grid whose mean number of objects within R of the
    ego, over scenes, reaches the mean of `counts` (the objects another filter keeps per
    scene).

    Args:
        counts: (S,) objects kept per scene by the filter to match.
        distances: S arrays of the scene's objects' centre distances from the ego [m].
        step: Resolution of R [m].

    Returns:
        R [m]; 0 when the filter keeps nothing on average.
    """
    target = float(np.mean(counts)) if len(counts) else 0.0
    if target <= 0.0:
        return 0.0
    every = np.sort(np.concatenate(distances)) if distances else np.zeros(0)
    # mean count within R = (objects within R over all scenes) / S: the k-th smallest distance,
    # k = ceil(target * S), is the least R that reaches the target.
    k = int(np.ceil(target * len(distances) - 1e-9))
    if k > every.size:
        raise ConfigError(f"no radius keeps {target:.2f} objects per scene on average")
    return float(np.ceil(every[k - 1] / step) * step)
