"""The widget of the assembly optimizer (Sec. 6): a slider over its trajectory."""

from __future__ import annotations

import ipywidgets as ipw
import numpy as np

from ..palette import part_colour
from ..scene import bounds_of
from .pieces import HEIGHT, PART_OPACITY, WIDTH, View, legend_html, make_renderer, mesh_object


class AssemblyView(View):
    """What ``show_assembly`` returns; ``.show_frame(k)`` moves the slider to trajectory frame k."""

    def show_frame(self, k: int):
        self.controls["frame"].value = int(k)


def show_assembly(assembled, width: int = WIDTH, height: int = HEIGHT) -> AssemblyView:
    """An AssembledShape with a slider over its optimisation trajectory (``assemble(..., trajectory=True)``):
    the parts slide (and stretch) from their start into place.  Each part is one pythreejs mesh in
    its own frame, posed by setting its ``position`` (translation) and ``scale`` (Sec. 6's T_i)."""
    import trimesh

    g = assembled.graph
    frames = assembled.trajectory or [(len(assembled.loss_curve), assembled.translations, assembled.scales)]
    parts = []
    for i, mesh in enumerate(g.part_meshes):
        local = trimesh.Trimesh(np.asarray(mesh.vertices) - g.part_centres[i], np.asarray(mesh.faces), process=False)
        parts.append(mesh_object(local, part_colour(i), PART_OPACITY + 0.3))
    everything = [assembled.pose_mesh(i, t, s) for _, t, s in frames for i in range(g.num_parts)]
    renderer = make_renderer(parts, bounds_of(everything), width, height)
    slider = ipw.IntSlider(
        value=len(frames) - 1, min=0, max=len(frames) - 1, description="frame", continuous_update=True
    )
    info = ipw.HTML()
    curve = assembled.loss_curve

    def apply(change=None):
        it, t, s = frames[slider.value]
        for obj, ti, si in zip(parts, t, s):
            obj.position = tuple(map(float, ti))
            obj.scale = tuple(map(float, si))
        loss = curve[min(it, len(curve) - 1)] if len(curve) else assembled.loss
        info.value = f"iteration {it}, loss {loss:.3g}"

    slider.observe(apply, "value")
    apply()
    legend = ipw.HTML(legend_html(g.part_labels))
    return AssemblyView(
        [ipw.HBox([slider, info]), renderer, legend],
        summary=f"{g.name!r}: {g.num_parts} parts, {len(frames)} frames",
        renderer=renderer,
        objects={"parts": parts},
        controls={"frame": slider},
    )
