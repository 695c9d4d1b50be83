"""Neural networks of Sec. 4.3 and Sec. 5: the slot-graph encoder and the where / what / how modules.

The names below are imported when first used (PEP 562), so that a light submodule (``how_decoys``) loads
without torch."""

from __future__ import annotations

import importlib

_LAZY = {"GraphBatch": ".batch", "batch_graphs": ".batch", "SlotGraphEncoder": ".encoder"}


def __getattr__(name: str):
    if name not in _LAZY:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(_LAZY[name], __name__), name)
    globals()[name] = value
    return value


__all__ = ["GraphBatch", "SlotGraphEncoder", "batch_graphs"]
