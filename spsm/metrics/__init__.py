"""Scores: extraction against toy ground truth, the module metrics of Sec. 7 (``modules``) and the
ceiling that look-alike steps put on Edge Acc (``edge_symmetry``).

The names below are imported when first used (PEP 562), so that a light submodule (``protocol``) loads
without torch."""

from __future__ import annotations

from ..lazy import lazy_names

_LAZY = {
    "equivalent_edge_sets": ".edge_symmetry",
    "symmetric_edge_scores": ".edge_symmetry",
    "ExtractionScore": ".extraction",
    "score_extraction": ".extraction",
}


__getattr__ = lazy_names(__name__, _LAZY, globals())


__all__ = ["ExtractionScore", "equivalent_edge_sets", "score_extraction", "symmetric_edge_scores"]
