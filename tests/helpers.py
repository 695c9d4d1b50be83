"""Small constructors for hand-built test shapes."""

import numpy as np
import trimesh

import spsm


def box(lo, hi) -> trimesh.Trimesh:
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    m = trimesh.creation.box(extents=hi - lo)
    m.apply_translation((lo + hi) / 2)
    return m


def shape(*meshes, name="hand-made", parents=None) -> spsm.Shape:
    s = spsm.Shape.from_meshes(list(meshes), name=name)
    for i, p in enumerate(s.parts):
        p.parent = parents[i] if parents else f"node{i}"
    return s
