"""counterfactual: counterfactual relevance labels and the causal dataset.

from counterfactual import relevance
relevance(scenario, mode="add")  # {object id: ADE [m]}: the paper's add-one relevance
relevance(scenario, planner=my_planner)  # any object with plan(scenario) -> PlanLike

Generation (SUMO traffic, sampled egos, Parquet shards): counterfactual.dataset and
`python -m counterfactual.generate`; see docs/counterfactual.md.
"""

from counterfactual.config import (
    ConfigError,
    EgoConfig,
    ExecutorKind,
    GenerateConfig,
    LabelConfig,
    Mode,
    TrafficConfig,
    VehicleType,
)
from counterfactual.labels import (
    DefaultPlanner,
    Labels,
    PlanLike,
    Planner,
    TrajectoryLike,
    ade,
    label,
    relevance,
)
from counterfactual.shards import DatasetError, read_dataset

__all__ = [
    "ConfigError",
    "DatasetError",
    "DefaultPlanner",
    "EgoConfig",
    "ExecutorKind",
    "GenerateConfig",
    "LabelConfig",
    "Labels",
    "Mode",
    "PlanLike",
    "Planner",
    "TrafficConfig",
    "TrajectoryLike",
    "VehicleType",
    "ade",
    "label",
    "read_dataset",
    "relevance",
]
