"""What every toy category is built with: a recorder of primitives and their ground truth.

Parts that belong together touch or overlap by ``OVERLAP``; parts that do not belong together keep
a clear gap (``GAP``), so that the true contact graph is unambiguous.
"""

from __future__ import annotations

import math

import numpy as np

from ..primitives import BOX, FRUSTUM

OVERLAP = 0.004  # how far touching parts interpenetrate
GAP = 0.05  # the least clearance between parts that do not touch
PI = math.pi


class Builder:
    """Collects primitives with their labels, contacts and symmetry groups."""

    def __init__(self, rng: np.random.Generator):
        self.rng = rng
        self.kinds: list[int] = []
        self.params: list[list[float]] = []
        self.labels: list[str] = []
        self.parents: list[str] = []
        self.contacts: set[tuple[int, int]] = set()
        self.groups: list[tuple[str, tuple[int, ...]]] = []

    def uniform(self, lo, hi) -> float:
        return float(self.rng.uniform(lo, hi))

    def prim(self, kind, centre, size, label, parent, rot_z=0.0, rot_y=0.0) -> int:
        self.kinds.append(kind)
        self.params.append([*map(float, centre), *map(float, size), float(rot_z), float(rot_y)])
        self.labels.append(label)
        self.parents.append(parent)
        return len(self.kinds) - 1

    def box(self, lo, hi, label, parent) -> int:
        lo, hi = np.asarray(lo, float), np.asarray(hi, float)
        return self.prim(BOX, (lo + hi) / 2, hi - lo, label, parent)

    def cylinder(self, centre, radius, length, label, parent, axis="y", top_radius=None) -> int:
        """A frustum along ``axis``; ``top_radius`` defaults to ``radius`` (a cylinder)."""
        rt = radius if top_radius is None else top_radius
        rot = {"y": (0.0, 0.0), "x": (PI / 2, 0.0), "z": (PI / 2, PI / 2)}[axis]
        return self.prim(FRUSTUM, centre, (2 * radius, length, 2 * rt), label, parent, *rot)

    def touch(self, *pairs):
        for i, j in pairs:
            self.contacts.add((min(i, j), max(i, j)))

    def group(self, kind, parts):
        if len(parts) > 1:
            self.groups.append((kind, tuple(sorted(parts))))


def distinct(b: Builder, lo, hi, avoid, margin):
    """A uniform draw from [lo, hi] at least ``margin`` away from ``avoid`` (avoids accidental symmetry)."""
    for _ in range(100):
        x = b.uniform(lo, hi)
        if abs(x - avoid) >= margin:
            return x
    return lo if abs(lo - avoid) > abs(hi - avoid) else hi
