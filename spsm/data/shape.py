"""Shapes made of parts: the input of slot-graph extraction (Sec. 4.2).

A ``Shape`` is a list of ``Part`` meshes in world pose (y up), with optional labels, a part
hierarchy and, for the toy data, the ground truth that extraction is scored against.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import trimesh

from ..errors import MeshError

SYMMETRY_KINDS = ("translation", "rotation-y4", "reflection-x", "reflection-y", "reflection-z")


@dataclass
class GroundTruth:
    """What the toy generator knows about a shape it built.

    ``symmetry_groups`` are the groups the paper's rules should find (after its pruning),
    ``contacts`` the part pairs that really touch, as sorted (i, j) with i < j.
    """

    family: str
    symmetry_groups: list[tuple[str, tuple[int, ...]]]
    contacts: list[tuple[int, int]]


@dataclass
class Part:
    """One part: a closed mesh in world pose, a semantic label and its node in the hierarchy."""

    mesh: trimesh.Trimesh
    label: str = "part"
    parent: str = ""

    @cached_property
    def bounds(self) -> np.ndarray:
        """The (2, 3) world-space axis-aligned bounding box of the mesh."""
        return np.asarray(self.mesh.bounds, float)

    @property
    def centre(self) -> np.ndarray:
        """Centre of the bounding box: the origin of the part's own frame."""
        return self.bounds.mean(0)

    @property
    def extent(self) -> np.ndarray:
        return self.bounds[1] - self.bounds[0]

    def sample_points(self, count: int, seed: int) -> np.ndarray:
        """``count`` points drawn uniformly by area from the surface (supp. A), world pose."""
        points, _ = trimesh.sample.sample_surface(self.mesh, count, seed=seed)
        return np.asarray(points, np.float64)


@dataclass
class Shape:
    """A segmented shape: parts in world pose, y up, ground at y = 0."""

    parts: list[Part]
    name: str = ""
    category: str = ""
    hierarchy: list[tuple[str, str]] = field(default_factory=list)  # (node, parent node)
    truth: GroundTruth | None = None

    @classmethod
    def from_meshes(cls, meshes, labels=None, name: str = "", **kwargs) -> Shape:
        """Build a shape from part meshes in world pose, checking that each one is usable."""
        meshes = list(meshes)
        if labels is not None and len(labels) != len(meshes):
            raise MeshError(f"shape {name!r}: {len(labels)} labels were given for {len(meshes)} meshes.")
        parts = []
        for i, mesh in enumerate(meshes):
            where = f"shape {name!r}, part {i}"
            if not isinstance(mesh, trimesh.Trimesh):
                raise MeshError(f"{where}: expected a trimesh.Trimesh, got {type(mesh).__name__}.")
            if len(mesh.faces) == 0 or len(mesh.vertices) == 0:
                raise MeshError(f"{where}: the mesh is empty (no faces).")
            if not np.isfinite(np.asarray(mesh.vertices)).all():
                raise MeshError(f"{where}: the mesh has NaN or infinite vertex coordinates.")
            if mesh.area <= 0:
                raise MeshError(f"{where}: the mesh has zero surface area.")
            parts.append(Part(mesh, labels[i] if labels is not None else "part"))
        return cls(parts=parts, name=name, **kwargs)

    @property
    def num_parts(self) -> int:
        return len(self.parts)

    @property
    def meshes(self) -> list[trimesh.Trimesh]:
        return [p.mesh for p in self.parts]

    @property
    def bounds(self) -> np.ndarray:
        b = np.stack([p.bounds for p in self.parts])
        return np.stack([b[:, 0].min(0), b[:, 1].max(0)])

    def mesh(self) -> trimesh.Trimesh:
        """All parts as one mesh (for export and quick looks)."""
        return trimesh.util.concatenate(self.meshes)

    def __repr__(self) -> str:
        return f"Shape({self.name!r}, {self.category or 'no category'}, {self.num_parts} parts)"
