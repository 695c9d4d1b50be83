"""Stills of shapes and slot graphs (Sec. 4.1), alone or as a gallery.

A slot graph adds each slot's AABB as a wireframe in world pose (part centre + the slot's first
AABB feature), the slots as dots at their box centres, contact edges as black lines between the
centres of the two slots they join and part edges as dashed grey lines.  Artist gids:
``"part:i"`` (a part's Poly3DCollection), ``"outline:i"``, ``"slot:s"`` (a slot's wireframe),
``"slot-centres"``, ``"contact-edges"``, ``"part-edges"``.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ..palette import mix, part_colour
from ..scene import as_parts, edge_segments, explode_offsets, mesh_centres, slot_boxes_world, slot_centres
from .axes import (
    AZIM,
    BLACK,
    DIM,
    ELEV,
    draw_boxes,
    draw_meshes,
    draw_segments,
    exploded_bounds,
    finish_axes,
    new_axes,
    save_png,
)


def plot_shape(
    shape, ax=None, alpha=0.55, explode=0.0, title=None, elev=ELEV, azim=AZIM, outline=True, figsize=(4.5, 4.5)
):
    """A Shape (or a SlotGraph's parts, or a list of meshes): parts in palette colours.

    Returns ``(figure, axes)``.  ``explode`` > 0 pulls the parts apart (see ``scene.explode_offsets``).
    """
    meshes, _, name = as_parts(shape)
    fig, ax = new_axes(ax, figsize)
    offsets = explode_offsets(mesh_centres(meshes), explode)
    draw_meshes(ax, meshes, alpha=alpha, offsets=offsets, outline=outline)
    finish_axes(ax, exploded_bounds(meshes, offsets), elev, azim, name if title is None else title)
    return fig, ax


def plot_slot_graph(
    graph,
    ax=None,
    show_slots=True,
    show_contacts=True,
    show_part_edges=False,
    highlight_part=None,
    explode=0.0,
    alpha=0.3,
    title=None,
    elev=ELEV,
    azim=AZIM,
    figsize=(4.5, 4.5),
):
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
        colours = [
            mix(part_colour(p), BLACK, 0.3) if mine[k] else mix(part_colour(p), (1, 1, 1), DIM)
            for k, p in enumerate(graph.slot_part)
        ]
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
        line = draw_segments(
            ax,
            edge_segments(centres, pe[keep]),
            (0.35, 0.35, 0.35),
            0.9,
            gid="part-edges",
            linestyle=(0, (3, 2)),
            zorder=3,
        )
        if hp is not None:
            line.set_color([(0.2, 0.2, 0.2, 1.0) if mine[a] else (0.5, 0.5, 0.5, 0.12) for a, _ in pe[keep]])
    name = graph.name if title is None else title
    finish_axes(ax, exploded_bounds(meshes, offsets), elev, azim, name)
    return fig, ax


def gallery(items, ncols=4, titles=None, draw=None, path=None, size=2.6, dpi=110, suptitle=None, marks=None, **kwargs):
    """Several shapes or slot graphs in one figure, one 3D axes each; returns the figure.

    ``draw(item, ax=..., title=..., **kwargs)`` defaults to ``plot_slot_graph`` for objects with
    slots and ``plot_shape`` otherwise.  ``marks``: one ``spsm.viz.marks.shape_mark`` per item (or None
    for an unmarked one; a dict with just ``verdict``, ``parts`` and ``sources`` will do), each drawn as
    a frame and a symbol in the verdict's colour and a caption (artist gids ``frame:k``, ``verdict:k``,
    ``caption:k``).  With ``path`` the figure is also saved as a PNG, atomically.
    """
    items = list(items)
    if not items:
        raise ValueError("gallery() needs at least one shape or slot graph.")
    if marks is not None and len(marks) != len(items):
        raise ValueError(f"gallery() got {len(marks)} marks for {len(items)} shapes.")
    ncols = max(1, min(ncols, len(items)))
    nrows = -(-len(items) // ncols)
    fig = plt.figure(figsize=(size * ncols, size * nrows))
    axes = []
    for k, item in enumerate(items):
        ax = fig.add_subplot(nrows, ncols, k + 1, projection="3d", computed_zorder=False)
        fn = draw or (plot_slot_graph if hasattr(item, "slot_part") else plot_shape)
        title = None if titles is None else titles[k]
        fn(item, ax=ax, title=title, **kwargs)
        axes.append(ax)
    if suptitle:
        fig.suptitle(suptitle)
    # leave room above the first row for its (possibly multi-line) titles: ~0.2 inch a line
    lines = max([str(t).count("\n") + 1 for t in titles] if titles else [1]) + (1 if suptitle else 0)
    top = 1 - min(0.3, (0.2 * lines + 0.05) / (size * nrows))
    fig.subplots_adjust(left=0, right=1, bottom=0, top=top, wspace=0, hspace=0.08 * lines)
    for k, (ax, mark) in enumerate(zip(axes, marks or [None] * len(axes))):
        if mark is not None:
            draw_mark(fig, ax, mark, k)
    if path is not None:
        save_png(fig, path, dpi=dpi)
    return fig


def draw_mark(fig, ax, mark: dict, k: int = 0) -> None:
    """A shape's mark (``spsm.viz.marks``): a frame round its tile, its symbol top left, its caption below."""
    from matplotlib.patches import Rectangle

    from ..marks import mark_caption, shape_mark

    mark = shape_mark(mark["verdict"], mark["parts"], mark["sources"])  # symbol and colour from the verdict
    box = ax.get_position()
    inset = 0.004
    frame = Rectangle(
        (box.x0 + inset, box.y0 + inset),
        box.width - 2 * inset,
        box.height - 2 * inset,
        transform=fig.transFigure,
        fill=False,
        edgecolor=mark["colour"],
        linewidth=2.0,
        gid=f"frame:{k}",
    )
    fig.add_artist(frame)
    ax.text2D(
        0.05, 0.93, mark["symbol"], transform=ax.transAxes, color=mark["colour"], fontsize=18,
        fontweight="bold", va="top", gid=f"verdict:{k}",
    )  # fmt: skip
    ax.text2D(
        0.5, 0.03, mark_caption(mark), transform=ax.transAxes, color=mix(mark_rgb(mark), BLACK, 0.3),
        fontsize=7.5, ha="center", va="bottom", gid=f"caption:{k}",
    )  # fmt: skip


def mark_rgb(mark: dict):
    from ..palette import hex_to_rgb

    return hex_to_rgb(mark["colour"])
