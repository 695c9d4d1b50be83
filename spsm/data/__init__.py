"""Shapes and the data they come from: the toy generator, its file format, (later) PartNet.

The names below are imported when first used (PEP 562), so that a light submodule (``locate``, ``atomic``)
loads without trimesh.
"""

from __future__ import annotations

from ..lazy import lazy_names

_LAZY = {
    "SYMMETRY_KINDS": ".shape",
    "GroundTruth": ".shape",
    "Part": ".shape",
    "Shape": ".shape",
    "CATEGORIES": ".toy",
    "SPLITS": ".toy",
    "load_toy": ".toy_io",
}


__getattr__ = lazy_names(__name__, _LAZY, globals())


__all__ = ["CATEGORIES", "GroundTruth", "Part", "SPLITS", "SYMMETRY_KINDS", "Shape", "load_toy"]
