"""Configuration of the relevance model: features, training, inference and heatmaps.

One frozen dataclass per component; every physical field carries its unit; every default names
its source (the paper, the planner's configuration, or the issue that specified it).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum


class FeatureSet(StrEnum):
    """Which encoding of an (ego, object) pair the model sees.

    PAPER: the paper's 12 polar, junction-centred features (the authors' released columns).
    EXTENDED: the paper's features plus ours: route-relative (Frenet) coordinates of the object
        along the ego's path at several horizons, gaps to the ego's free plan, the conflict
        with the ego's corridor and its timing, and the ego's route movement (docs/model.md).
    """

    PAPER = "paper"
    EXTENDED = "extended"


@dataclass(frozen=True)
class FeatureConfig:
    """Feature extraction.

    Attributes:
        horizons: Times [s] at which the extended set samples the object's predicted
            trajectory (0 = its current position; the dataset's trajectories reach 10 s).
        lateral_margin: Extra lateral clearance [m] around the ego's box that counts as its
            corridor (the planner's ObstacleConfig.lateral_margin, 0.3 m).
        never_time: Stand-in [s] for "never" (no conflict, the ego never reaches a point);
            beyond every horizon.
        far_distance: Stand-in [m] for gaps that do not exist (no conflict).
        arm_probe_distance: Distance [m] from a junction's centre at which its arms' directions
            are measured along the lanes that touch it.
    """

    horizons: tuple[float, ...] = (0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0)
    lateral_margin: float = 0.3
    never_time: float = 20.0
    far_distance: float = 500.0
    arm_probe_distance: float = 20.0


@dataclass(frozen=True)
class LightGBMConfig:
    """LightGBM regression on the relevance [m] (the paper's configuration by default).

    Attributes:
        num_leaves: Leaves per tree (the paper: 75).
        learning_rate: Shrinkage (the paper: 0.05).
        max_depth: Tree depth limit (the paper: 19).
        lambda_l2: L2 regularisation of leaf values (the paper: 1.7).
        min_data_in_leaf: Minimum rows per leaf (LightGBM's default).
        feature_fraction: Share of features tried per tree (LightGBM's default 1.0).
        bagging_fraction: Share of rows per tree (LightGBM's default 1.0: no bagging).
        bagging_freq: Bagging every k iterations (0: off).
        early_stopping_rounds: Stop when the validation RMSE has not improved for this many
            rounds (the paper: 50).
        max_rounds: At most this many trees: the latency of a prediction grows with the tree
            count (docs/model.md, "Inference").
        num_threads: LightGBM threads of a fit. One: on these shared 2-core machines two
            OpenMP threads fitted the paper's features on 10,000 scenarios in 5 s when the
            machine was quiet but in 350-670 s while another process kept a core busy (each
            barrier waits for a descheduled thread); one thread took 11 s, same trees.
    """

    num_leaves: int = 75
    learning_rate: float = 0.05
    max_depth: int = 19
    lambda_l2: float = 1.7
    min_data_in_leaf: int = 20
    feature_fraction: float = 1.0
    bagging_fraction: float = 1.0
    bagging_freq: int = 0
    early_stopping_rounds: int = 50
    max_rounds: int = 600
    num_threads: int = 1

    def params(self, seed: int) -> dict[str, object]:
        """LightGBM's parameter dict (RMSE objective and metric, deterministic)."""
        return {
            "objective": "regression",
            "metric": "rmse",
            "num_leaves": self.num_leaves,
            "learning_rate": self.learning_rate,
            "max_depth": self.max_depth,
            "lambda_l2": self.lambda_l2,
            "min_data_in_leaf": self.min_data_in_leaf,
            "feature_fraction": self.feature_fraction,
            "bagging_fraction": self.bagging_fraction,
            "bagging_freq": self.bagging_freq,
            "num_threads": self.num_threads,
            "seed": seed,
            "deterministic": True,
            "force_row_wise": True,
            "verbose": -1,
        }


@dataclass(frozen=True)
class TrainConfig:
    """The training protocol.

    Attributes:
        feature_set: Which features.
        features: Feature extraction.
        lightgbm: The regressor.
        test_fraction: Share of scenarios held out for the test (the paper's 80/20 split).
        validation_fraction: Share of the training scenarios used for early stopping (kept
            apart from the test scenarios).
        seed: Seed of the split, of LightGBM and of the search.
        search_trials: Trials of the Bayesian hyperparameter search (optuna TPE); 0 = the
            configuration as given.
        relevant_threshold: A prediction above this [m] counts as "relevant" for the F1 score
            (labels: relevant = ADE > 0, as in the paper).
    """

    feature_set: FeatureSet = FeatureSet.PAPER
    features: FeatureConfig = field(default_factory=FeatureConfig)
    lightgbm: LightGBMConfig = field(default_factory=LightGBMConfig)
    test_fraction: float = 0.2
    validation_fraction: float = 0.1
    seed: int = 0
    search_trials: int = 0
    relevant_threshold: float = 0.05


@dataclass(frozen=True)
class HeatmapConfig:
    """Relevance heatmaps: hypothetical objects in every road cell.

    Attributes:
        cell: Cell size [m] (the paper: 2 m).
        half_extent: The grid covers the square of this half-size [m] around the heatmap's
            junction (the one the ego approaches unless one is named).
        speeds: Speeds [m/s] of the hypothetical objects (capped at each lane's limit).
        length: Hypothetical objects' box length [m] (the paper's single car).
        width: Box width [m].
        horizon_steps: Points of each predicted trajectory.
        dt: Step of the predicted trajectories [s] (as the dataset's).
        route_length: Movements are followed this far [m] from each cell.
        ego_clearance: A hypothetical object whose box comes closer than this [m], lengthwise,
            to the ego's box at t = 0 is left out: the dataset never starts an ego that close
            to a car (counterfactual EgoConfig.clearance, the same rule), so the model knows
            nothing of it. Cells left without any object are NaN.
    """

    cell: float = 2.0
    half_extent: float = 80.0
    speeds: tuple[float, ...] = (0.0, 5.0, 10.0, 13.89)
    length: float = 5.0
    width: float = 2.1
    horizon_steps: int = 20
    dt: float = 0.5
    route_length: float = 200.0
    ego_clearance: float = 1.0
