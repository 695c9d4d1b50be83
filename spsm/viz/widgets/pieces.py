"""The pieces every widget is built from: a ``View`` (an ``ipywidgets.VBox`` whose text repr is a
one-line summary, no memory addresses) and the pythreejs objects the views share.

``mesh_object`` (a trimesh as a coloured, optionally translucent pythreejs mesh), ``line_segments``
(fat lines, one colour or per-vertex colours), ``box_wireframe``, ``box_fill``, ``slot_dots`` and
``make_renderer`` (scene + lights + camera + OrbitControls sized for a notebook).
"""

from __future__ import annotations

import ipywidgets as ipw
import numpy as np
import pythreejs as p3

from ..palette import part_colour, rgb_to_hex
from ..scene import box_segments

WIDTH, HEIGHT = 560, 420
WHITE, BLACK = (1.0, 1.0, 1.0), (0.0, 0.0, 0.0)
GREY, GREEN, RED = (0.62, 0.62, 0.62), (0.17, 0.63, 0.17), (0.84, 0.15, 0.16)
PART_OPACITY = 0.55  # parts are translucent so that slot boxes inside them show
DIM_OPACITY = 0.12  # parts outside the picked clique
DIM = 0.85  # dimmed line colours move this far towards white


class View(ipw.VBox):
    """A VBox holding a 3D view and its controls; ``repr`` is a one-line summary."""

    def __init__(self, children, summary: str, renderer, objects: dict, controls: dict, **kwargs):
        super().__init__(children, **kwargs)
        self.summary = summary
        self.renderer = renderer
        self.scene = renderer.scene
        self.camera = renderer.camera
        self.objects = objects
        self.controls = controls

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.summary})"


def hex_colour(colour) -> str:
    """``colour`` as ``"#rrggbb"`` (RGB floats, or a string passed through)."""
    return colour if isinstance(colour, str) else rgb_to_hex(colour)


def mesh_object(mesh, colour, opacity: float = 1.0, transparent: bool | None = None, position=(0, 0, 0)):
    """A trimesh as a flat-shaded pythreejs Mesh (non-indexed: one normal per face).

    ``transparent`` defaults to ``opacity < 1``; pass True if the opacity will be lowered later.
    """
    v = np.asarray(mesh.vertices, np.float32)
    f = np.asarray(mesh.faces, np.int64)
    pos = v[f].reshape(-1, 3)
    nrm = np.repeat(np.asarray(mesh.face_normals, np.float32), 3, axis=0)
    geom = p3.BufferGeometry(
        attributes={
            "position": p3.BufferAttribute(pos, normalized=False),
            "normal": p3.BufferAttribute(nrm, normalized=False),
        }
    )
    material = p3.MeshLambertMaterial(
        color=hex_colour(colour),
        opacity=float(opacity),
        side="DoubleSide",
        transparent=bool(opacity < 1 if transparent is None else transparent),
        depthWrite=bool(opacity >= 1),
    )
    return p3.Mesh(geom, material, position=tuple(map(float, position)))


def _segment_arrays(segments):
    seg = np.asarray(segments, np.float32).reshape(-1, 2, 3)
    return seg if len(seg) else np.zeros((1, 2, 3), np.float32)  # three.js dislikes empty geometry


def line_segments(segments, colour=BLACK, linewidth: float = 1.5, colours=None):
    """Fat line segments (k, 2, 3) in one ``colour``, or per segment ``colours`` (k, 3) RGB floats.

    ``linewidth`` is in pixels.  Update later with ``set_segments`` / ``set_segment_colours``.
    """
    seg = _segment_arrays(segments)
    if colours is None:
        geom = p3.LineSegmentsGeometry(positions=seg)
        material = p3.LineMaterial(color=hex_colour(colour), linewidth=float(linewidth))
    else:
        geom = p3.LineSegmentsGeometry(positions=seg, colors=_segment_colour_array(colours, len(seg)))
        material = p3.LineMaterial(linewidth=float(linewidth), vertexColors="VertexColors")
    return p3.LineSegments2(geom, material)


def _segment_colour_array(colours, k):
    c = np.asarray(colours, np.float32).reshape(-1, 3)
    if len(c) == 0:
        c = np.ones((k, 3), np.float32)
    return np.repeat(c[:, None, :], 2, axis=1)


def set_segments(line, segments):
    """Move the end points of a ``line_segments`` object."""
    line.geometry.positions = _segment_arrays(segments)


def set_segment_colours(line, colours):
    """Recolour a per-vertex-coloured ``line_segments`` object, (k, 3) RGB floats."""
    line.geometry.colors = _segment_colour_array(colours, len(line.geometry.positions))


def box_wireframe(lo, hi, colour=BLACK, linewidth: float = 1.5):
    """The 12 edges of the box [lo, hi] as fat lines."""
    return line_segments(box_segments(lo, hi), colour, linewidth)


def box_fill(lo, hi, colour, opacity: float = 0.35):
    """A translucent solid box [lo, hi] (used to make picked slots stand out)."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    size = np.maximum(hi - lo, 1e-4)
    material = p3.MeshLambertMaterial(
        color=hex_colour(colour), opacity=float(opacity), transparent=True, depthWrite=False
    )
    return p3.Mesh(p3.BoxBufferGeometry(*map(float, size)), material, position=tuple(map(float, (lo + hi) / 2)))


def make_renderer(objects, bounds, width: int = WIDTH, height: int = HEIGHT, background: str = "white"):
    """A Renderer showing ``objects`` around ``bounds`` (2, 3): ambient + camera-mounted light,
    a perspective camera from the front-left, a little above (y up), and OrbitControls.

    The objects sit in a Group moved by minus the centre of ``bounds``, so the orbit turns about the scene's
    origin: OrbitControls faces its camera towards the origin when the browser makes it, and ``lookAt`` is a
    message only a live frontend carries out, so a view drawn from saved widget state without a kernel
    (``spsm course --html``) shows the same first frame as JupyterLab."""
    bounds = np.asarray(bounds, float)
    centre = bounds.mean(0)
    radius = max(float(np.linalg.norm(bounds[1] - bounds[0])) / 2, 1e-3)
    direction = np.array([-0.75, 0.55, 1.2])
    eye = 2.9 * radius * direction / np.linalg.norm(direction)
    light = p3.DirectionalLight(color="white", intensity=0.55, position=(0.3, 1.0, 0.5))
    camera = p3.PerspectiveCamera(
        position=tuple(map(float, eye)),
        up=(0.0, 1.0, 0.0),
        fov=40,
        aspect=width / height,
        near=radius / 50,
        far=radius * 50,
        children=[light],
    )
    content = p3.Group(children=list(objects), position=tuple(map(float, -centre)))
    scene = p3.Scene(children=[content, camera, p3.AmbientLight(color="white", intensity=0.6)], background=background)
    controls = p3.OrbitControls(controlling=camera, target=(0.0, 0.0, 0.0))
    camera.lookAt((0.0, 0.0, 0.0))
    return p3.Renderer(camera=camera, scene=scene, controls=[controls], width=width, height=height, antialias=True)


def explode_slider(description="explode"):
    return ipw.FloatSlider(
        value=0.0, min=0.0, max=1.0, step=0.05, description=description, continuous_update=True, readout_format=".2f"
    )


def legend_html(labels, picked=None) -> str:
    items = []
    for i, label in enumerate(labels):
        weight = "bold" if picked == i else "normal"
        items.append(
            f'<span style="white-space:nowrap;font-weight:{weight}">'
            f'<span style="color:{part_colour(i, as_hex=True)}">&#9632;</span> {i} {label}</span>'
        )
    return '<div style="font-size:12px;line-height:1.6">' + " &nbsp; ".join(items) + "</div>"


def figure_png(fig, dpi: int = 100) -> bytes:
    """A matplotlib figure as PNG bytes (for an ``ipywidgets.Image``), the figure closed afterwards.

    An Image widget shows a figure that a callback redraws without capturing display output, which
    only a live frontend does (nbval and other headless kernels would print it into the cell)."""
    import io

    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    plt.close(fig)
    return buf.getvalue()


def slot_dots(points, radius, colour=RED):
    """One small sphere per point, e.g. at slot centres."""
    material = p3.MeshLambertMaterial(color=hex_colour(colour))
    geometry = p3.SphereBufferGeometry(radius=float(radius), widthSegments=10, heightSegments=8)
    return [
        p3.Mesh(geometry, material, position=tuple(map(float, q))) for q in np.asarray(points, float).reshape(-1, 3)
    ]
