"""Widgets of a shape and of a slot graph (Sec. 4.1) with its part cliques (Sec. 5)."""

from __future__ import annotations

import ipywidgets as ipw
import numpy as np
import pythreejs as p3

from ..palette import mix, part_colour
from ..scene import as_parts, bounds_of, edge_segments, explode_offsets, mesh_centres, slot_boxes_world
from .pieces import (
    BLACK,
    DIM,
    DIM_OPACITY,
    HEIGHT,
    PART_OPACITY,
    WHITE,
    WIDTH,
    View,
    box_fill,
    box_wireframe,
    explode_slider,
    hex_colour,
    legend_html,
    line_segments,
    make_renderer,
    mesh_object,
    set_segment_colours,
    set_segments,
)


class ShapeView(View):
    """What ``show_shape`` returns."""


class SlotGraphView(View):
    """What ``show_slot_graph`` returns; ``.highlight(i)`` picks part i's clique (-1 or None: none)."""

    def highlight(self, part):
        self.controls["part"].value = -1 if part is None else int(part)


def show_shape(shape, width: int = WIDTH, height: int = HEIGHT) -> ShapeView:
    """A Shape (or SlotGraph, or list of meshes) in 3D: parts in palette colours, an explode slider."""
    meshes, labels, name = as_parts(shape)
    if not meshes:
        raise ValueError("show_shape() needs a shape with at least one part.")
    parts = [mesh_object(m, part_colour(i), PART_OPACITY + 0.3) for i, m in enumerate(meshes)]
    centres = mesh_centres(meshes)
    renderer = make_renderer(parts, bounds_of(meshes), width, height)
    explode = explode_slider()

    def on_explode(change):
        for obj, off in zip(parts, explode_offsets(centres, change["new"])):
            obj.position = tuple(map(float, off))

    explode.observe(on_explode, "value")
    legend = ipw.HTML(legend_html(labels))
    view = ShapeView(
        [ipw.HBox([explode]), renderer, legend],
        summary=f"{name!r}: {len(meshes)} parts",
        renderer=renderer,
        objects={"parts": parts},
        controls={"explode": explode},
    )
    return view


def show_slot_graph(graph, width: int = WIDTH, height: int = HEIGHT) -> SlotGraphView:
    """A SlotGraph in 3D (Sec. 4.1) with toggles and a part picker that shows a part clique (Sec. 5).

    Controls: ``slots`` / ``contacts`` / ``part_edges`` check boxes (slot boxes, contact edges,
    part edges), ``explode`` (pull parts apart so contact edges become visible), ``part`` (a
    dropdown: -1 = none, else the part whose clique is highlighted).
    Objects: ``groups`` (one Group per part, moved by explode), ``parts`` (meshes), ``slot_boxes``
    (wireframes), ``slot_fills`` (solid boxes, shown for the picked part's slots), ``part_edges``
    (one line object per part), ``contact_edges`` (one line object, coloured per edge).
    """
    n, s = graph.num_parts, graph.num_slots
    centres = np.asarray(graph.part_centres, float)
    slot_part = np.asarray(graph.slot_part, np.int64)
    lo, hi = slot_boxes_world(graph)
    slot_mid = 0.5 * (lo + hi)
    pe = np.asarray(graph.part_edges, np.int64).reshape(-1, 2)
    ce = np.asarray(graph.contact_edges, np.int64).reshape(-1, 2)
    objects, edge_count = _slot_graph_objects(graph, lo, hi)
    groups, contact = objects["groups"], objects["contact_edges"]

    renderer = make_renderer([*groups, contact], bounds_of(list(graph.part_meshes)), width, height)
    controls = {
        "slots": ipw.Checkbox(value=True, description="slot boxes", indent=False),
        "contacts": ipw.Checkbox(value=True, description="contact edges", indent=False),
        "part_edges": ipw.Checkbox(value=False, description="part edges", indent=False),
        "explode": explode_slider(),
        "part": ipw.Dropdown(
            options=[("none", -1)] + [(f"{i}: {graph.part_labels[i]}", i) for i in range(n)],
            value=-1,
            description="clique of",
            layout=ipw.Layout(width="220px"),
        ),
    }
    info = ipw.HTML()
    legend = ipw.HTML(legend_html(graph.part_labels))

    def on_explode(_=None):
        off = explode_offsets(centres, controls["explode"].value)
        for g, c, o in zip(groups, centres, off):
            g.position = tuple(map(float, c + o))
        set_segments(contact, edge_segments(slot_mid + off[slot_part], ce))

    def apply(_=None):
        _restyle_slot_graph(graph, objects, controls, edge_count, info, legend)

    for name in ("slots", "contacts", "part_edges", "part"):
        controls[name].observe(apply, "value")
    controls["explode"].observe(on_explode, "value")
    apply()

    bar = ipw.HBox([controls["slots"], controls["contacts"], controls["part_edges"], controls["part"]])
    summary = f"{graph.name!r}: {n} parts, {s} slots, {len(ce)} contact edges, {len(pe)} part edges"
    return SlotGraphView(
        [bar, ipw.HBox([controls["explode"], info]), renderer, legend],
        summary=summary,
        renderer=renderer,
        objects=objects,
        controls=controls,
    )


def _slot_graph_objects(graph, lo, hi) -> tuple[dict, list[int]]:
    """The pythreejs objects of ``show_slot_graph`` (its ``objects``) and the part-edge count per part.

    Everything of part i sits in a Group placed at its centre, so explode moves the group only.
    """
    meshes = list(graph.part_meshes)
    centres = np.asarray(graph.part_centres, float)
    slot_part = np.asarray(graph.slot_part, np.int64)
    local_lo, local_hi = lo - centres[slot_part], hi - centres[slot_part]  # relative to the part centre
    slot_mid = 0.5 * (lo + hi)
    pe = np.asarray(graph.part_edges, np.int64).reshape(-1, 2)
    ce = np.asarray(graph.contact_edges, np.int64).reshape(-1, 2)
    parts, wires, fills, part_lines, groups, edge_count = [], [], [], [], [], []
    for i in range(graph.num_parts):
        mesh = meshes[i].copy()
        mesh.apply_translation(-centres[i])
        parts.append(mesh_object(mesh, part_colour(i), PART_OPACITY, transparent=True))
        children = [parts[-1]]
        for k in np.flatnonzero(slot_part == i):
            wires.append((k, box_wireframe(local_lo[k], local_hi[k], mix(part_colour(i), BLACK, 0.3), 1.5)))
            fills.append((k, box_fill(local_lo[k], local_hi[k], part_colour(i), 0.45)))
            children += [wires[-1][1], fills[-1][1]]
        mine = pe[slot_part[pe[:, 0]] == i]
        edge_count.append(len(mine))
        part_lines.append(line_segments(edge_segments(slot_mid - centres[i], mine), (0.3, 0.3, 0.3), 1.5))
        children.append(part_lines[-1])
        groups.append(p3.Group(children=children, position=tuple(map(float, centres[i]))))
    wires = [w for _, w in sorted(wires, key=lambda t: t[0])]
    fills = [f for _, f in sorted(fills, key=lambda t: t[0])]
    contact = line_segments(edge_segments(slot_mid, ce), colours=np.zeros((len(ce), 3)), linewidth=2.5)
    objects = {
        "groups": groups,
        "parts": parts,
        "slot_boxes": wires,
        "slot_fills": fills,
        "part_edges": part_lines,
        "contact_edges": contact,
    }
    return objects, edge_count


def _restyle_slot_graph(graph, objects, controls, edge_count, info, legend):
    """Apply the check boxes and the picked clique of ``show_slot_graph`` to its objects."""
    slot_part = np.asarray(graph.slot_part, np.int64)
    ce = np.asarray(graph.contact_edges, np.int64).reshape(-1, 2)
    picked = controls["part"].value
    mine = np.ones(graph.num_slots, bool) if picked < 0 else (slot_part == picked)
    for i, obj in enumerate(objects["parts"]):
        obj.material.opacity = PART_OPACITY if picked < 0 or i == picked else DIM_OPACITY
    for k, (wire, fill) in enumerate(zip(objects["slot_boxes"], objects["slot_fills"])):
        base = part_colour(int(slot_part[k]))
        wire.visible = bool(controls["slots"].value)
        wire.material.color = hex_colour(mix(base, BLACK, 0.3) if mine[k] else mix(base, WHITE, DIM))
        wire.material.linewidth = 3.0 if picked >= 0 and mine[k] else 1.5
        fill.visible = bool(controls["slots"].value and picked >= 0 and mine[k])
    for i, line in enumerate(objects["part_edges"]):
        line.visible = bool(edge_count[i]) and (controls["part_edges"].value or picked == i)
        line.material.color = hex_colour((0.15, 0.15, 0.15) if picked in (-1, i) else mix((0.3, 0.3, 0.3), WHITE, DIM))
    contact = objects["contact_edges"]
    contact.visible = bool(controls["contacts"].value and len(ce))
    touching = mine[ce].any(1) if len(ce) else np.zeros(0, bool)
    set_segment_colours(contact, [BLACK if t else mix(BLACK, WHITE, DIM) for t in touching])
    info.value = _clique_html(graph, picked)
    legend.value = legend_html(graph.part_labels, picked if picked >= 0 else None)


def _clique_html(graph, picked) -> str:
    if picked is None or picked < 0:
        return "<i>pick a part to see its clique</i>"
    slots = graph.slots_of(picked)
    others = ", ".join(str(int(graph.slot_other[k])) for k in slots) or "none"
    n_pe = int(sum(graph.slot_part[a] == picked for a, _ in np.asarray(graph.part_edges).reshape(-1, 2)))
    return (
        f"part {picked} ({graph.part_labels[picked]}): {len(slots)} slots, touching parts {others}; {n_pe} part edges"
    )
