"""The procedural toy dataset: chairs, tables, storage and lamps made of boxes and frusta.

Each category has four or more structure families with continuous dimensions, one file per
category (``chair.py``, ``table.py``, ``storage.py``, ``lamp.py``), all built with ``builder.py``.
Every shape records its ground truth while it is built: labels, a small hierarchy, the true
contact pairs and the symmetry groups that the paper's rules (supp. A) should find, with their
kind chosen by the paper's tie rule (larger group first; translation > rotation > reflection).

Everything is deterministic from ``(seed, category, index)``.
"""

from __future__ import annotations

import numpy as np

from . import chair, lamp, storage, table
from .builder import Builder

CATEGORIES = ("chair", "table", "storage", "lamp")
SPLITS = ("train", "val", "test")
SPLIT_SIZES = {"train": 400, "val": 50, "test": 100}
DEFAULT_SEED = 2022

_MODULES = {"chair": chair, "table": table, "storage": storage, "lamp": lamp}

# The part hierarchy of each category (node -> parent), like PartNet's top levels.
HIERARCHY = {category: module.HIERARCHY for category, module in _MODULES.items()}


def generate_shape_record(category: str, index: int, seed: int = DEFAULT_SEED) -> dict:
    """The primitives and ground truth of toy shape ``index`` of ``category`` (plain arrays)."""
    rng = np.random.default_rng([seed, CATEGORIES.index(category), index])
    b = Builder(rng)
    family = _MODULES[category].build(b)
    return {
        "family": family,
        "kinds": np.array(b.kinds, np.int8),
        "params": np.array(b.params, np.float64),
        "labels": list(b.labels),
        "parents": list(b.parents),
        "contacts": sorted(b.contacts),
        "groups": sorted(b.groups, key=lambda g: (g[1], g[0])),
    }


__all__ = ["CATEGORIES", "DEFAULT_SEED", "HIERARCHY", "SPLITS", "SPLIT_SIZES", "generate_shape_record"]
