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
