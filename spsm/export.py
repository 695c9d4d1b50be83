"""Writing assembled shapes to .glb, .obj or .ply (through trimesh), parts coloured in insertion order.

Colours are the paper's (Tableau 10, then the rest of Tableau 20; part 0 blue), one per part, as
face colours so that every format keeps them.  They are read from matplotlib's ``tab10`` and the
light half of ``tab20`` -- the same colours as ``spsm.viz.palette`` (a test checks it) -- because
nothing upstream of the pictures imports ``spsm.viz``.  Files are written atomically.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh

from .data.atomic import atomic_path
from .errors import SpsmError


def part_colour(i: int) -> tuple[float, float, float]:
    """The i-th part colour in insertion order: Tableau 10, then Tableau 20's light shades, then again."""
    from matplotlib import colormaps

    k = i % 20
    rgb = colormaps["tab10"](k) if k < 10 else colormaps["tab20"](2 * (k - 10) + 1)
    return tuple(float(c) for c in rgb[:3])


FORMATS = (".glb", ".obj", ".ply")


def coloured_parts(meshes) -> list[trimesh.Trimesh]:
    """Copies of ``meshes`` with part i painted in the i-th palette colour."""
    out = []
    for i, mesh in enumerate(meshes):
        m = trimesh.Trimesh(vertices=np.asarray(mesh.vertices), faces=np.asarray(mesh.faces), process=False)
        rgba = np.array([*(np.array(part_colour(i)) * 255).round(), 255], np.uint8)
        m.visual = trimesh.visual.ColorVisuals(m, face_colors=np.tile(rgba, (len(m.faces), 1)))
        out.append(m)
    return out


def export_meshes(meshes, path) -> Path:
    """Write part meshes (one colour each) to ``path``; the suffix picks the format."""
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix not in FORMATS:
        raise SpsmError(f"cannot export to {path}: the format must be one of {', '.join(FORMATS)}.")
    parts = coloured_parts(meshes)
    if suffix == ".glb":
        scene = trimesh.Scene()
        for i, m in enumerate(parts):
            scene.add_geometry(m, node_name=f"part_{i:02d}", geom_name=f"part_{i:02d}")
        data = scene.export(file_type="glb")
    else:  # .obj and .ply hold one mesh: concatenate, keeping each part's face colours
        data = trimesh.util.concatenate(parts).export(file_type=suffix[1:])
    with atomic_path(path) as tmp:
        Path(tmp).write_bytes(data if isinstance(data, bytes) else data.encode())
    return path


def export_assembled(assembled, path) -> Path:
    """Write an ``AssembledShape`` (its parts in the assembled pose) to .glb, .obj or .ply."""
    return export_meshes(assembled.part_meshes, path)
