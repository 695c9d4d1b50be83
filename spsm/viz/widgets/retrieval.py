"""The widget of the what module's retrieval (Sec. 5, the paper's Fig. 4) as one 3D row."""

from __future__ import annotations

import ipywidgets as ipw
import numpy as np
import pythreejs as p3

from ..palette import part_colour
from ..scene import bounds_of, slot_centres
from .pieces import GREEN, GREY, PART_OPACITY, View, make_renderer, mesh_object, slot_dots


class RetrievalView(View):
    """What ``show_retrieval`` returns; ``.show_target(flag)`` shows or hides the ground truth part
    next to the input."""

    def show_target(self, flag: bool = True):
        self.controls["target"].value = bool(flag)


def _columns(step, candidates, meshes) -> list[tuple]:
    """(title, meshes, colours, slot dots) of the input column, then of each candidate."""
    g, parts = step.graph, step.partial_parts
    cols = [
        ("Input + GT", meshes, [GREY] * len(parts) + [GREEN], slot_centres(g)[np.asarray(step.target_slots, np.int64)])
    ]
    for cand in candidates:
        c = cand.clique
        colours = [GREEN if cand.is_target else part_colour(0)] * c.num_parts
        cols.append((cand.title, list(c.part_meshes), colours, slot_centres(c)))
    return cols


def _face_the_row(renderer, allb, width: int, height: int) -> None:
    """Look at the row from the front, a little above, far enough to see all of it (``make_renderer`` has put the
    row's centre at the scene's origin, which the orbit turns about)."""
    span = float(allb[1, 0] - allb[0, 0])
    dist = 0.55 * span / (width / height * np.tan(np.radians(renderer.camera.fov) / 2))
    renderer.camera.position = tuple(map(float, dist * np.array([0.0, 0.3, 1.0])))
    renderer.camera.lookAt((0.0, 0.0, 0.0))


def show_retrieval(step, candidates, width: int = 900, height: int = 260) -> RetrievalView:
    """The paper's Fig. 4 as one 3D scene: the input (G' grey, V_target red, the ground truth part
    green, toggled by a check box), then each candidate of ``candidates`` (``spsm.nn.inspect_what.retrieval_row``:
    the ground truth, then ranks 1 / 2 / 5 / 25 / 50 %) with its slots, side by side in a row, in their
    source pose.  A caption names the columns and their l(X_C).  Drag to orbit, scroll to zoom.

    Objects: ``columns`` (one Group per column), ``target`` (the ground truth part's mesh in the
    input column), ``slots`` (per column, its red slot dots).  Controls: ``target``.
    """
    g = step.graph
    parts = [int(p) for p in step.partial_parts]
    meshes = [g.part_meshes[p] for p in parts] + [g.part_meshes[int(step.target_part)]]
    if any(m is None for m in meshes):
        raise ValueError(
            f"{g.name or 'this graph'} has no meshes: give it meshes with "
            "spsm.nn.inspect_graph.with_meshes(step, spsm.load_toy(category, split))."
        )
    diag = float(np.linalg.norm(np.ptp(bounds_of(meshes), 0)))
    radius = 0.012 * diag
    cols = _columns(step, candidates, meshes)
    groups, slot_objs, target_obj, x, everything = [], [], None, 0.0, []
    gap = 0.25 * diag
    for k, (_, ms, colours, dots) in enumerate(cols):
        b = bounds_of(ms)
        shift = np.array([x - b[0, 0], 0.0, -0.5 * (b[0, 2] + b[1, 2])])
        objs = [mesh_object(m, colour, PART_OPACITY + 0.15, transparent=True) for m, colour in zip(ms, colours)]
        if k == 0:
            target_obj = objs[-1]
        dot_objs = slot_dots(dots, radius)
        slot_objs.append(dot_objs)
        groups.append(p3.Group(children=[*objs, *dot_objs], position=tuple(map(float, shift))))
        everything.append(b + shift)
        x += float(b[1, 0] - b[0, 0]) + gap
    allb = np.stack([np.min([e[0] for e in everything], 0), np.max([e[1] for e in everything], 0)])
    renderer = make_renderer(groups, allb, width, height)
    _face_the_row(renderer, allb, width, height)
    show_gt = ipw.Checkbox(value=True, description="ground truth part in the input", indent=False)

    def apply(_=None):
        target_obj.visible = bool(show_gt.value)

    show_gt.observe(apply, "value")
    apply()
    caption = ipw.HTML(
        '<div style="font-size:12px">'
        + " &nbsp;|&nbsp; ".join(["<b>Input + GT</b>"] + [f"<b>{c.title}</b> l = {c.nll:.1f}" for c in candidates])
        + "</div>"
    )
    summary = f"{g.name!r}: {len(step.target_slots)} target slots, {len(candidates)} candidates"
    return RetrievalView(
        [show_gt, renderer, caption],
        summary=summary,
        renderer=renderer,
        objects={"columns": groups, "target": target_obj, "slots": slot_objs},
        controls={"target": show_gt},
    )
