"""What the pictures draw, with no drawing library: part meshes, slot boxes, edges as segments.

Both back ends (``still/`` with matplotlib, ``widgets/`` with pythreejs) read the objects of the
pipeline through these helpers, so a still and a widget of one thing show the same geometry.
Segments are arrays of shape (k, 2, 3): k pairs of 3D end points, world pose, y up.
"""

from __future__ import annotations

import numpy as np

# The 12 edges of a box as pairs of corner indices; corner c has bit 0 = x, bit 1 = y, bit 2 = z.
_BOX_EDGES = np.array([(a, b) for a in range(8) for b in range(8) if a < b and bin(a ^ b).count("1") == 1])


def as_parts(obj):
    """``(meshes, labels, name)`` of a Shape, a SlotGraph, anything with ``part_meshes``, or a list of meshes."""
    if hasattr(obj, "parts") and hasattr(obj, "num_parts"):  # Shape
        return [p.mesh for p in obj.parts], [p.label for p in obj.parts], getattr(obj, "name", "")
    if hasattr(obj, "part_meshes"):  # SlotGraph, AssembledShape
        meshes = list(obj.part_meshes)
        labels = list(getattr(obj, "part_labels", None) or ["part"] * len(meshes))
        return meshes, labels, getattr(obj, "name", "")
    meshes = list(obj)
    return meshes, ["part"] * len(meshes), ""


def mesh_centres(meshes) -> np.ndarray:
    """(N, 3) centres of the parts' axis-aligned boxes."""
    return np.array([np.asarray(m.bounds, float).mean(0) for m in meshes]).reshape(-1, 3)


def bounds_of(meshes) -> np.ndarray:
    """(2, 3) box around all meshes."""
    b = np.stack([np.asarray(m.bounds, float) for m in meshes])
    return np.stack([b[:, 0].min(0), b[:, 1].max(0)])


def explode_offsets(centres: np.ndarray, amount: float) -> np.ndarray:
    """Per-part shifts of an exploded view: each part moves ``amount`` times its centre's offset
    from the middle of all centres (0 = the shape as it is).  Pulls touching slots apart so that
    contact edges, which join slot centres, become visible lines."""
    centres = np.asarray(centres, float).reshape(-1, 3)
    if amount == 0 or len(centres) == 0:
        return np.zeros_like(centres)
    middle = 0.5 * (centres.min(0) + centres.max(0))
    return float(amount) * (centres - middle)


def box_segments(lo, hi) -> np.ndarray:
    """(12, 2, 3) edges of the box [lo, hi]."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    corners = np.array([[(hi if c >> k & 1 else lo)[k] for k in range(3)] for c in range(8)])
    return corners[_BOX_EDGES]


def slot_boxes_world(graph, offsets=None) -> tuple[np.ndarray, np.ndarray]:
    """(S, 3) low and high corners of every slot's AABB in world pose: part centre + features 0:6
    (the first AABB feature of Sec. 4.1 is in a frame centred on the part's box)."""
    f = np.asarray(graph.features, float).reshape(-1, 12)
    base = np.asarray(graph.part_centres, float)[graph.slot_part]
    if offsets is not None:
        base = base + np.asarray(offsets, float)[graph.slot_part]
    return base + f[:, 0:3], base + f[:, 3:6]


def slot_centres(graph, offsets=None) -> np.ndarray:
    """(S, 3) slot box centres in world pose (``graph.slot_centres_world()`` plus explode shifts)."""
    lo, hi = slot_boxes_world(graph, offsets)
    return 0.5 * (lo + hi)


def edge_segments(centres: np.ndarray, edges) -> np.ndarray:
    """(E, 2, 3) segments between the centres of each edge's two slots."""
    edges = np.asarray(edges, np.int64).reshape(-1, 2)
    return np.asarray(centres, float)[edges].reshape(-1, 2, 3)


def outline_segments(mesh, angle_deg: float = 25.0) -> np.ndarray:
    """(k, 2, 3) the mesh's feature lines: edges whose faces meet at more than ``angle_deg``.

    A box gives its 12 edges (not the triangle diagonals), a cylinder its two rims.
    """
    v = np.asarray(mesh.vertices, float)
    if len(mesh.faces) == 0:
        return np.zeros((0, 2, 3))
    sharp = mesh.face_adjacency_edges[mesh.face_adjacency_angles > np.radians(angle_deg)]
    return v[np.asarray(sharp, np.int64)].reshape(-1, 2, 3)
