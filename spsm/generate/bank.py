"""The retrieval bank of test-time generation: part cliques of training shapes with < 20 parts (supp. C).

"When generating new slot graphs, we only use parts from shapes with less than 20 parts.  We start
each shape by randomly selecting a part from the candidate parts" (supp. C).  The bank is therefore
both the pool of start parts and the pool the what module retrieves from.

Besides the cliques, the bank keeps what the symmetry rules need about each entry's source shape
(supp. A groups, ``symmetry.py``): the symmetry group its part was in, and, for each of its slots,
the group of the part that slot touched there.  Groups get one id across the whole bank.
"""

from __future__ import annotations

import numpy as np

from ..errors import SpsmError
from ..slots.graph import SlotGraph

SOURCE_MAX_PARTS = 20
"""Supp. C: "we only use parts from shapes with less than 20 parts" (start parts and retrieval)."""


class RetrievalBank:
    def __init__(self, graphs: list[SlotGraph]):
        self.graphs = [g for g in graphs if g.num_parts < SOURCE_MAX_PARTS]
        if not self.graphs:
            raise SpsmError(f"no training shape has fewer than {SOURCE_MAX_PARTS} parts; nothing to generate from.")
        self.cliques: list[SlotGraph] = []
        graph_of, part_of, group_of, neighbour_group = [], [], [], []
        self.group_kind: list[str] = []  # group id -> supp. A kind
        for gi, g in enumerate(self.graphs):
            member = -np.ones(g.num_parts, np.int64)
            for kind, parts in g.symmetry_groups:
                member[list(parts)] = len(self.group_kind)
                self.group_kind.append(kind)
            for p in range(g.num_parts):
                self.cliques.append(g.clique(p))
                graph_of.append(gi)
                part_of.append(p)
                group_of.append(member[p])
                neighbour_group.append(member[g.slot_other[g.slots_of(p)]])
        self.graph_of = np.asarray(graph_of, np.int64)  # entry -> index into self.graphs
        self.part_of = np.asarray(part_of, np.int64)  # entry -> part index in that graph
        self.group_of = np.asarray(group_of, np.int64)  # entry -> symmetry group id, -1 if none
        self.neighbour_group = neighbour_group  # entry -> (slots,) group id of each slot's neighbour
        self.num_slots = np.array([c.num_slots for c in self.cliques], np.int64)
        self.extents = np.array([c.part_extents[0] for c in self.cliques], float).reshape(-1, 3)
        self.slot_start = np.concatenate([[0], np.cumsum(self.num_slots)])
        self.names = [g.name for g in self.graphs]

    def __len__(self) -> int:
        return len(self.cliques)

    def source_name(self, entry: int) -> str:
        return self.names[int(self.graph_of[entry])]

    def source(self, entry: int) -> tuple[str, int]:
        """(source shape name, part index there)."""
        return self.source_name(entry), int(self.part_of[entry])

    def entry_of(self, name: str, part: int) -> int:
        """The bank entry of part ``part`` of training shape ``name``."""
        try:
            gi = self.names.index(name)
        except ValueError:
            raise SpsmError(
                f"start part: {name!r} is not a training shape with fewer than {SOURCE_MAX_PARTS} parts."
            ) from None
        if not 0 <= part < self.graphs[gi].num_parts:
            raise SpsmError(f"start part: shape {name!r} has {self.graphs[gi].num_parts} parts, no part {part}.")
        return int(np.flatnonzero((self.graph_of == gi) & (self.part_of == part))[0])
