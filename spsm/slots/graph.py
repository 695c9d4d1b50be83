"""The slot graph G = (V, E_c, E_p) of Sec. 4.1, and part cliques (Sec. 5).

Nodes are slots: slot u_ij lives on part i where it touches part j.  Each slot keeps
- its 12 features (``features``): the slot's AABB in a frame centred on its part, then the same
  box normalised so the part's box is the unit cube [-0.5, 0.5]^3 (Sec. 4.1);
- its points (``slot_points``, in the part's frame) and their distances d_o to the slot it touched
  in the source shape (``slot_dists``), which the assembly objective of Sec. 6 reads.
Contact edges join u_ij with u_ji; part edges join every two slots of one part.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class SlotGraph:
    # parts
    part_centres: np.ndarray  # (N, 3) box centres in the source pose
    part_extents: np.ndarray  # (N, 3) box sizes
    part_labels: list[str]
    part_meshes: list  # trimesh meshes in the source pose (for pictures, assembly output)
    part_sources: list[tuple[str, int]]  # (source shape name, part index there)
    # slots
    slot_part: np.ndarray  # (S,) part of each slot
    slot_other: np.ndarray  # (S,) the part it touched in its source shape
    features: np.ndarray  # (S, 12) float32
    slot_points: list[np.ndarray]  # S arrays (k, 3), part frame
    slot_dists: list[np.ndarray]  # S arrays (k,), d_o of Sec. 6
    # edges
    contact_edges: np.ndarray  # (C, 2) slot pairs
    part_edges: np.ndarray  # (E, 2) slot pairs, a < b
    # relations
    symmetry_groups: list[tuple[str, tuple[int, ...]]] = field(default_factory=list)
    taus: dict = field(default_factory=dict)  # (i, j) -> tau its slots were cut with
    name: str = ""

    @property
    def num_parts(self) -> int:
        return len(self.part_labels)

    @property
    def num_slots(self) -> int:
        return len(self.slot_part)

    @property
    def contacts(self) -> list[tuple[int, int]]:
        """Sorted (i, j) part pairs, i < j, joined by a contact edge."""
        pairs = {tuple(sorted((int(self.slot_part[a]), int(self.slot_part[b])))) for a, b in self.contact_edges}
        return sorted(pairs)

    @property
    def partners(self) -> np.ndarray:
        """(S,) the slot each slot is joined to by its contact edge; -1 for a slot without one."""
        p = np.full(self.num_slots, -1, np.int64)
        e = np.asarray(self.contact_edges, np.int64).reshape(-1, 2)
        p[e[:, 0]], p[e[:, 1]] = e[:, 1], e[:, 0]
        return p

    def slots_of(self, part: int) -> np.ndarray:
        return np.flatnonzero(self.slot_part == part)

    def slot_centres_local(self) -> np.ndarray:
        """(S, 3) centre of each slot's box in its part's frame (the first AABB feature, Sec. 4.1)."""
        f = np.asarray(self.features, np.float64)
        return 0.5 * (f[:, 0:3] + f[:, 3:6])

    def slot_centres_world(self) -> np.ndarray:
        """(S, 3) centre of each slot's box, in the source pose of its part (for drawing)."""
        return self.part_centres[self.slot_part] + self.slot_centres_local()

    def clique(self, part: int) -> SlotGraph:
        """The part clique C_P (Sec. 5): one part, its slots and part edges, no contact edges."""
        slots = self.slots_of(part)
        remap = {int(s): k for k, s in enumerate(slots)}
        pe = [(remap[a], remap[b]) for a, b in self.part_edges if a in remap]
        return SlotGraph(
            part_centres=self.part_centres[[part]],
            part_extents=self.part_extents[[part]],
            part_labels=[self.part_labels[part]],
            part_meshes=[self.part_meshes[part]],
            part_sources=[self.part_sources[part]],
            slot_part=np.zeros(len(slots), np.int64),
            slot_other=self.slot_other[slots],
            features=self.features[slots],
            # graphs read from toy_data/graphs carry no points: their cliques carry none either
            slot_points=[self.slot_points[s] for s in slots] if self.slot_points else [],
            slot_dists=[self.slot_dists[s] for s in slots] if self.slot_dists else [],
            contact_edges=np.zeros((0, 2), np.int64),
            part_edges=np.array(pe, np.int64).reshape(-1, 2),
            name=f"{self.name}[{part}]",
        )

    def cliques(self) -> list[SlotGraph]:
        """Every part's clique: the entries this shape adds to the retrieval bank."""
        return [self.clique(i) for i in range(self.num_parts)]

    def __repr__(self) -> str:
        return (
            f"SlotGraph({self.name!r}: {self.num_parts} parts, {self.num_slots} slots, "
            f"{len(self.contact_edges)} contact edges, {len(self.part_edges)} part edges, "
            f"{len(self.symmetry_groups)} symmetry groups)"
        )


def part_edges_for(slot_part: np.ndarray) -> np.ndarray:
    """Part edges E_p: every pair of slots on the same part (Sec. 4.1)."""
    out = []
    for p in np.unique(slot_part):
        s = np.flatnonzero(slot_part == p)
        out += [(int(s[a]), int(s[b])) for a in range(len(s)) for b in range(a + 1, len(s))]
    return np.array(out, np.int64).reshape(-1, 2)
