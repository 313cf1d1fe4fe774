"""counterfactual: counterfactual relevance labels and the causal dataset.

from counterfactual import relevance
relevance(scenario, mode="add")  # {object id: ADE [m]}: the paper's add-one relevance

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
from counterfactual.labels import Labels, ade, label, relevance
from counterfactual.shards import DatasetError, read_dataset

__all__ = [
    "ConfigError",
    "DatasetError",
    "EgoConfig",
    "ExecutorKind",
    "GenerateConfig",
    "LabelConfig",
    "Labels",
    "Mode",
    "TrafficConfig",
    "VehicleType",
    "ade",
    "label",
    "read_dataset",
    "relevance",
]
