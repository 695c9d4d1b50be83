"""Shapes and the data they come from: the toy generator, its file format, (later) PartNet.

The names below are imported when first used (PEP 562), so that a light submodule (``locate``, ``atomic``)
loads without trimesh.
"""

from __future__ import annotations

import importlib

_LAZY = {
    "SYMMETRY_KINDS": ".shape",
    "GroundTruth": ".shape",
    "Part": ".shape",
    "Shape": ".shape",
    "CATEGORIES": ".toy",
    "SPLITS": ".toy",
    "load_toy": ".toy_io",
}


def __getattr__(name: str):
    if name not in _LAZY:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(_LAZY[name], __name__), name)
    globals()[name] = value
    return value


__all__ = ["CATEGORIES", "GroundTruth", "Part", "SPLITS", "SYMMETRY_KINDS", "Shape", "load_toy"]
