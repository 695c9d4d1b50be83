"""Scores: extraction against toy ground truth, the module metrics of Sec. 7 (``modules``) and the
ceiling that look-alike steps put on Edge Acc (``edge_symmetry``).

The names below are imported when first used (PEP 562), so that a light submodule (``protocol``) loads
without torch."""

from __future__ import annotations

import importlib

_LAZY = {
    "equivalent_edge_sets": ".edge_symmetry",
    "symmetric_edge_scores": ".edge_symmetry",
    "ExtractionScore": ".extraction",
    "score_extraction": ".extraction",
}


def __getattr__(name: str):
    if name not in _LAZY:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(_LAZY[name], __name__), name)
    globals()[name] = value
    return value


__all__ = ["ExtractionScore", "equivalent_edge_sets", "score_extraction", "symmetric_edge_scores"]
