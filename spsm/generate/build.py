"""A generated slot graph G' = (V', E_c', E_p') grown one part clique at a time (Sec. 5).

"V' = {u in C}, E_p' = {e in C}, and E_c' is the set of contact edges that need to be added to make
all the slots attached" (Sec. 5): every part of a generated graph is a copy of a part clique of the
retrieval bank -- its slots with their 12 features, its part edges, and (when the clique has them)
its slot points, d_o and mesh -- and the generator only adds contact edges.

The partial graph is an ordinary ``SlotGraph`` at every step, so the where / what / how modules read
it exactly as they read a teacher-forcing step: the whole graph is G' (``partial_slots`` = every
slot), and its unattached slots are the ones without a contact edge.

Kept beside the graph (not a SlotGraph field): for each slot, the bank entry it was copied from and
its index inside that clique (``slot_bank``, ``slot_local``).  The symmetry rules and the final
re-attachment of points and meshes (``sources.py``) read them.  ``slot_other`` keeps its SlotGraph
meaning, "the part it touched in its source shape" (a part index of that source shape).
"""

from __future__ import annotations

import numpy as np

from ..slots.graph import SlotGraph


class GraphBuilder:
    """Grows a slot graph from bank cliques; ``graph()`` is a snapshot as a ``SlotGraph``."""

    def __init__(self, name: str = "generated"):
        self.name = name
        self.part_bank: list[int] = []  # bank entry of each part, in insertion order
        self._centres, self._extents, self._labels, self._meshes, self._sources = [], [], [], [], []
        self._features, self._slot_part, self._slot_other = [], [], []
        self._points, self._dists = [], []
        self._part_edges: list[tuple[int, int]] = []
        self.contact_edges: list[tuple[int, int]] = []
        self.slot_bank: list[int] = []
        self.slot_local: list[int] = []
        self.partner: list[int] = []  # the slot each slot is joined to, -1 while unattached
        self._has_points = True

    # -- growing ---------------------------------------------------------------------------------
    @property
    def num_parts(self) -> int:
        return len(self.part_bank)

    @property
    def num_slots(self) -> int:
        return len(self.partner)

    def add_part(self, bank_id: int, clique: SlotGraph) -> np.ndarray:
        """Copy a part clique (one part, its slots and part edges) into the graph; returns its new slot ids."""
        part = self.num_parts
        start = self.num_slots
        k = clique.num_slots
        self.part_bank.append(int(bank_id))
        self._centres.append(np.asarray(clique.part_centres[0], float))
        self._extents.append(np.asarray(clique.part_extents[0], float))
        self._labels.append(clique.part_labels[0])
        self._meshes.append(clique.part_meshes[0])
        self._sources.append(tuple(clique.part_sources[0]))
        self._features.append(np.asarray(clique.features, np.float32).reshape(k, -1))
        self._slot_part += [part] * k
        self._slot_other += [int(o) for o in clique.slot_other]
        if clique.slot_points and self._has_points:
            self._points += list(clique.slot_points)
            self._dists += list(clique.slot_dists)
        else:
            self._has_points = False  # one point-free clique makes the whole graph point-free
        self._part_edges += [(start + int(a), start + int(b)) for a, b in clique.part_edges]
        self.slot_bank += [int(bank_id)] * k
        self.slot_local += list(range(k))
        self.partner += [-1] * k
        return np.arange(start, start + k)

    def connect(self, a: int, b: int) -> None:
        """Add the contact edge (a, b) between two unattached slots of different parts."""
        a, b = int(a), int(b)
        if self.partner[a] >= 0 or self.partner[b] >= 0:
            raise ValueError(f"slot {a if self.partner[a] >= 0 else b} is already attached.")
        if self._slot_part[a] == self._slot_part[b]:
            raise ValueError(f"slots {a} and {b} lie on the same part {self._slot_part[a]}.")
        self.partner[a], self.partner[b] = b, a
        self.contact_edges.append((min(a, b), max(a, b)))

    # -- reading ---------------------------------------------------------------------------------
    def unattached(self) -> np.ndarray:
        """Slots with no contact edge yet (the where module chooses among them)."""
        return np.flatnonzero(np.asarray(self.partner, np.int64) < 0)

    def complete(self) -> bool:
        """Every slot attached to exactly one slot of another part (the stopping rule of Sec. 5)."""
        return self.num_slots > 0 and bool((np.asarray(self.partner) >= 0).all())

    def slots_of(self, part: int) -> np.ndarray:
        return np.flatnonzero(np.asarray(self._slot_part, np.int64) == part)

    def graph(self) -> SlotGraph:
        """The current graph as a SlotGraph (arrays are copies: later growth does not change it)."""
        n = self.num_parts
        slot_part = np.asarray(self._slot_part, np.int64)
        return SlotGraph(
            part_centres=np.asarray(self._centres, float).reshape(n, 3),
            part_extents=np.asarray(self._extents, float).reshape(n, 3),
            part_labels=list(self._labels),
            part_meshes=list(self._meshes),
            part_sources=list(self._sources),
            slot_part=slot_part,
            slot_other=np.asarray(self._slot_other, np.int64),
            features=np.concatenate(self._features).astype(np.float32)
            if self._features
            else np.zeros((0, 12), np.float32),
            slot_points=list(self._points) if self._has_points else [],
            slot_dists=list(self._dists) if self._has_points else [],
            contact_edges=np.asarray(self.contact_edges, np.int64).reshape(-1, 2),
            part_edges=np.asarray(sorted(self._part_edges), np.int64).reshape(-1, 2),
            symmetry_groups=[],
            name=self.name,
        )
