"""Small geometric helpers shared by extraction and (later) assembly: spheres, boxes, chamfer."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree


def bounding_sphere_radius(vertices: np.ndarray, centre: np.ndarray) -> float:
    """Radius of the sphere about ``centre`` (the box centre) that holds every vertex."""
    return float(np.sqrt(((np.asarray(vertices) - centre) ** 2).sum(1).max()))


def box_gap(a: np.ndarray, b: np.ndarray) -> float:
    """Euclidean gap between two (2, 3) axis-aligned boxes; 0 when they overlap."""
    d = np.maximum(0.0, np.maximum(a[0] - b[1], b[0] - a[1]))
    return float(np.sqrt((d ** 2).sum()))


def one_way_chamfer(points: np.ndarray, tree: cKDTree) -> float:
    """Mean distance from each of ``points`` to its nearest neighbour in ``tree``."""
    return float(tree.query(points, k=1)[0].mean())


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
