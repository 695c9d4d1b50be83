"""Small geometric helpers shared by extraction, generation and evaluation: spheres, boxes, chamfer,
mirrors and quarter turns."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree


def bounding_sphere_radius(vertices: np.ndarray, centre: np.ndarray) -> float:
    """Radius of the sphere about ``centre`` (the box centre) that holds every vertex."""
    return float(np.sqrt(((np.asarray(vertices) - centre) ** 2).sum(1).max()))


def box_gap(a: np.ndarray, b: np.ndarray) -> float:
    """Euclidean gap between two (2, 3) axis-aligned boxes; 0 when they overlap."""
    d = np.maximum(0.0, np.maximum(a[0] - b[1], b[0] - a[1]))
    return float(np.sqrt((d**2).sum()))


def chamfer(
    a: np.ndarray, b: np.ndarray, *, tree_a: cKDTree | None = None, tree_b: cKDTree | None = None, dense: bool = False
):
    """Symmetric chamfer distance: the mean of the two directions' mean nearest-neighbour distances,
    0.5 * (mean_a d(a, B) + mean_b d(b, A)).

    One rule for three uses: symmetry detection between parts (supp. A "Detecting Symmetry"; the
    measure and its tolerance are ours, ``ExtractionConfig.symmetry_tolerance``), tier (b) of the
    symmetry re-ranking (Sec. 5, "approximately symmetrical according to chamfer distance") and the
    nearest dataset shapes of Fig. 8 (``spsm.evaluation.nearest``).

    ``a`` and ``b`` are the query points of each direction.  With k-d trees (the default), ``b`` is
    searched for in ``tree_a`` and ``a`` in ``tree_b`` (default: trees over ``a`` and ``b``); a given
    tree may hold more points than its query side (a probe subsample searched against every point)
    or sit in the frame the other side was moved into.  Returns a float.

    ``dense=True`` compares batches (..., k, 3) and (..., m, 3) by every pairwise distance,
    broadcasting the leading axes, and returns an array of them; it is faster than trees for many
    small samples at once.
    """
    if dense:
        sq = (a**2).sum(-1)[..., :, None] + (b**2).sum(-1)[..., None, :] - 2 * np.einsum("...kd,...md->...km", a, b)
        d = np.sqrt(np.maximum(sq, 0.0))  # (..., k, m)
        return 0.5 * (d.min(-1).mean(-1) + d.min(-2).mean(-1))
    tree_a = cKDTree(a) if tree_a is None else tree_a
    tree_b = cKDTree(b) if tree_b is None else tree_b
    return float(0.5 * (tree_b.query(a)[0].mean() + tree_a.query(b)[0].mean()))


def reflect(points: np.ndarray, axis: int, plane: float) -> np.ndarray:
    """Mirror points in the plane ``x[axis] = plane``."""
    out = np.array(points, dtype=float, copy=True)
    out[:, axis] = 2 * plane - out[:, axis]
    return out


def rotate_y(points: np.ndarray, quarter_turns: int, axis_xz: np.ndarray) -> np.ndarray:
    """Turn points by ``quarter_turns`` * 90 degrees about the vertical line through ``axis_xz``."""
    k = quarter_turns % 4
    x = points[:, 0] - axis_xz[0]
    z = points[:, 2] - axis_xz[1]
    # (x, z) -> (z, -x) is one quarter turn about +y (right-handed)
    for _ in range(k):
        x, z = z, -x
    return np.stack([x + axis_xz[0], points[:, 1], z + axis_xz[1]], 1)


def quarter_turn_axis(p: np.ndarray, q: np.ndarray) -> np.ndarray:
    """The (x, z) of the vertical axis about which one quarter turn takes ``p`` to ``q``.

    Solves R (p - a) + a = q in the xz plane, with R the quarter turn of ``rotate_y``.
    """
    # R = [[0, 1], [-1, 0]] on (x, z);  (I - R) a = q - R p
    rp = np.array([p[2], -p[0]])
    rhs = np.array([q[0], q[2]]) - rp
    m = np.array([[1.0, -1.0], [1.0, 1.0]])
    return np.linalg.solve(m, rhs)
