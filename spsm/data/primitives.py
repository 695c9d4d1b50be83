"""Closed triangle meshes of the toy dataset's solids: boxes and frusta (cylinders are frusta).

A primitive is 8 numbers, ``(cx, cy, cz, sx, sy, sz, rot_z, rot_y)``: the centre, the size in the
solid's own frame, and two rotations applied in that order (about z, then about y, radians).
A box has extents ``(sx, sy, sz)``.  A frustum stands on the local y axis with height ``sy``,
bottom diameter ``sx`` and top diameter ``sz`` (a cylinder has ``sx == sz``).
"""

from __future__ import annotations

import numpy as np
import trimesh

BOX, FRUSTUM = 0, 1
SEGMENTS = 24  # divisible by 4, so a quarter turn maps a frustum's vertices onto themselves


def rotation(rot_z: float, rot_y: float) -> np.ndarray:
    """The 3x3 matrix that turns by ``rot_z`` about z, then by ``rot_y`` about y."""
    cz, sz = np.cos(rot_z), np.sin(rot_z)
    cy, sy = np.cos(rot_y), np.sin(rot_y)
    rz = np.array([[cz, -sz, 0.0], [sz, cz, 0.0], [0.0, 0.0, 1.0]])
    ry = np.array([[cy, 0.0, sy], [0.0, 1.0, 0.0], [-sy, 0.0, cy]])
    return ry @ rz


def _box(size):
    sx, sy, sz = np.asarray(size, float) / 2
    v = np.array([[x, y, z] for x in (-sx, sx) for y in (-sy, sy) for z in (-sz, sz)])
    f = np.array(
        [
            [0, 1, 3],
            [0, 3, 2],
            [4, 6, 7],
            [4, 7, 5],
            [0, 4, 5],
            [0, 5, 1],
            [2, 3, 7],
            [2, 7, 6],
            [0, 2, 6],
            [0, 6, 4],
            [1, 5, 7],
            [1, 7, 3],
        ]
    )
    return v, f


def _frustum(size):
    rb, h, rt = size[0] / 2, size[1] / 2, size[2] / 2
    a = np.linspace(0.0, 2 * np.pi, SEGMENTS, endpoint=False)
    ring = np.stack([np.cos(a), np.zeros_like(a), np.sin(a)], 1)
    bottom = ring * [rb, 0, rb] + [0, -h, 0]
    top = ring * [rt, 0, rt] + [0, h, 0]
    v = np.vstack([bottom, top, [[0, -h, 0], [0, h, 0]]])
    n = SEGMENTS
    i = np.arange(n)
    j = (i + 1) % n
    side = np.concatenate([np.stack([i, n + j, j], 1), np.stack([i, n + i, n + j], 1)])
    caps = np.concatenate([np.stack([np.full(n, 2 * n), i, j], 1), np.stack([np.full(n, 2 * n + 1), n + j, n + i], 1)])
    return v, np.concatenate([side, caps])


def primitive_mesh(kind: int, params) -> trimesh.Trimesh:
    """The closed, outward-facing mesh of one primitive in world pose."""
    params = np.asarray(params, float)
    v, f = (_box if kind == BOX else _frustum)(params[3:6])
    v = v @ rotation(params[6], params[7]).T + params[:3]
    return trimesh.Trimesh(vertices=v, faces=f, process=False)
