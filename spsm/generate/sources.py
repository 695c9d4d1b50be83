"""Source shapes of the bank: meshes, point samples and slot points, loaded only when needed.

The shipped training graphs (``toy_data/graphs``) carry no points and no meshes, which is all the
where / what / how modules read.  Two later stages need geometry:

- the symmetry tier "(b) approximately symmetrical according to chamfer distance" (Sec. 5) compares
  part surfaces (``points_of``);
- assembly (Sec. 6) needs each slot's points and d_o, and pictures and export need meshes
  (``hydrate``).

A source shape is rebuilt from the training data the first time one of its parts is needed, and
only its used slots are rebuilt from their parts' samples and the graph file's cut radii
(``slots/rehydrate.py``, which checks them against the file).  A graph file without cut radii
(written by an older spsm) falls back to extracting the whole shape again.
"""

from __future__ import annotations

import numpy as np

from ..data.toy_io import ShapesByName
from ..errors import DataFormatError
from ..slots.extract import extract_slot_graph
from ..slots.graph import SlotGraph
from ..slots.rehydrate import SlotPoints

CHAMFER_POINTS = 64
"""Not in the paper: surface samples per part for the approximate-symmetry chamfer of Sec. 5."""


class SourceStore:
    def __init__(self, bank, category: str, split: str = "train", root=None):
        self.bank, self.category, self.split, self.root = bank, category, split, root
        self._shapes = None
        self._stored = {g.name: g for g in bank.graphs}  # the graph file's graphs (no points)
        self._slot_points: dict[str, SlotPoints] = {}
        self._graphs: dict[str, SlotGraph] = {}
        self._points: dict[int, np.ndarray] = {}

    def shape(self, name: str):
        if self._shapes is None:
            self._shapes = ShapesByName(self.category, self.split, root=self.root)
        if name not in self._shapes:
            raise DataFormatError(
                f"source shape {name!r} is not in the {self.category}/{self.split} data the generator was loaded with."
            )
        return self._shapes[name]

    def full_graph(self, name: str) -> SlotGraph:
        """The source shape's slot graph with points, distances and meshes, extracted again (once)."""
        if name not in self._graphs:
            self._graphs[name] = extract_slot_graph(self.shape(name))
        return self._graphs[name]

    def part_mesh(self, name: str, part: int):
        """Part ``part`` of source shape ``name``, source pose."""
        return self.shape(name).parts[part].mesh

    def slot_geometry(self, name: str, slot: int) -> tuple[np.ndarray, np.ndarray]:
        """(points in the part frame, d_o) of slot ``slot`` of source shape ``name``."""
        stored = self._stored[name]
        if not stored.taus:  # a graph file without cut radii
            full = self.full_graph(name)
            return full.slot_points[slot], full.slot_dists[slot]
        if name not in self._slot_points:
            self._slot_points[name] = SlotPoints(self.shape(name), stored)
        return self._slot_points[name].slot(slot)

    def points_of(self, entry: int) -> np.ndarray:
        """A fixed surface sample of a bank entry's part (source pose), for chamfer comparisons."""
        entry = int(entry)
        if entry not in self._points:
            name, part = self.bank.source(entry)
            self._points[entry] = self.shape(name).parts[part].sample_points(CHAMFER_POINTS, seed=0)
        return self._points[entry]

    def hydrate(self, graph: SlotGraph, builder) -> SlotGraph:
        """``graph`` (built by ``builder``) with every part's mesh and every slot's points and d_o."""
        meshes, centres, extents, points, dists = [], [], [], [], []
        for part, entry in enumerate(builder.part_bank):
            name, p = self.bank.source(entry)
            stored = self._stored[name]
            slots, mine = stored.slots_of(p), builder.slots_of(part)
            if len(slots) != len(mine) or not np.array_equal(stored.features[slots], graph.features[mine]):
                raise DataFormatError(
                    f"the slots of part {p} of {name!r} differ from the slot-graph file the bank was built from."
                )
            meshes.append(self.part_mesh(name, p))
            centres.append(stored.part_centres[p])
            extents.append(stored.part_extents[p])
        for s in range(graph.num_slots):
            name, p = self.bank.source(builder.slot_bank[s])
            pts, d_o = self.slot_geometry(name, int(self._stored[name].slots_of(p)[builder.slot_local[s]]))
            points.append(pts)
            dists.append(d_o)
        return SlotGraph(
            part_centres=np.asarray(centres, float).reshape(-1, 3),
            part_extents=np.asarray(extents, float).reshape(-1, 3),
            part_labels=list(graph.part_labels),
            part_meshes=meshes,
            part_sources=list(graph.part_sources),
            slot_part=graph.slot_part.copy(),
            slot_other=graph.slot_other.copy(),
            features=graph.features.copy(),
            slot_points=points,
            slot_dists=dists,
            contact_edges=graph.contact_edges.copy(),
            part_edges=graph.part_edges.copy(),
            symmetry_groups=[],
            name=graph.name,
        )
