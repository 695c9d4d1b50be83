"""A stored slot graph's slot points and d_o, rebuilt from its shape without extracting it again.

A slot graph file (``cache.py``) keeps features, edges and each contact's cut radius tau, not the
points.  Slot u_ij is "the points of P_i within tau of P_j" (supp. A), so with tau known it takes
only the two parts' surface samples, drawn with the seeds extraction used: no filter, symmetry
or adjacency test runs again.  The rebuilt slot's features are compared with the stored ones, so
a file that no longer matches its shapes is refused rather than assembled.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from ..config import ExtractionConfig
from ..data.shape import Shape
from ..errors import DataFormatError
from .extract import part_samples, slot_arrays, within
from .graph import SlotGraph


class SlotPoints:
    """The points and d_o of any slot of one stored graph, computed on first use."""

    def __init__(self, shape: Shape, graph: SlotGraph, config: ExtractionConfig | None = None):
        if not graph.taus:
            name = graph.name
            raise DataFormatError(f"the slot-graph file of {name!r} has no cut radii; rewrite it with `spsm graphs`.")
        self.shape, self.graph, self.config = shape, graph, config or ExtractionConfig()
        self.partner = graph.partners
        self._samples: dict[int, np.ndarray] = {}
        self._trees: dict[int, cKDTree] = {}
        self._regions: dict[int, np.ndarray] = {}
        self._slots: dict[int, tuple[np.ndarray, np.ndarray]] = {}

    def _points(self, part: int) -> np.ndarray:
        if part not in self._samples:
            self._samples[part] = part_samples(self.shape, part, self.config)
        return self._samples[part]

    def _tree(self, part: int) -> cKDTree:
        if part not in self._trees:
            self._trees[part] = cKDTree(self._points(part))
        return self._trees[part]

    def _region(self, slot: int) -> np.ndarray:
        """World points of slot ``slot``: its part's samples within tau of the partner part (kept: a slot's
        region serves its own points and its partner's d_o)."""
        if slot not in self._regions:
            a, b = int(self.graph.slot_part[slot]), int(self.graph.slot_other[slot])
            tau = self.graph.taus[(min(a, b), max(a, b))]
            self._regions[slot] = self._points(a)[within(self._points(a), self._tree(b), tau)]
        return self._regions[slot]

    def slot(self, slot: int) -> tuple[np.ndarray, np.ndarray]:
        """(points in the part frame (k, 3), d_o (k,)) of slot ``slot``, as extraction computed them."""
        if slot not in self._slots:
            a = int(self.graph.slot_part[slot])
            feature, local, d_o = slot_arrays(
                self._region(slot),
                self._region(int(self.partner[slot])),
                self.graph.part_centres[a],
                self.graph.part_extents[a],
            )
            if not np.array_equal(feature, self.graph.features[slot]):
                raise DataFormatError(
                    f"slot {slot} of {self.graph.name!r} rebuilt from the shape differs from the slot-graph file; "
                    f"rewrite it with `spsm graphs`."
                )
            self._slots[slot] = (local, d_o)
        return self._slots[slot]
