"""Neural networks of Sec. 4.3 and Sec. 5: the slot-graph encoder and the where / what / how modules.

The names below are imported when first used (PEP 562), so that a light submodule (``how_decoys``) loads
without torch."""

from __future__ import annotations

from ..lazy import lazy_names

_LAZY = {"GraphBatch": ".batch", "batch_graphs": ".batch", "SlotGraphEncoder": ".encoder"}


__getattr__ = lazy_names(__name__, _LAZY, globals())


__all__ = ["GraphBatch", "SlotGraphEncoder", "batch_graphs"]
