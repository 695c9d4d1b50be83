"""The drawing conventions every matplotlib still shares, and the helpers that keep them.

Every 3D picture has y as the vertical axis of the picture and equal aspect (``finish_axes``).
Parts are translucent polygon collections in the paper's part colours (``palette.py``: blue =
part 0) with darker feature lines (``draw_meshes``); slots, edges and boxes are line collections.
Artists carry a ``gid`` so that tests and later code can find them.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

from ...data.atomic import atomic_path
from ..palette import mix, part_colour
from ..scene import box_segments, outline_segments

ELEV, AZIM = 18.0, -55.0  # default view: a little from above, front-left (x right, z towards you)
BLACK = (0.0, 0.0, 0.0)
DIM = 0.85  # how far dimmed colours move towards white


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
        poly = Poly3DCollection(
            v[np.asarray(mesh.faces)], facecolors=[(*colours[i], a)], edgecolors="none", linewidths=0.0, zorder=1
        )
        poly.set_gid(f"part:{i}")
        ax.add_collection3d(poly, autolim=False)
        out.append(poly)
        if outline:
            seg = outline_segments(mesh) + shift
            line = Line3DCollection(
                seg, colors=[(*mix(colours[i], BLACK, 0.35), min(1.0, 0.4 + a))], linewidths=0.6, zorder=1.5
            )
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
        out.append(
            draw_segments(
                ax,
                box_segments(lows[k], highs[k]),
                colours[k],
                lws[k],
                als[k],
                gid=None if gids is None else gids[k],
                zorder=zorder,
            )
        )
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


def exploded_bounds(meshes, offsets):
    """(2, 3) bounds of ``meshes`` each shifted by its row of ``offsets``."""
    b = np.stack([np.asarray(m.bounds, float) + o for m, o in zip(meshes, offsets)])
    return np.stack([b[:, 0].min(0), b[:, 1].max(0)])


def save_png(fig, path, dpi=110):
    """Write ``fig`` as a PNG at ``path`` atomically (temp file + rename); returns the path."""
    with atomic_path(path, suffix=".png") as tmp:
        fig.savefig(tmp, format="png", dpi=dpi)
    return path
