"""Scoring a reassembly against the source pose: the "in place" test of the assembly benchmark.

A shape is in place when every part centre lies within 1 % of the shape's bounding-box diagonal
of its true position, after removing the one global translation the objective cannot see (the
mean offset, which is the best translation in least squares).
"""

from __future__ import annotations

import numpy as np

IN_PLACE = 0.01


def centre_errors(assembled) -> np.ndarray:
    """(N,) distance of each part centre from the truth, as a share of the shape's diagonal."""
    g = assembled.graph
    offsets = assembled.translations - g.part_centres
    offsets = offsets - offsets.mean(0)
    lo = np.min([m.bounds[0] for m in g.part_meshes], 0)
    hi = np.max([m.bounds[1] for m in g.part_meshes], 0)
    return np.linalg.norm(offsets, axis=1) / np.linalg.norm(hi - lo)


def worst_error(assembled) -> float:
    return float(centre_errors(assembled).max())


def in_place(assembled, tolerance: float = IN_PLACE) -> bool:
    return worst_error(assembled) <= tolerance
