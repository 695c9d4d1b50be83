"""Scores: extraction against toy ground truth, the module metrics of Sec. 7 (``modules``) and the
ceiling that look-alike steps put on Edge Acc (``edge_symmetry``)."""

from .edge_symmetry import equivalent_edge_sets, symmetric_edge_scores
from .extraction import ExtractionScore, score_extraction

__all__ = ["ExtractionScore", "equivalent_edge_sets", "score_extraction", "symmetric_edge_scores"]
