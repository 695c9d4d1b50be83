"""The metrics of Table 1 (Sec. 7): Root, Stab, Fool, FD, Parts, and novelty (ours).

One file per idea: ``root.py`` (contact path to the ground), ``stability.py`` (pybullet push test),
``pointnet.py`` + ``classifiers.py`` (the PointNets behind Fool and FD), ``frechet.py`` (FD),
``novelty.py`` (new structures, mixed sources), ``table.py`` (a whole row), ``rows.py`` (a
method's row), ``nearest.py`` (nearest dataset shape, Fig. 8), ``paper.py`` (the paper's Table 1).
``python -m spsm.evaluation`` retrains the shipped classifier and prints the ground-truth row.
"""

from ..geometry import chamfer
from .classifiers import (
    CATEGORY_CHECKPOINT,
    Classifier,
    PointNetConfig,
    load_category_classifier,
    train_category_classifier,
    train_realism_classifier,
    train_realism_classifiers,
    write_category_classifier,
)
from .frechet import frechet_distance
from .nearest import Neighbour, distance_matrix, nearest_shapes
from .novelty import multi_source, novelty, structure_key
from .paper import PAPER_TABLE1, PAPER_TABLE2, paper_row
from .root import RootConfig, contact_pairs, is_rooted, root_check
from .shapes import EvalShape, as_eval_shape, as_eval_shapes
from .stability import StabilityConfig, is_stable, stability_checks
from .table import evaluate_shapes, ground_truth_row, markdown_table, rounded

__all__ = [
    "CATEGORY_CHECKPOINT",
    "Classifier",
    "EvalShape",
    "Neighbour",
    "PAPER_TABLE1",
    "PAPER_TABLE2",
    "PointNetConfig",
    "RootConfig",
    "StabilityConfig",
    "as_eval_shape",
    "as_eval_shapes",
    "chamfer",
    "contact_pairs",
    "distance_matrix",
    "evaluate_shapes",
    "frechet_distance",
    "ground_truth_row",
    "is_rooted",
    "is_stable",
    "load_category_classifier",
    "markdown_table",
    "multi_source",
    "nearest_shapes",
    "novelty",
    "paper_row",
    "root_check",
    "rounded",
    "stability_checks",
    "structure_key",
    "train_category_classifier",
    "train_realism_classifier",
    "train_realism_classifiers",
    "write_category_classifier",
]
