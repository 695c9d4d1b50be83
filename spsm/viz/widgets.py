"""Interactive 3D views (pythreejs + ipywidgets): one display function per object kind.

- ``show_shape(shape)``: the parts in the paper's colours (blue = part 0), an explode slider.
- ``show_slot_graph(graph)``: the parts, slot boxes, contact edges and part edges (Sec. 4.1), with
  check boxes for each kind, an explode slider and a part picker that shows that part's clique
  (Sec. 5): its slots are filled and drawn thick, its part edges drawn, everything else dimmed.

Every pythreejs call of the package lives in this file (pythreejs is unmaintained: another back
end may replace it), so the reusable pieces are here too:
``mesh_object`` (a trimesh as a coloured, optionally translucent pythreejs mesh), ``line_segments``
(fat lines, one colour or per-vertex colours), ``box_wireframe``, ``box_fill`` and ``make_renderer``
(scene + lights + camera + OrbitControls sized for a notebook).  Display functions return a
``View``: an ``ipywidgets.VBox`` whose text repr is a one-line summary (no memory addresses), with
``.renderer``, ``.scene``, ``.camera``, ``.objects`` (name -> pythreejs objects) and ``.controls``
(name -> ipywidgets) for tests and for code that drives the view.
"""

from __future__ import annotations

import ipywidgets as ipw
import numpy as np
import pythreejs as p3

from .palette import mix, part_colour, rgb_to_hex
from .scene import as_parts, bounds_of, box_segments, edge_segments, explode_offsets, mesh_centres, slot_boxes_world

WIDTH, HEIGHT = 560, 420
WHITE, BLACK = (1.0, 1.0, 1.0), (0.0, 0.0, 0.0)
PART_OPACITY = 0.55      # parts are translucent so that slot boxes inside them show
DIM_OPACITY = 0.12       # parts outside the picked clique
DIM = 0.85               # dimmed line colours move this far towards white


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


class ShapeView(View):
    """What ``show_shape`` returns."""


class SlotGraphView(View):
    """What ``show_slot_graph`` returns; ``.highlight(i)`` picks part i's clique (-1 or None: none)."""

    def highlight(self, part):
        self.controls["part"].value = -1 if part is None else int(part)


# ------------------------------------------------------------------------------ generic pieces
def _hex(colour) -> str:
    return colour if isinstance(colour, str) else rgb_to_hex(colour)


def mesh_object(mesh, colour, opacity: float = 1.0, transparent: bool | None = None, position=(0, 0, 0)):
    """A trimesh as a flat-shaded pythreejs Mesh (non-indexed: one normal per face).

    ``transparent`` defaults to ``opacity < 1``; pass True if the opacity will be lowered later.
    """
    v = np.asarray(mesh.vertices, np.float32)
    f = np.asarray(mesh.faces, np.int64)
    pos = v[f].reshape(-1, 3)
    nrm = np.repeat(np.asarray(mesh.face_normals, np.float32), 3, axis=0)
    geom = p3.BufferGeometry(attributes={
        "position": p3.BufferAttribute(pos, normalized=False),
        "normal": p3.BufferAttribute(nrm, normalized=False),
    })
    material = p3.MeshLambertMaterial(color=_hex(colour), opacity=float(opacity), side="DoubleSide",
                                      transparent=bool(opacity < 1 if transparent is None else transparent),
                                      depthWrite=bool(opacity >= 1))
    return p3.Mesh(geom, material, position=tuple(map(float, position)))


def _segment_arrays(segments):
    seg = np.asarray(segments, np.float32).reshape(-1, 2, 3)
    return seg if len(seg) else np.zeros((1, 2, 3), np.float32)   # three.js dislikes empty geometry


def line_segments(segments, colour=BLACK, linewidth: float = 1.5, colours=None):
    """Fat line segments (k, 2, 3) in one ``colour``, or per segment ``colours`` (k, 3) RGB floats.

    ``linewidth`` is in pixels.  Update later with ``set_segments`` / ``set_segment_colours``.
    """
    seg = _segment_arrays(segments)
    if colours is None:
        geom = p3.LineSegmentsGeometry(positions=seg)
        material = p3.LineMaterial(color=_hex(colour), linewidth=float(linewidth))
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
    material = p3.MeshLambertMaterial(color=_hex(colour), opacity=float(opacity), transparent=True, depthWrite=False)
    return p3.Mesh(p3.BoxBufferGeometry(*map(float, size)), material, position=tuple(map(float, (lo + hi) / 2)))


def make_renderer(objects, bounds, width: int = WIDTH, height: int = HEIGHT, background: str = "white"):
    """A Renderer showing ``objects`` around ``bounds`` (2, 3): ambient + camera-mounted light,
    a perspective camera from the front-left, a little above (y up), and OrbitControls."""
    bounds = np.asarray(bounds, float)
    centre = bounds.mean(0)
    radius = max(float(np.linalg.norm(bounds[1] - bounds[0])) / 2, 1e-3)
    direction = np.array([-0.75, 0.55, 1.2])
    eye = centre + 2.9 * radius * direction / np.linalg.norm(direction)
    light = p3.DirectionalLight(color="white", intensity=0.55, position=(0.3, 1.0, 0.5))
    camera = p3.PerspectiveCamera(position=tuple(map(float, eye)), up=(0.0, 1.0, 0.0), fov=40,
                                  aspect=width / height, near=radius / 50, far=radius * 50, children=[light])
    scene = p3.Scene(children=[*objects, camera, p3.AmbientLight(color="white", intensity=0.6)],
                     background=background)
    controls = p3.OrbitControls(controlling=camera, target=tuple(map(float, centre)))
    camera.lookAt(tuple(map(float, centre)))
    return p3.Renderer(camera=camera, scene=scene, controls=[controls], width=width, height=height,
                       antialias=True)


def _explode_slider(description="explode"):
    return ipw.FloatSlider(value=0.0, min=0.0, max=1.0, step=0.05, description=description,
                           continuous_update=True, readout_format=".2f")


# ------------------------------------------------------------------------------ display functions
def show_shape(shape, width: int = WIDTH, height: int = HEIGHT) -> ShapeView:
    """A Shape (or SlotGraph, or list of meshes) in 3D: parts in palette colours, an explode slider."""
    meshes, labels, name = as_parts(shape)
    if not meshes:
        raise ValueError("show_shape() needs a shape with at least one part.")
    parts = [mesh_object(m, part_colour(i), PART_OPACITY + 0.3) for i, m in enumerate(meshes)]
    centres = mesh_centres(meshes)
    renderer = make_renderer(parts, bounds_of(meshes), width, height)
    explode = _explode_slider()

    def on_explode(change):
        for obj, off in zip(parts, explode_offsets(centres, change["new"])):
            obj.position = tuple(map(float, off))

    explode.observe(on_explode, "value")
    legend = ipw.HTML(_legend_html(labels))
    view = ShapeView([ipw.HBox([explode]), renderer, legend],
                     summary=f"{name!r}: {len(meshes)} parts", renderer=renderer,
                     objects={"parts": parts}, controls={"explode": explode})
    return view


def _legend_html(labels, picked=None) -> str:
    items = []
    for i, label in enumerate(labels):
        weight = "bold" if picked == i else "normal"
        items.append(f'<span style="white-space:nowrap;font-weight:{weight}">'
                     f'<span style="color:{part_colour(i, as_hex=True)}">&#9632;</span> {i} {label}</span>')
    return '<div style="font-size:12px;line-height:1.6">' + " &nbsp; ".join(items) + "</div>"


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
    meshes = list(graph.part_meshes)
    centres = np.asarray(graph.part_centres, float)
    slot_part = np.asarray(graph.slot_part, np.int64)
    lo, hi = slot_boxes_world(graph)
    local_lo, local_hi = lo - centres[slot_part], hi - centres[slot_part]   # relative to the part centre
    slot_mid = 0.5 * (lo + hi)
    pe = np.asarray(graph.part_edges, np.int64).reshape(-1, 2)
    ce = np.asarray(graph.contact_edges, np.int64).reshape(-1, 2)

    # Everything of part i sits in a Group placed at its centre, so explode moves the group only.
    parts, wires, fills, part_lines, groups, edge_count = [], [], [], [], [], []
    for i in range(n):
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
        part_lines.append(line_segments(edge_segments(slot_mid - centres[i], mine),
                                        (0.3, 0.3, 0.3), 1.5))
        children.append(part_lines[-1])
        groups.append(p3.Group(children=children, position=tuple(map(float, centres[i]))))
    wires = [w for _, w in sorted(wires, key=lambda t: t[0])]
    fills = [f for _, f in sorted(fills, key=lambda t: t[0])]
    contact = line_segments(edge_segments(slot_mid, ce), colours=np.zeros((len(ce), 3)), linewidth=2.5)

    renderer = make_renderer([*groups, contact], bounds_of(meshes), width, height)
    show_slots = ipw.Checkbox(value=True, description="slot boxes", indent=False)
    show_contacts = ipw.Checkbox(value=True, description="contact edges", indent=False)
    show_part_edges = ipw.Checkbox(value=False, description="part edges", indent=False)
    explode = _explode_slider()
    picker = ipw.Dropdown(options=[("none", -1)] + [(f"{i}: {graph.part_labels[i]}", i) for i in range(n)],
                          value=-1, description="clique of", layout=ipw.Layout(width="220px"))
    info = ipw.HTML()
    legend = ipw.HTML(_legend_html(graph.part_labels))

    def offsets():
        return explode_offsets(centres, explode.value)

    def on_explode(_=None):
        off = offsets()
        for g, c, o in zip(groups, centres, off):
            g.position = tuple(map(float, c + o))
        set_segments(contact, edge_segments(slot_mid + off[slot_part], ce))

    def apply(_=None):
        picked = picker.value
        mine = np.ones(s, bool) if picked < 0 else (slot_part == picked)
        for i, obj in enumerate(parts):
            obj.material.opacity = PART_OPACITY if picked < 0 or i == picked else DIM_OPACITY
        for k, (wire, fill) in enumerate(zip(wires, fills)):
            base = part_colour(int(slot_part[k]))
            wire.visible = bool(show_slots.value)
            wire.material.color = _hex(mix(base, BLACK, 0.3) if mine[k] else mix(base, WHITE, DIM))
            wire.material.linewidth = 3.0 if picked >= 0 and mine[k] else 1.5
            fill.visible = bool(show_slots.value and picked >= 0 and mine[k])
        for i, line in enumerate(part_lines):
            line.visible = bool(edge_count[i]) and (show_part_edges.value or picked == i)
            line.material.color = _hex((0.15, 0.15, 0.15) if picked in (-1, i) else mix((0.3, 0.3, 0.3), WHITE, DIM))
        contact.visible = bool(show_contacts.value and len(ce))
        touching = mine[ce].any(1) if len(ce) else np.zeros(0, bool)
        set_segment_colours(contact, [BLACK if t else mix(BLACK, WHITE, DIM) for t in touching])
        info.value = _clique_html(graph, picked)
        legend.value = _legend_html(graph.part_labels, picked if picked >= 0 else None)

    for w in (show_slots, show_contacts, show_part_edges, picker):
        w.observe(apply, "value")
    explode.observe(on_explode, "value")
    apply()

    controls = {"slots": show_slots, "contacts": show_contacts, "part_edges": show_part_edges,
                "explode": explode, "part": picker}
    objects = {"groups": groups, "parts": parts, "slot_boxes": wires, "slot_fills": fills,
               "part_edges": part_lines, "contact_edges": contact}
    bar = ipw.HBox([show_slots, show_contacts, show_part_edges, picker])
    summary = (f"{graph.name!r}: {n} parts, {s} slots, {len(ce)} contact edges, {len(pe)} part edges")
    return SlotGraphView([bar, ipw.HBox([explode, info]), renderer, legend], summary=summary,
                         renderer=renderer, objects=objects, controls=controls)


def _clique_html(graph, picked) -> str:
    if picked is None or picked < 0:
        return "<i>pick a part to see its clique</i>"
    slots = graph.slots_of(picked)
    others = ", ".join(str(int(graph.slot_other[k])) for k in slots) or "none"
    n_pe = int(sum(graph.slot_part[a] == picked for a, _ in np.asarray(graph.part_edges).reshape(-1, 2)))
    return (f"part {picked} ({graph.part_labels[picked]}): {len(slots)} slots, touching parts {others}; "
            f"{n_pe} part edges")


# ------------------------------------------------------------------------------ assembly (Sec. 6)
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
    slider = ipw.IntSlider(value=len(frames) - 1, min=0, max=len(frames) - 1, description="frame",
                           continuous_update=True)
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
    legend = ipw.HTML(_legend_html(g.part_labels))
    return AssemblyView([ipw.HBox([slider, info]), renderer, legend],
                        summary=f"{g.name!r}: {g.num_parts} parts, {len(frames)} frames", renderer=renderer,
                        objects={"parts": parts}, controls={"frame": slider})


# ------------------------------------------------------------------------------ retrieval (Sec. 5, Fig. 4)
GREY, GREEN, RED = (0.62, 0.62, 0.62), (0.17, 0.63, 0.17), (0.84, 0.15, 0.16)


class RetrievalView(View):
    """What ``show_retrieval`` returns; ``.show_target(flag)`` shows or hides the ground truth part
    next to the input."""

    def show_target(self, flag: bool = True):
        self.controls["target"].value = bool(flag)


def _slot_dots(points, radius, colour=RED):
    material = p3.MeshLambertMaterial(color=_hex(colour))
    geometry = p3.SphereBufferGeometry(radius=float(radius), widthSegments=10, heightSegments=8)
    return [p3.Mesh(geometry, material, position=tuple(map(float, q))) for q in np.asarray(points, float).reshape(-1, 3)]


def show_retrieval(step, candidates, width: int = 900, height: int = 260) -> RetrievalView:
    """The paper's Fig. 4 as one 3D scene: the input (G' grey, V_target red, the ground truth part
    green, toggled by a check box), then each candidate of ``candidates`` (``spsm.nn.inspect.retrieval_row``:
    the ground truth, then ranks 1 / 2 / 5 / 25 / 50 %) with its slots, side by side in a row, in their
    source pose.  A caption names the columns and their l(X_C).  Drag to orbit, scroll to zoom.

    Objects: ``columns`` (one Group per column), ``target`` (the ground truth part's mesh in the
    input column), ``slots`` (per column, its red slot dots).  Controls: ``target``.
    """
    from .scene import slot_centres

    g = step.graph
    parts = [int(p) for p in step.partial_parts]
    meshes = [g.part_meshes[p] for p in parts] + [g.part_meshes[int(step.target_part)]]
    if any(m is None for m in meshes):
        raise ValueError(f"{g.name or 'this graph'} has no meshes: give it meshes with "
                         "spsm.nn.inspect.with_meshes(step, spsm.load_toy(category, split)).")
    diag = float(np.linalg.norm(np.ptp(bounds_of(meshes), 0)))
    radius = 0.012 * diag
    cols = [("Input + GT", meshes, [GREY] * len(parts) + [GREEN],
             slot_centres(g)[np.asarray(step.target_slots, np.int64)])]
    for cand in candidates:
        c = cand.clique
        cols.append((cand.title, list(c.part_meshes), [GREEN if cand.is_target else part_colour(0)] * c.num_parts,
                     slot_centres(c)))
    groups, slot_objs, target_obj, x, everything = [], [], None, 0.0, []
    gap = 0.25 * diag
    for k, (_, ms, colours, dots) in enumerate(cols):
        b = bounds_of(ms)
        shift = np.array([x - b[0, 0], 0.0, -0.5 * (b[0, 2] + b[1, 2])])
        objs = [mesh_object(m, colour, PART_OPACITY + 0.15, transparent=True) for m, colour in zip(ms, colours)]
        if k == 0:
            target_obj = objs[-1]
        dot_objs = _slot_dots(dots, radius)
        slot_objs.append(dot_objs)
        groups.append(p3.Group(children=[*objs, *dot_objs], position=tuple(map(float, shift))))
        everything.append(b + shift)
        x += float(b[1, 0] - b[0, 0]) + gap
    allb = np.stack([np.min([e[0] for e in everything], 0), np.max([e[1] for e in everything], 0)])
    renderer = make_renderer(groups, allb, width, height)
    # look at the row from the front, a little above, far enough to see all of it
    centre = allb.mean(0)
    span = float(allb[1, 0] - allb[0, 0])
    dist = 0.55 * span / (width / height * np.tan(np.radians(renderer.camera.fov) / 2))
    renderer.camera.position = tuple(map(float, centre + dist * np.array([0.0, 0.3, 1.0])))
    renderer.camera.lookAt(tuple(map(float, centre)))
    renderer.controls[0].target = tuple(map(float, centre))
    show_gt = ipw.Checkbox(value=True, description="ground truth part in the input", indent=False)

    def apply(_=None):
        target_obj.visible = bool(show_gt.value)

    show_gt.observe(apply, "value")
    apply()
    caption = ipw.HTML('<div style="font-size:12px">' + " &nbsp;|&nbsp; ".join(
        ["<b>Input + GT</b>"] + [f"<b>{c.title}</b> l = {c.nll:.1f}" for c in candidates]) + "</div>")
    summary = f"{g.name!r}: {len(step.target_slots)} target slots, {len(candidates)} candidates"
    return RetrievalView([show_gt, renderer, caption], summary=summary, renderer=renderer,
                         objects={"columns": groups, "target": target_obj, "slots": slot_objs},
                         controls={"target": show_gt})


# ------------------------------------------------------------------------------ generation (Sec. 5, supp. B)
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
    from .generation import candidate_lines, step_title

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
    dots = _slot_dots(mid, 0.018 * diag)
    ce_all = np.asarray(final.contact_edges, np.int64).reshape(-1, 2)
    contacts = line_segments(np.zeros((0, 2, 3)), BLACK, 2.0)
    chosen = line_segments(np.zeros((0, 2, 3)), GREEN, 4.0)

    # the candidates' row, to the right of the shape
    cand_groups, everything, x = {}, [bounds], float(bounds[1, 0]) + 0.3 * diag
    entries = sorted({int(c.entry) for f in steps for c in f.trace.candidates[:top]}) if candidate_meshes else []
    slots_per_row = max([min(top, len(f.trace.candidates)) for f in steps] or [0])
    column_x = []
    for j in range(slots_per_row):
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
        everything.append(np.array([[column_x[0] - half, mid_y - half, mid_z - half],
                                    [column_x[-1] + half, mid_y + half, mid_z + half]]))
    allb = np.stack([np.min([b[0] for b in everything], 0), np.max([b[1] for b in everything], 0)])
    renderer = make_renderer([*parts, *dots, contacts, chosen, *cand_groups.values()], allb, width, height)
    slider = ipw.IntSlider(value=0, min=0, max=len(steps), description="step", continuous_update=True)
    info = ipw.HTML()
    colour_of = {None: GREEN}

    def apply(_=None):
        k = slider.value
        end = k >= len(steps)
        frame = frames[-1] if end else steps[k]
        st = frame.trace
        n_before = frame.graph.num_parts
        shown = n_before + (1 if not end and frame.new_part is not None else 0)
        for i, obj in enumerate(parts):
            obj.visible = i < shown
            obj.material.color = _hex(GREEN if (not end and i == frame.new_part) else part_colour(i))
        target = set() if end else {int(s) for s in st.v_target}
        for s, dot in enumerate(dots):
            dot.visible = s in target
        n_edges = len(frame.graph.contact_edges)
        set_segments(contacts, edge_segments(mid, ce_all[:n_edges]))
        contacts.visible = bool(n_edges)
        mine = [] if end or st.chosen is None else [(a, b) for a, b, _ in st.edges]
        set_segments(chosen, edge_segments(mid, np.asarray(mine, np.int64).reshape(-1, 2)))
        chosen.visible = bool(mine)
        for g in cand_groups.values():
            g.visible = False
        if not end:
            for j, c in enumerate(st.candidates[:top]):
                g = cand_groups.get(int(c.entry))
                if g is None:
                    continue
                g.visible = True
                g.position = (float(column_x[j]), float(bounds.mean(0)[1]), float(bounds.mean(0)[2]))
                colour = GREY if not c.evaluated else colour_of.get(c.reason, RED)
                g.children[0].material.color = _hex(colour)
        if end:
            info.value = f"<b>end</b>: {n_before} parts, {n_edges} contact edges"
        else:
            lines = "<br>".join(candidate_lines(st, top))
            picks = ", ".join(f"{w.slot} (p_next {w.p_next:.2f})" for w in st.where)
            info.value = (f"<b>{step_title(st)}</b><br>V_target: {picks or 'none'}<br>"
                          f"<span style='font-family:monospace;font-size:11px'>{lines}</span>")

    slider.observe(apply, "value")
    apply()
    legend = ipw.HTML('<div style="font-size:12px">red spheres: target slots &nbsp; green: the part attached '
                      'at this step (and its edges) &nbsp; right: the first candidates tried '
                      '(green kept, red rejected, grey not tried)</div>')
    summary = f"{final.name!r}: {len(steps)} steps, {final.num_parts} parts, {len(entries)} candidate meshes"
    return GenerationView([ipw.HBox([slider, info]), renderer, legend], summary=summary, renderer=renderer,
                          objects={"parts": parts, "slot_dots": dots, "contacts": contacts, "chosen": chosen,
                                   "candidates": cand_groups}, controls={"step": slider})
