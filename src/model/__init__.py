"""model: learned relevance of surrounding objects (the paper's Section III.B and III.C).

from model import RelevanceModel
model = RelevanceModel.load("artifacts/model")
model.predict(scenario)          # {object id: predicted relevance [m]}
model.predict_features(X)        # (N,) from an (N, F) feature matrix: the batch form

Command lines: `python -m model.train`, `python -m model.evaluate`, `python -m model.heatmap`,
`python -m model.demo` (`make demo`), `python -m model.reproduce` (`make reproduce`); see
docs/model.md. Only this package imports lightgbm.
"""

from model.config import FeatureConfig, FeatureSet, HeatmapConfig, LightGBMConfig, TrainConfig
from model.data import DataError, LabelledData, grouped_split, load_data
from model.features import PAPER_FEATURES, FeatureError, ObjectRows, compute_features, feature_names
from model.inference import ModelError, RelevanceModel, compile_model

__all__ = [
    "PAPER_FEATURES",
    "DataError",
    "FeatureConfig",
    "FeatureError",
    "FeatureSet",
    "HeatmapConfig",
    "LabelledData",
    "LightGBMConfig",
    "ModelError",
    "ObjectRows",
    "RelevanceModel",
    "TrainConfig",
    "compile_model",
    "compute_features",
    "feature_names",
    "grouped_split",
    "load_data",
]
