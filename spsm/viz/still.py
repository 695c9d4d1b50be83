"""Matplotlib stills of shapes and slot graphs (for READMEs, notebooks and tests).

Every picture is a 3D axes with y as the vertical axis of the picture and equal aspect.  Parts are
translucent polygon collections in the paper's part colours (``palette.py``: blue = part 0);
slot graphs add each slot's AABB as a wireframe in world pose (part centre + the slot's first AABB
feature, Sec. 4.1), the slots as dots at their box centres, contact edges as black lines between
the centres of the two slots they join and part edges as dashed grey lines.

Artists carry a ``gid`` so that tests and later code can find them:
``"part:i"`` (a part's Poly3DCollection), ``"outline:i"``, ``"slot:s"`` (a slot's wireframe),
``"slot-centres"``, ``"contact-edges"``, ``"part-edges"``.

The small helpers (``new_axes``, ``draw_meshes``, ``draw_segments``, ``draw_boxes``,
``finish_axes``) are meant for reuse by further display functions (generation traces, assembly).
"""

from __future__ import annotations


import numpy as np
import matplotlib.pyplot as plt
from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

from ..data.atomic import atomic_path
from .palette import mix, part_colour
from .scene import (as_parts, box_segments, edge_segments, explode_offsets, mesh_centres,
                    outline_segments, slot_boxes_world, slot_centres)

ELEV, AZIM = 18.0, -55.0     # default view: a little from above, front-left (x right, z towards you)
BLACK = (0.0, 0.0, 0.0)
DIM = 0.85                    # how far dimmed colours move towards white


# ------------------------------------------------------------------------------ generic helpers
def new_axes(ax=None, figsize=(4.5, 4.5)):
    """``(figure, 3D axes)``: ``ax`` itself if given, else a new figure with one 3D axes."""
    if ax is not None:
        return ax.figure, ax
    fig = plt.figure(figsize=figsize)
    ax = fig.add_subplot(projection="3d", computed_zorder=False)
    return fig, ax


def draw_meshes(ax, meshes, colours=None, alpha=0.35, offsets=None, outline=True, alphas=None):
    """One translucent Poly3DCollection per mesh (gid ``part:i``), optionally with feature lines.

    ``colours`` defaults to the part palette in order; ``offsets`` (N, 3) shifts each mesh (exploded
    views); ``alphas`` overrides ``alpha`` per mesh.  Returns the polygon collections.
    """
    colours = colours or [part_colour(i) for i in range(len(meshes))]
    out = []
    for i, mesh in enumerate(meshes):
        shift = np.zeros(3) if offsets is None else np.asarray(offsets[i], float)
        v = np.asarray(mesh.vertices, float) + shift
        a = alpha if alphas is None else alphas[i]
        poly = Poly3DCollection(v[np.asarray(mesh.faces)], facecolors=[(*colours[i], a)],
                                edgecolors="none", linewidths=0.0, zorder=1)
        poly.set_gid(f"part:{i}")
        ax.add_collection3d(poly, autolim=False)
        out.append(poly)
        if outline:
            seg = outline_segments(mesh) + shift
            line = Line3DCollection(seg, colors=[(*mix(colours[i], BLACK, 0.35), min(1.0, 0.4 + a))],
                                    linewidths=0.6, zorder=1.5)
            line.set_gid(f"outline:{i}")
            ax.add_collection3d(line, autolim=False)
    return out


def draw_segments(ax, segments, colour=BLACK, linewidth=1.0, alpha=1.0, gid=None, linestyle="solid", zorder=3):
    """A Line3DCollection of (k, 2, 3) segments; returns it (also when empty, so callers can count)."""
    seg = np.asarray(segments, float).reshape(-1, 2, 3)
    rgba = colour if len(colour) == 4 else (*colour, alpha)
    line = Line3DCollection(seg, colors=[rgba], linewidths=linewidth, linestyles=linestyle, zorder=zorder)
    if gid:
        line.set_gid(gid)
    ax.add_collection3d(line, autolim=False)
    return line


def draw_boxes(ax, lows, highs, colours, linewidths=1.0, alphas=1.0, gids=None, zorder=2):
    """One wireframe Line3DCollection per box [lows[k], highs[k]]; returns them."""
    n = len(lows)
    lws = np.broadcast_to(np.asarray(linewidths, float), (n,))
    als = np.broadcast_to(np.asarray(alphas, float), (n,))
    out = []
    for k in range(n):
        out.append(draw_segments(ax, box_segments(lows[k], highs[k]), colours[k], lws[k], als[k],
                                 gid=None if gids is None else gids[k], zorder=zorder))
    return out


def finish_axes(ax, bounds, elev=ELEV, azim=AZIM, title=None, axis_off=True, margin=0.04, zoom=1.3):
    """Equal aspect around ``bounds`` (2, 3), y drawn as the vertical axis, optional title."""
    bounds = np.asarray(bounds, float)
    mid = bounds.mean(0)
    half = 0.5 * float((bounds[1] - bounds[0]).max()) * (1 + margin)
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(mid[2] - half, mid[2] + half)
    ax.set_box_aspect((1, 1, 1), zoom=zoom)
    ax.view_init(elev=elev, azim=azim, vertical_axis="y")
    if axis_off:
        ax.set_axis_off()
    else:
        ax.set_xlabel("x")
        ax.set_ylabel("y (up)")
        ax.set_zlabel("z")
    if title:
        ax.set_title(title, fontsize=9)
    return ax


def _exploded_bounds(meshes, offsets):
    b = np.stack([np.asarray(m.bounds, float) + o for m, o in zip(meshes, offsets)])
    return np.stack([b[:, 0].min(0), b[:, 1].max(0)])


# ------------------------------------------------------------------------------ display functions
def plot_shape(shape, ax=None, alpha=0.55, explode=0.0, title=None, elev=ELEV, azim=AZIM, outline=True,
               figsize=(4.5, 4.5)):
    """A Shape (or a SlotGraph's parts, or a list of meshes): parts in palette colours.

    Returns ``(figure, axes)``.  ``explode`` > 0 pulls the parts apart (see ``scene.explode_offsets``).
    """
    meshes, _, name = as_parts(shape)
    fig, ax = new_axes(ax, figsize)
    offsets = explode_offsets(mesh_centres(meshes), explode)
    draw_meshes(ax, meshes, alpha=alpha, offsets=offsets, outline=outline)
    finish_axes(ax, _exploded_bounds(meshes, offsets), elev, azim, name if title is None else title)
    return fig, ax


def plot_slot_graph(graph, ax=None, show_slots=True, show_contacts=True, show_part_edges=False,
                    highlight_part=None, explode=0.0, alpha=0.3, title=None, elev=ELEV, azim=AZIM,
                    figsize=(4.5, 4.5)):
    """A SlotGraph over its parts (Sec. 4.1): slot boxes, slot centres, contact and part edges.

    ``highlight_part=i`` shows part i's clique (Sec. 5): its mesh, its slots (thick, in its colour)
    and its part edges stand out; every other part, slot and edge is dimmed.  Contact edges of part
    i's slots stay dark: they are where the clique attaches.  Returns ``(figure, axes)``.
    """
    meshes = list(graph.part_meshes)
    n, s = graph.num_parts, graph.num_slots
    fig, ax = new_axes(ax, figsize)
    offsets = explode_offsets(np.asarray(graph.part_centres, float), explode)
    hp = None if highlight_part is None else int(highlight_part)
    if hp is not None and not 0 <= hp < n:
        raise IndexError(f"highlight_part={hp} is not a part of {graph.name or 'this graph'} ({n} parts).")
    mine = np.ones(s, bool) if hp is None else (graph.slot_part == hp)

    alphas = [alpha if hp is None or i == hp else 0.06 for i in range(n)]
    draw_meshes(ax, meshes, alphas=alphas, offsets=offsets)
    centres = slot_centres(graph, offsets)
    if show_slots and s:
        lo, hi = slot_boxes_world(graph, offsets)
        colours = [mix(part_colour(p), BLACK, 0.3) if mine[k] else mix(part_colour(p), (1, 1, 1), DIM)
                   for k, p in enumerate(graph.slot_part)]
        widths = np.where(mine, 1.2 if hp is None else 2.2, 0.6)
        draw_boxes(ax, lo, hi, colours, widths, 1.0, gids=[f"slot:{k}" for k in range(s)])
        dot_colours = [(*part_colour(p), 1.0 if mine[k] else 0.15) for k, p in enumerate(graph.slot_part)]
        sc = ax.scatter(*centres.T, s=10, c=dot_colours, depthshade=False, zorder=4)
        sc.set_gid("slot-centres")
    if show_contacts:
        ce = np.asarray(graph.contact_edges, np.int64).reshape(-1, 2)
        touches = mine[ce].any(1) if len(ce) else np.zeros(0, bool)
        line = draw_segments(ax, edge_segments(centres, ce), BLACK, 1.6, gid="contact-edges", zorder=3.5)
        if hp is not None:
            line.set_color([(0, 0, 0, 1.0 if t else 0.12) for t in touches])
    pe = np.asarray(graph.part_edges, np.int64).reshape(-1, 2)
    if show_part_edges or hp is not None:
        keep = np.ones(len(pe), bool) if show_part_edges else mine[pe[:, 0]]
        line = draw_segments(ax, edge_segments(centres, pe[keep]), (0.35, 0.35, 0.35), 0.9,
                             gid="part-edges", linestyle=(0, (3, 2)), zorder=3)
        if hp is not None:
            line.set_color([(0.2, 0.2, 0.2, 1.0) if mine[a] else (0.5, 0.5, 0.5, 0.12) for a, _ in pe[keep]])
    name = graph.name if title is None else title
    finish_axes(ax, _exploded_bounds(meshes, offsets), elev, azim, name)
    return fig, ax


def gallery(items, ncols=4, titles=None, draw=None, path=None, size=2.6, dpi=110, suptitle=None, **kwargs):
    """Several shapes or slot graphs in one figure, one 3D axes each; returns the figure.

    ``draw(item, ax=..., title=..., **kwargs)`` defaults to ``plot_slot_graph`` for objects with
    slots and ``plot_shape`` otherwise.  With ``path`` the figure is also saved as a PNG, atomically.
    """
    items = list(items)
    if not items:
        raise ValueError("gallery() needs at least one shape or slot graph.")
    ncols = max(1, min(ncols, len(items)))
    nrows = -(-len(items) // ncols)
    fig = plt.figure(figsize=(size * ncols, size * nrows))
    for k, item in enumerate(items):
        ax = fig.add_subplot(nrows, ncols, k + 1, projection="3d", computed_zorder=False)
        fn = draw or (plot_slot_graph if hasattr(item, "slot_part") else plot_shape)
        title = None if titles is None else titles[k]
        fn(item, ax=ax, title=title, **kwargs)
    if suptitle:
        fig.suptitle(suptitle)
    # leave room above the first row for its (possibly multi-line) titles: ~0.2 inch a line
    lines = max([str(t).count("\n") + 1 for t in titles] if titles else [1]) + (1 if suptitle else 0)
    top = 1 - min(0.3, (0.2 * lines + 0.05) / (size * nrows))
    fig.subplots_adjust(left=0, right=1, bottom=0, top=top, wspace=0, hspace=0.08 * lines)
    if path is not None:
        save_png(fig, path, dpi=dpi)
    return fig


def save_png(fig, path, dpi=110):
    """Write ``fig`` as a PNG at ``path`` atomically (temp file + rename); returns the path."""
    with atomic_path(path, suffix=".png") as tmp:
        fig.savefig(tmp, format="png", dpi=dpi)
    return path


# ------------------------------------------------------------------------------ assembly (Sec. 6)
def _frame_pose(assembled, frame):
    """(translations, scales) of trajectory frame ``frame`` (None: the final pose)."""
    if frame is None:
        return assembled.translations, assembled.scales
    _, t, s = assembled.trajectory[frame]
    return t, s


def plot_assembly(assembled, ax=None, frame=None, alpha=0.55, title=None, elev=ELEV, azim=AZIM, bounds=None,
                  figsize=(4.5, 4.5)):
    """An AssembledShape (Sec. 6): its parts in the assembled pose, or in trajectory frame ``frame``.

    Pass ``bounds`` to keep the same view across frames.  Returns ``(figure, axes)``.
    """
    t, s = _frame_pose(assembled, frame)
    meshes = [assembled.pose_mesh(i, t, s) for i in range(assembled.num_parts)]
    fig, ax = new_axes(ax, figsize)
    draw_meshes(ax, meshes, alpha=alpha)
    b = np.stack([np.min([m.bounds[0] for m in meshes], 0), np.max([m.bounds[1] for m in meshes], 0)])
    finish_axes(ax, b if bounds is None else bounds, elev, azim, assembled.graph.name if title is None else title)
    return fig, ax


def plot_contact_objective(graph, slot, translations=None, scales=None, ax=None, title=None, max_lines=150,
                           elev=ELEV, azim=AZIM, figsize=(4.5, 4.5)):
    """One term of the Sec. 6 objective drawn in 3D: slot ``slot`` (points p, coloured by the residual
    min_q |T_i p - T_j q| - d_o(p)) and its partner slot (grey points q), with a line from some p to
    its nearest q.  Poses default to the source pose.  Returns ``(figure, axes, residuals)``."""
    from scipy.spatial import cKDTree
    t = graph.part_centres if translations is None else np.asarray(translations)
    s = np.ones_like(t) if scales is None else np.asarray(scales)
    edge = [e for e in np.asarray(graph.contact_edges) if slot in e][0]
    other = int(edge[1] if edge[0] == slot else edge[0])
    i, j = int(graph.slot_part[slot]), int(graph.slot_part[other])
    p = graph.slot_points[slot] * s[i] + t[i]
    q = graph.slot_points[other] * s[j] + t[j]
    dist, near = cKDTree(q).query(p)
    residual = dist - graph.slot_dists[slot]
    fig, ax = new_axes(ax, figsize)
    ax.scatter(*q.T, s=3, c=[(0.55, 0.55, 0.55)], depthshade=False, zorder=2)
    limit = max(float(np.abs(residual).max()), 1e-6)
    sc = ax.scatter(*p.T, s=6, c=residual, cmap="coolwarm", vmin=-limit, vmax=limit, depthshade=False, zorder=3)
    sc.set_gid("slot-points")
    step = max(1, len(p) // max_lines)
    draw_segments(ax, np.stack([p[::step], q[near[::step]]], 1), BLACK, 0.5, alpha=0.6, gid="nearest", zorder=4)
    both = np.concatenate([p, q])
    finish_axes(ax, np.stack([both.min(0), both.max(0)]), elev, azim,
                title or f"slot {slot} (part {i}) against slot {other} (part {j})")
    fig.colorbar(sc, ax=ax, shrink=0.6, label="residual |T_i p - T_j q*| - d_o(p)")
    return fig, ax, residual


def plot_loss_curves(curves, labels=None, ax=None, config=None, figsize=(6.0, 3.2)):
    """Loss per iteration (log scale) of one or more runs, the scale turns of the schedule shaded."""
    if ax is None:
        fig, ax = plt.subplots(figsize=figsize)
    fig = ax.figure
    for k, curve in enumerate(curves):
        ax.semilogy(np.arange(len(curve)), np.maximum(curve, 1e-12), color=part_colour(k), lw=1.2,
                    label=None if labels is None else labels[k])
    if config is not None:
        start = config.translation_iterations
        for b in range(start, start + config.alternating_iterations, 2 * config.alternate_every):
            ax.axvspan(b, b + config.alternate_every, color=(0.9, 0.9, 0.9), zorder=0, lw=0)
    ax.set_xlabel("iteration")
    ax.set_ylabel("loss (Sec. 6 objective + scale prior)")
    if labels is not None:
        ax.legend(fontsize=8)
    return fig, ax


def plot_training_curves(histories: dict, path=None, dpi=100):
    """Training loss per step and the validation metric per epoch, one panel per module.

    ``histories`` maps a module name to its ``spsm.train.loop.History``; with ``path`` the figure is
    also written as a PNG (atomically).  Returns the figure.
    """
    names = list(histories)
    fig, axes = plt.subplots(1, len(names), figsize=(4.2 * len(names), 3.2), squeeze=False)
    for ax, name in zip(axes[0], names):
        h = histories[name]
        losses = np.asarray(h.losses, float)
        ax.plot(losses, color=part_colour(0), alpha=0.35, linewidth=0.8)
        if len(losses) >= 10:
            k = max(1, len(losses) // 20)
            smooth = np.convolve(losses, np.ones(k) / k, mode="valid")
            ax.plot(np.arange(k - 1, len(losses)), smooth, color=part_colour(0), linewidth=1.5)
        ax.set_xlabel("step")
        ax.set_ylabel("loss", color=part_colour(0))
        ax.set_title(name)
        if h.val:
            per_epoch = len(losses) / len(h.val)
            twin = ax.twinx()
            twin.plot((np.arange(len(h.val)) + 1) * per_epoch, h.val, "o-", color=part_colour(1))
            twin.set_ylabel("validation metric (0-100)", color=part_colour(1))
    fig.tight_layout()
    if path is not None:
        save_png(fig, path, dpi=dpi)
    return fig


# ------------------------------------------------------------------------------ encoder (Sec. 4.3)
ACTIVE = (0.84, 0.15, 0.16)          # the edges a round passes messages along (Tableau red)


def schematic_layout(graph, root=0):
    """Flat positions for drawing a small slot graph: ``(slot positions (S, 2), part centres (N, 2), radius)``.

    Parts are circles of radius 1 laid out as a tree: x = contact distance from part ``root``,
    parts at one distance stacked in y.  Each slot sits inside its part's circle, pushed towards
    the part it touches, so a contact edge is a short line between two circles and a part edge a
    chord inside one.  Slots towards one and the same part fan out.
    """
    n = graph.num_parts
    nbr = [set() for _ in range(n)]
    for a, b in graph.contacts:
        nbr[a].add(b)
        nbr[b].add(a)
    depth = {}
    for start in [root] + list(range(n)):                  # BFS, then any part the root cannot reach
        if start in depth:
            continue
        base = max(depth.values(), default=-1) + 1
        depth[start], queue = base, [start]
        while queue:
            i = queue.pop(0)
            for j in sorted(nbr[i]):
                if j not in depth:
                    depth[j] = depth[i] + 1
                    queue.append(j)
    levels = {}
    for i in range(n):
        levels.setdefault(depth[i], []).append(i)
    p = np.zeros((n, 2))
    for d, members in levels.items():
        for k, i in enumerate(members):
            p[i] = (3.0 * d, -3.0 * (k - (len(members) - 1) / 2))
    pos = np.zeros((graph.num_slots, 2))
    for i in range(n):
        slots = [int(s) for s in np.flatnonzero(graph.slot_part == i)]
        for rank, s in enumerate(slots):
            other = int(graph.slot_other[s])
            d = p[other] - p[i] if 0 <= other < n and other != i else np.zeros(2)
            if np.linalg.norm(d) < 1e-9:
                ang = 2 * np.pi * rank / max(len(slots), 1)
                d = np.array([np.cos(ang), np.sin(ang)])
            ang = np.arctan2(d[1], d[0])
            twins = [t for t in slots if graph.slot_other[t] == graph.slot_other[s]]
            if len(twins) > 1:
                ang += 0.6 * (twins.index(s) - (len(twins) - 1) / 2)
            pos[s] = p[i] + 0.62 * np.array([np.cos(ang), np.sin(ang)])
    return pos, p, 1.0


def plot_message_rounds(graph, rounds=4, source=None, known=None, ncols=None, size=2.4, labels=True):
    """One flat panel per message-passing round of the encoder (Sec. 4.3) on a small slot graph.

    Panel 0 is the initial embedding h^0; panel t (t = 1 .. ``rounds``) draws the edges round t passes
    messages along in red (part edges in odd rounds, contact edges in even rounds) and the others
    faint.  Slots are dots in their part's colour inside a circle per part (``schematic_layout``).
    ``source`` and ``known`` ((rounds + 1, S) bool, e.g. ``spsm.nn.inspect.reachable``) mark which
    slots have heard of slot ``source`` after each round: filled dots, the others hollow.
    Artists carry gids ``active:t`` (the round's edges) and ``slots:t``.  Returns ``(figure, axes)``.
    """
    pos, centres, r = schematic_layout(graph)
    pe = np.asarray(graph.part_edges, np.int64).reshape(-1, 2)
    ce = np.asarray(graph.contact_edges, np.int64).reshape(-1, 2)
    panels = rounds + 1
    lo, hi = centres.min(0) - 1.25 * r, centres.max(0) + np.array([1.25, 1.25]) * r
    lo[1] -= 0.5 * r                                        # room for the part labels
    aspect = (hi[1] - lo[1]) / (hi[0] - lo[0])
    ncols = ncols or min(panels, 3 if aspect < 0.6 else 5)
    nrows = -(-panels // ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(size * ncols, (size * aspect + 0.45) * nrows), squeeze=False)
    from matplotlib.collections import LineCollection
    from matplotlib.patches import Circle

    for t in range(panels):
        ax = axes[t // ncols][t % ncols]
        for i, c in enumerate(centres):
            ax.add_patch(Circle(c, r, facecolor=mix(part_colour(i), (1, 1, 1), 0.85), edgecolor=part_colour(i),
                                lw=1.0, zorder=0))
            if labels:
                ax.text(c[0], c[1] - 1.08 * r, f"{i} {graph.part_labels[i]}", ha="center", va="top", fontsize=7,
                        color=mix(part_colour(i), BLACK, 0.4))
        kind = None if t == 0 else ("part" if t % 2 == 1 else "contact")
        for edges, name, style in ((pe, "part", (0, (3, 2))), (ce, "contact", "solid")):
            if not len(edges):
                continue
            on = kind == name
            lc = LineCollection(pos[edges], colors=[ACTIVE if on else (0.6, 0.6, 0.6)], linewidths=2.4 if on else 0.8,
                                linestyles=style, alpha=1.0 if on else 0.5, zorder=2 if on else 1)
            if on:
                lc.set_gid(f"active:{t}")
            ax.add_collection(lc)
        face = [part_colour(p) for p in graph.slot_part]
        if known is not None:
            face = [part_colour(p) if known[t, s] else (1, 1, 1) for s, p in enumerate(graph.slot_part)]
        sc = ax.scatter(*pos.T, s=70, c=face, edgecolors=[part_colour(p) for p in graph.slot_part], linewidths=1.6,
                        zorder=3)
        sc.set_gid(f"slots:{t}")
        if source is not None:
            ax.scatter(*pos[source], s=220, marker="*", c=[BLACK], zorder=4)
        for s, q in enumerate(pos):
            ax.text(q[0], q[1] + 0.16 * r, str(s), fontsize=7, ha="center", va="bottom", zorder=5)
        if t == 0:
            title = "h^0 = f_init(x)"
        else:
            n_dir = 2 * len(pe if kind == "part" else ce)
            title = f"round {t}: {kind} edges\n({n_dir} messages)"
        ax.set_title(title, fontsize=9)
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_aspect("equal")
        ax.set_axis_off()
    for k in range(panels, nrows * ncols):
        axes[k // ncols][k % ncols].set_axis_off()
    fig.tight_layout()
    return fig, axes


# ------------------------------------------------------------------------------ where / what / how (Sec. 5)
GREY = (0.62, 0.62, 0.62)
GREEN = (0.17, 0.63, 0.17)
RED = (0.84, 0.15, 0.16)


def _step_meshes(graph, parts):
    meshes = [graph.part_meshes[int(i)] for i in parts]
    if any(m is None for m in meshes):
        raise ValueError(f"{graph.name or 'this graph'} has no meshes (a graph from toy_data/graphs?): "
                         "give it meshes with spsm.nn.inspect.with_meshes(graph, spsm.load_toy(category, split)).")
    return meshes


def plot_step(step, ax=None, show_target=True, colours="paper", title=None, slot_size=30, elev=ELEV, azim=AZIM,
              figsize=(3.0, 3.0)):
    """A teacher-forcing step (Sec. 5) as the paper's Fig. 4 draws its input: the parts of G' (grey),
    the centres of the slots V_target (red) and, with ``show_target``, the target part (green).

    ``colours="palette"`` draws G' in the part colours instead.  The step's graph needs meshes.
    Artists: ``part:i`` (gid by position in the drawing), ``target-slots``.  Returns ``(figure, axes)``.
    """
    g = step.graph
    parts = [int(p) for p in step.partial_parts]
    meshes = _step_meshes(g, parts)
    cols = [GREY] * len(parts) if colours == "paper" else [part_colour(p) for p in parts]
    if show_target:
        meshes = meshes + _step_meshes(g, [step.target_part])
        cols = cols + [GREEN]
    fig, ax = new_axes(ax, figsize)
    draw_meshes(ax, meshes, cols, alpha=0.35)
    centres = slot_centres(g)[np.asarray(step.target_slots, np.int64)]
    sc = ax.scatter(*centres.T, s=slot_size, c=[RED], depthshade=False, zorder=5)
    sc.set_gid("target-slots")
    finish_axes(ax, _exploded_bounds(meshes, np.zeros((len(meshes), 3))), elev, azim, title)
    return fig, ax


def plot_clique(clique, ax=None, colour=GREEN, title=None, slot_size=22, elev=ELEV, azim=AZIM, figsize=(3.0, 3.0)):
    """One part clique in its source pose: the part mesh and the centres of all its slots (red), Fig. 4."""
    meshes = _step_meshes(clique, range(clique.num_parts))
    fig, ax = new_axes(ax, figsize)
    draw_meshes(ax, meshes, [colour] * len(meshes), alpha=0.45)
    sc = ax.scatter(*slot_centres(clique).T, s=slot_size, c=[RED], depthshade=False, zorder=5)
    sc.set_gid("clique-slots")
    finish_axes(ax, _exploded_bounds(meshes, np.zeros((len(meshes), 3))), elev, azim, title)
    return fig, ax


def plot_retrieval(rows, size=1.9, path=None, dpi=110, nll=True):
    """The paper's Fig. 4: one row per query, ``rows`` = [(step, candidates)] with candidates from
    ``spsm.nn.inspect.retrieval_row`` (GT first, then ranks 1 / 2 / 5 / 25 / 50 %).

    Columns: Input (G' grey, V_target red), Input + GT (target part green), then each candidate
    alone with its slots (the ground truth green, the others blue; a candidate that *is* the ground
    truth is green too).  Titles give the rank and, with ``nll``, l(X_C).  Returns the figure.
    """
    rows = list(rows)
    if not rows:
        raise ValueError("plot_retrieval() needs at least one (step, candidates) row.")
    ncols = 2 + max(len(c) for _, c in rows)
    fig = plt.figure(figsize=(size * ncols, size * len(rows) + 0.35))
    for r, (step, cands) in enumerate(rows):
        def axis(k):
            return fig.add_subplot(len(rows), ncols, r * ncols + k + 1, projection="3d", computed_zorder=False)
        plot_step(step, ax=axis(0), show_target=False, title="Input" if r == 0 else None)
        plot_step(step, ax=axis(1), show_target=True, title="Input + GT" if r == 0 else None)
        for k, cand in enumerate(cands):
            head = cand.title
            if nll:
                head = f"{head}\nl = {cand.nll:.1f}"
            plot_clique(cand.clique, ax=axis(k + 2), colour=GREEN if cand.is_target else part_colour(0), title=head)
    fig.subplots_adjust(left=0, right=1, bottom=0, top=1 - 0.5 / (size * len(rows) + 0.35), wspace=0, hspace=0.15)
    if path is not None:
        save_png(fig, path, dpi=dpi)
    return fig


def plot_where_rollout(step, rollout, size=3.0, elev=ELEV, azim=AZIM, cmap="viridis"):
    """The where module's autoregression (Sec. 5) on one step, one 3D panel per step of ``rollout``
    (``spsm.nn.inspect.where_rollout``): G' in the part colours, each candidate slot (unattached,
    not yet chosen) a dot coloured by p_next (0 .. the largest p_next of the rollout) with its value,
    the slots chosen so far red squares, the true V_target ringed in black, p_continue in the title.  Returns ``(figure, axes list)``.
    """
    g = step.graph
    parts = [int(p) for p in step.partial_parts]
    meshes = _step_meshes(g, parts)
    centres = slot_centres(g)
    truth = set(int(v) for v in step.target_slots)
    fig = plt.figure(figsize=(size * len(rollout) + 0.6, size + 0.3))
    axes = []
    top = max([p for st in rollout for p in st.p_next.values()], default=1.0)
    norm = plt.Normalize(0.0, top)                       # colours span 0 .. the largest p_next shown
    colormap = plt.get_cmap(cmap)
    sc = None
    for k, st in enumerate(rollout):
        ax = fig.add_subplot(1, len(rollout), k + 1, projection="3d", computed_zorder=False)
        axes.append(ax)
        draw_meshes(ax, meshes, [part_colour(p) for p in parts], alpha=0.18)
        cand = sorted(st.p_next)
        if cand:
            pts = centres[cand]
            sc = ax.scatter(*pts.T, s=55, c=[st.p_next[v] for v in cand], cmap=colormap, norm=norm,
                            depthshade=False, zorder=5, edgecolors=[BLACK if v in truth else (1, 1, 1) for v in cand],
                            linewidths=[1.8 if v in truth else 0.5 for v in cand])
            sc.set_gid(f"p-next:{k}")
            for v, q in zip(cand, pts):
                ax.text(*q, f" {st.p_next[v]:.2f}", fontsize=7, zorder=6)
        if st.chosen:
            ch = ax.scatter(*centres[st.chosen].T, s=70, marker="s", c=[RED], depthshade=False, zorder=6,
                            edgecolors=[BLACK if v in truth else (1, 1, 1) for v in st.chosen], linewidths=1.5)
            ch.set_gid(f"chosen:{k}")
        what = "stop" if st.pick is None else f"next: slot {st.pick}"
        finish_axes(ax, _exploded_bounds(meshes, np.zeros((len(meshes), 3))), elev, azim,
                    f"step {k + 1}: |V^i| = {len(st.chosen)}\np_continue = {st.p_continue:.2f} -> {what}")
    if sc is not None:
        fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=colormap), ax=axes, shrink=0.6, label="p_next")
    return fig, axes


def plot_pair_matrix(matrix, row_labels=None, col_labels=None, truth=None, chosen=None, ax=None, title=None,
                     cmap="Blues", figsize=None):
    """The how module's pair probabilities (Sec. 5): rows are slots of V_target (and any extra slots
    of G'), columns the slots of the retrieved clique, each cell p(e_ij) with its value.

    ``truth``: (row, col) cells of E_target, outlined in green; ``chosen``: (row, col) cells of the
    one-to-one assignment, marked with a red dot.  The image has gid ``pairs``.  Returns ``(figure, axes)``.
    """
    m = np.asarray(matrix, float)
    if m.ndim != 2:
        raise ValueError(f"plot_pair_matrix() needs a 2D matrix, got shape {m.shape}.")
    own = ax is None
    if own:
        figsize = figsize or (2.6 + 0.8 * m.shape[1], 2.0 + 0.42 * m.shape[0])
        fig, ax = plt.subplots(figsize=figsize)
    fig = ax.figure
    im = ax.imshow(m, cmap=cmap, vmin=0.0, vmax=1.0, aspect="auto")
    im.set_gid("pairs")
    for (i, j), v in np.ndenumerate(m):
        ax.text(j, i, f"{v:.2f}", ha="center", va="center", fontsize=8, color="white" if v > 0.6 else "black")
    from matplotlib.patches import Rectangle
    for i, j in truth or []:
        rect = Rectangle((j - 0.5, i - 0.5), 1, 1, fill=False, edgecolor=GREEN, lw=2.5)
        rect.set_gid("truth")
        ax.add_patch(rect)
    if chosen:
        cc = np.asarray(list(chosen), float).reshape(-1, 2)
        dots = ax.scatter(cc[:, 1] + 0.3, cc[:, 0] - 0.3, s=25, c=[RED], zorder=3)
        dots.set_gid("chosen")
    ax.set_xticks(range(m.shape[1]), col_labels if col_labels is not None else [str(j) for j in range(m.shape[1])],
                  fontsize=8, rotation=30 if col_labels is not None else 0, ha="right" if col_labels is not None else "center",
                  rotation_mode="anchor")
    ax.set_yticks(range(m.shape[0]), row_labels if row_labels is not None else [str(i) for i in range(m.shape[0])],
                  fontsize=8)
    ax.set_xlabel("slot of the retrieved clique C_target")
    ax.set_ylabel("slot of G'")
    if title:
        ax.set_title(title, fontsize=9)
    fig.colorbar(im, ax=ax, shrink=0.8, label="p(e_ij)")
    if own:
        fig.tight_layout()
    return fig, ax


def plot_attachment(step, pairs, ax=None, explode=0.35, title=None, elev=ELEV, azim=AZIM, figsize=(4.0, 4.0)):
    """G' (grey) and the target clique (green) in their source pose, pulled apart by ``explode``, with
    the contact edges ``pairs`` ((slot of G', slot of the clique) as graph slot ids) drawn between the
    slot centres: green when the pair is in E_target, red otherwise (Sec. 5, how to attach).
    Artists: ``right-pairs``, ``wrong-pairs``.  Returns ``(figure, axes)``."""
    g = step.graph
    parts = [int(p) for p in step.partial_parts] + [int(step.target_part)]
    meshes = _step_meshes(g, parts)
    shift = np.zeros((g.num_parts, 3))
    centres_all = np.asarray(g.part_centres, float)
    d = centres_all[step.target_part] - centres_all[step.partial_parts].mean(0)
    norm = np.linalg.norm(d)
    shift[step.target_part] = explode * (d / norm if norm > 1e-9 else np.array([0.0, 1.0, 0.0])) * \
        float(np.ptp(centres_all, 0).max() or 1.0)
    fig, ax = new_axes(ax, figsize)
    draw_meshes(ax, meshes, [GREY] * (len(parts) - 1) + [GREEN], alpha=0.3, offsets=shift[parts])
    c = slot_centres(g, shift)
    truth = {(int(a), int(b)) for a, b in step.target_edges}
    right = [(a, b) for a, b in pairs if (int(a), int(b)) in truth]
    wrong = [(a, b) for a, b in pairs if (int(a), int(b)) not in truth]
    draw_segments(ax, edge_segments(c, np.asarray(right, np.int64)), GREEN, 2.2, gid="right-pairs", zorder=5)
    draw_segments(ax, edge_segments(c, np.asarray(wrong, np.int64)), RED, 2.2, gid="wrong-pairs", zorder=5)
    used = np.asarray(sorted({int(v) for pr in pairs for v in pr}), np.int64)
    if len(used):
        ax.scatter(*c[used].T, s=18, c=[BLACK], depthshade=False, zorder=6)
    finish_axes(ax, _exploded_bounds(meshes, shift[parts]), elev, azim, title)
    return fig, ax


def plot_embedding(points, labels, ranked=None, target=None, ax=None, title=None, figsize=(5.2, 4.2), top=10):
    """Part cliques in the what module's embedding space (Sec. 5: X_C = f_emb(h_C)), flattened to 2D
    (e.g. ``spsm.nn.inspect.pca_2d``): one dot per clique, coloured by part label (sorted labels in
    palette order).  ``ranked`` (bank indices, best first, e.g. ``Ranking.order``) rings the ``top``
    best candidates of one step in black; ``target`` (an index) marks the ground truth with a star.
    Artists: ``cliques``, ``top``, ``target``.  Returns ``(figure, axes)``."""
    pts = np.asarray(points, float).reshape(-1, 2)
    names = sorted(set(labels))
    colour = {n: part_colour(k) for k, n in enumerate(names)}
    if ax is None:
        fig, ax = plt.subplots(figsize=figsize)
    fig = ax.figure
    sc = ax.scatter(pts[:, 0], pts[:, 1], s=9, c=[colour[l] for l in labels], alpha=0.6, linewidths=0)
    sc.set_gid("cliques")
    if ranked is not None:
        best = np.asarray(ranked[:top], np.int64)
        ring = ax.scatter(pts[best, 0], pts[best, 1], s=60, facecolors="none", edgecolors=[BLACK], linewidths=1.2)
        ring.set_gid("top")
    if target is not None:
        star = ax.scatter(*pts[int(target)], s=220, marker="*", c=[colour[labels[int(target)]]], edgecolors=[BLACK],
                          linewidths=1.0, zorder=5)
        star.set_gid("target")
    for n in names:
        ax.scatter([], [], s=25, c=[colour[n]], label=n)
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.0, 0.5), frameon=False)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_xlabel("principal axis 1")
    ax.set_ylabel("principal axis 2")
    if title:
        ax.set_title(title, fontsize=9)
    fig.tight_layout()
    return fig, ax
