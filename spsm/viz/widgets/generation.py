"""The widget of a generation trace (Sec. 5, supp. C): a slider over its steps."""

from __future__ import annotations

import ipywidgets as ipw
import numpy as np
import pythreejs as p3

from ..palette import part_colour
from ..scene import bounds_of, edge_segments, slot_boxes_world
from .pieces import (
    BLACK,
    GREEN,
    GREY,
    PART_OPACITY,
    RED,
    View,
    hex_colour,
    line_segments,
    make_renderer,
    mesh_object,
    set_segments,
    slot_dots,
)


class GenerationView(View):
    """What ``show_generation`` returns; ``.show_step(k)`` moves the slider (k = number of steps: the end)."""

    def show_step(self, k: int):
        self.controls["step"].value = int(k)


def show_generation(frames, candidate_meshes=None, top: int = 3, width: int = 760, height: int = 420) -> GenerationView:
    """A generation trace step by step (``spsm.generate.replay.replay(trace, bank, geometry=...)``).

    An IntSlider runs over the steps (0 .. number of steps; the last value is the end state).  At
    step k: G' in the part colours, the target slots V_target as red spheres, the part the step
    attached in green, the contact edges made so far in black and the step's chosen edges in green.
    With ``candidate_meshes`` (entry -> mesh, ``spsm.generate.replay.candidate_meshes``) the step's
    first ``top`` candidates stand in a row to the right: green = kept, red = rejected by rule 2,
    grey = not tried; the caption gives their NLL and verdicts.

    Objects: ``parts``, ``slot_dots``, ``contacts``, ``chosen``, ``candidates`` (entry -> Group).
    Controls: ``step``.
    """
    steps = [f for f in frames if f.step is not None]
    final = frames[-1].graph
    if any(m is None for m in final.part_meshes):
        raise ValueError("the replayed graphs have no meshes: replay the trace with geometry=<a hydrated graph>.")
    meshes = list(final.part_meshes)
    parts = [mesh_object(m, part_colour(i), PART_OPACITY + 0.2, transparent=True) for i, m in enumerate(meshes)]
    bounds = bounds_of(meshes)
    diag = float(np.linalg.norm(bounds[1] - bounds[0]))
    centres = slot_boxes_world(final)
    mid = 0.5 * (centres[0] + centres[1])
    dots = slot_dots(mid, 0.018 * diag)
    ce_all = np.asarray(final.contact_edges, np.int64).reshape(-1, 2)
    contacts = line_segments(np.zeros((0, 2, 3)), BLACK, 2.0)
    chosen = line_segments(np.zeros((0, 2, 3)), GREEN, 4.0)
    cand_groups, column_x, allb = _candidate_row(steps, candidate_meshes, top, bounds, diag)
    renderer = make_renderer([*parts, *dots, contacts, chosen, *cand_groups.values()], allb, width, height)
    slider = ipw.IntSlider(value=0, min=0, max=len(steps), description="step", continuous_update=True)
    info = ipw.HTML()
    objects = {"parts": parts, "slot_dots": dots, "contacts": contacts, "chosen": chosen, "candidates": cand_groups}

    def apply(_=None):
        _show_step(slider.value, frames, steps, objects, (mid, ce_all, column_x, bounds), top, info)

    slider.observe(apply, "value")
    apply()
    legend = ipw.HTML(
        '<div style="font-size:12px">red spheres: target slots &nbsp; green: the part attached '
        "at this step (and its edges) &nbsp; right: the first candidates tried "
        "(green kept, red rejected, grey not tried)</div>"
    )
    summary = f"{final.name!r}: {len(steps)} steps, {final.num_parts} parts, {len(cand_groups)} candidate meshes"
    return GenerationView(
        [ipw.HBox([slider, info]), renderer, legend],
        summary=summary,
        renderer=renderer,
        objects=objects,
        controls={"step": slider},
    )


def _candidate_row(steps, candidate_meshes, top, bounds, diag):
    """The candidates' row, to the right of the shape: ``(entry -> hidden Group, column x positions,
    bounds of the shape and the row)``."""
    cand_groups, everything, x = {}, [bounds], float(bounds[1, 0]) + 0.3 * diag
    entries = sorted({int(c.entry) for f in steps for c in f.trace.candidates[:top]}) if candidate_meshes else []
    slots_per_row = max([min(top, len(f.trace.candidates)) for f in steps] or [0])
    column_x = []
    for _ in range(slots_per_row):
        column_x.append(x)
        x += 0.6 * diag
    for e in entries:
        m = candidate_meshes[e]
        b = np.asarray(m.bounds, float)
        local = m.copy()
        local.apply_translation(-b.mean(0))
        obj = mesh_object(local, GREY, 0.8, transparent=True)
        cand_groups[e] = p3.Group(children=[obj], visible=False)
    if column_x:
        half = 0.25 * diag
        mid_y, mid_z = float(bounds.mean(0)[1]), float(bounds.mean(0)[2])
        everything.append(
            np.array(
                [[column_x[0] - half, mid_y - half, mid_z - half], [column_x[-1] + half, mid_y + half, mid_z + half]]
            )
        )
    allb = np.stack([np.min([b[0] for b in everything], 0), np.max([b[1] for b in everything], 0)])
    return cand_groups, column_x, allb


def _show_step(k, frames, steps, objects, layout, top, info):
    """Show step ``k`` (``len(steps)``: the end state) of ``show_generation``'s view."""
    from ..generation import candidate_lines, step_title

    mid, ce_all, column_x, bounds = layout
    end = k >= len(steps)
    frame = frames[-1] if end else steps[k]
    st = frame.trace
    n_before = frame.graph.num_parts
    shown = n_before + (1 if not end and frame.new_part is not None else 0)
    for i, obj in enumerate(objects["parts"]):
        obj.visible = i < shown
        obj.material.color = hex_colour(GREEN if (not end and i == frame.new_part) else part_colour(i))
    target = set() if end else {int(s) for s in st.v_target}
    for s, dot in enumerate(objects["slot_dots"]):
        dot.visible = s in target
    n_edges = len(frame.graph.contact_edges)
    set_segments(objects["contacts"], edge_segments(mid, ce_all[:n_edges]))
    objects["contacts"].visible = bool(n_edges)
    mine = [] if end or st.chosen is None else [(a, b) for a, b, _ in st.edges]
    set_segments(objects["chosen"], edge_segments(mid, np.asarray(mine, np.int64).reshape(-1, 2)))
    objects["chosen"].visible = bool(mine)
    for g in objects["candidates"].values():
        g.visible = False
    if not end:
        for j, c in enumerate(st.candidates[:top]):
            g = objects["candidates"].get(int(c.entry))
            if g is None:
                continue
            g.visible = True
            g.position = (float(column_x[j]), float(bounds.mean(0)[1]), float(bounds.mean(0)[2]))
            # kept candidates (no rejection reason) green, rejected red, untried grey
            colour = GREY if not c.evaluated else (GREEN if c.reason is None else RED)
            g.children[0].material.color = hex_colour(colour)
    if end:
        info.value = f"<b>end</b>: {n_before} parts, {n_edges} contact edges"
    else:
        lines = "<br>".join(candidate_lines(st, top))
        picks = ", ".join(f"{w.slot} (p_next {w.p_next:.2f})" for w in st.where)
        info.value = (
            f"<b>{step_title(st)}</b><br>V_target: {picks or 'none'}<br>"
            f"<span style='font-family:monospace;font-size:11px'>{lines}</span>"
        )
