"""Source shapes of the bank: meshes, point samples and slot points, loaded only when needed.

The shipped training graphs (``toy_data/graphs``) carry no points and no meshes, which is all the
where / what / how modules read.  Two later stages need geometry:

- the symmetry tier "(b) approximately symmetrical according to chamfer distance" (Sec. 5) compares
  part surfaces (``points_of``);
- assembly (Sec. 6) needs each slot's points and d_o, and pictures and export need meshes
  (``hydrate``).

Both re-read the training shapes (``load_toy``) once and re-extract a source shape's slot graph the
first time one of its parts is needed (extraction is deterministic; a check confirms that the
re-extracted slots are the ones the graph file holds).
"""

from __future__ import annotations

import numpy as np

from ..data.toy_io import load_toy
from ..errors import DataFormatError
from ..slots.extract import extract_slot_graph
from ..slots.graph import SlotGraph

CHAMFER_POINTS = 64
"""Not in the paper: surface samples per part for the approximate-symmetry chamfer of Sec. 5."""


class SourceStore:
    def __init__(self, bank, category: str, split: str = "train", root=None):
        self.bank, self.category, self.split, self.root = bank, category, split, root
        self._shapes = None
        self._graphs: dict[str, SlotGraph] = {}
        self._points: dict[int, np.ndarray] = {}

    def shape(self, name: str):
        if self._shapes is None:
            self._shapes = {s.name: s for s in load_toy(self.category, self.split, root=self.root)}
        try:
            return self._shapes[name]
        except KeyError:
            raise DataFormatError(
                f"source shape {name!r} is not in the {self.category}/{self.split} data the generator was loaded with."
            ) from None

    def full_graph(self, name: str) -> SlotGraph:
        """The source shape's slot graph with points, distances and meshes (extracted once)."""
        if name not in self._graphs:
            self._graphs[name] = extract_slot_graph(self.shape(name))
        return self._graphs[name]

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
            full = self.full_graph(name)
            slots = full.slots_of(p)
            mine = builder.slots_of(part)
            if len(slots) != len(mine) or not np.array_equal(full.features[slots], graph.features[mine]):
                raise DataFormatError(
                    f"the slots of part {p} of {name!r} re-extracted from the shape differ from "
                    f"the slot-graph file; rewrite it with `spsm graphs`."
                )
            meshes.append(full.part_meshes[p])
            centres.append(full.part_centres[p])
            extents.append(full.part_extents[p])
        for s in range(graph.num_slots):
            name, p = self.bank.source(builder.slot_bank[s])
            full = self.full_graph(name)
            src = full.slots_of(p)[builder.slot_local[s]]
            points.append(full.slot_points[src])
            dists.append(full.slot_dists[src])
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
