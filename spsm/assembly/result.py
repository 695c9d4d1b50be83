"""AssembledShape: the parts of a slot graph in the pose the optimizer found."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import trimesh

from ..slots.graph import SlotGraph


@dataclass
class AssembledShape:
    """Per part i, the pose T_i p = scales[i] * p + translations[i] of Sec. 6 (p in the part's frame,
    i.e. relative to its bounding-box centre).  ``loss`` is the Sec. 6 objective at this pose."""

    graph: SlotGraph
    translations: np.ndarray  # (N, 3)
    scales: np.ndarray  # (N, 3)
    loss: float
    loss_curve: np.ndarray  # loss (objective + scale prior) at each iteration of the kept attempt
    init: str = "slots"
    attempts: int = 1
    trajectory: list = field(default_factory=list)  # (iteration, translations, scales), if asked for

    @property
    def num_parts(self) -> int:
        return self.graph.num_parts

    @property
    def rms(self) -> float:
        """Root-mean-square Sec. 6 residual per slot point."""
        points = sum(len(p) for p in self.graph.slot_points)
        return float(np.sqrt(self.loss / max(points, 1)))

    def pose_mesh(self, i: int, translations=None, scales=None) -> trimesh.Trimesh:
        """Part i's mesh moved from its source pose into the assembled pose (or a trajectory frame)."""
        t = self.translations if translations is None else translations
        s = self.scales if scales is None else scales
        src = self.graph.part_meshes[i]
        v = (np.asarray(src.vertices) - self.graph.part_centres[i]) * s[i] + t[i]
        return trimesh.Trimesh(vertices=v, faces=np.asarray(src.faces), process=False)

    @property
    def part_meshes(self) -> list[trimesh.Trimesh]:
        return [self.pose_mesh(i) for i in range(self.num_parts)]

    @property
    def mesh(self) -> trimesh.Trimesh:
        """All parts as one mesh."""
        return trimesh.util.concatenate(self.part_meshes)

    def export(self, path):
        """Write the assembled parts to .glb, .obj or .ply, coloured in insertion order (``spsm.export``)."""
        from ..export import export_assembled

        return export_assembled(self, path)

    def __repr__(self) -> str:
        return (
            f"AssembledShape({self.graph.name!r}: {self.num_parts} parts, loss {self.loss:.3g}, "
            f"init {self.init!r}, {self.attempts} attempt(s))"
        )


def placement_shift(graph: SlotGraph, translations, scales) -> np.ndarray:
    """The one global translation that puts the assembled shape on the ground (min y = 0), centred in x and z.

    The objective cannot see a global translation; this fixes it for pictures and export.
    """
    lo, hi = [], []
    for i, mesh in enumerate(graph.part_meshes):
        b = (np.asarray(mesh.bounds) - graph.part_centres[i]) * scales[i] + translations[i]
        lo.append(b.min(0))
        hi.append(b.max(0))
    lo, hi = np.min(lo, 0), np.max(hi, 0)
    centre = 0.5 * (lo + hi)
    return -np.array([centre[0], lo[1], centre[2]])
