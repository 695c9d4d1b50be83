"""Stills of the assembly optimizer (Sec. 6): a pose, one contact term of the objective, loss curves."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ..palette import part_colour
from .axes import AZIM, BLACK, ELEV, draw_meshes, draw_segments, finish_axes, new_axes


def _frame_pose(assembled, frame):
    """(translations, scales) of trajectory frame ``frame`` (None: the final pose)."""
    if frame is None:
        return assembled.translations, assembled.scales
    _, t, s = assembled.trajectory[frame]
    return t, s


def plot_assembly(
    assembled, ax=None, frame=None, alpha=0.55, title=None, elev=ELEV, azim=AZIM, bounds=None, figsize=(4.5, 4.5)
):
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


def plot_contact_objective(
    graph,
    slot,
    translations=None,
    scales=None,
    ax=None,
    title=None,
    max_lines=150,
    elev=ELEV,
    azim=AZIM,
    figsize=(4.5, 4.5),
):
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
    finish_axes(
        ax,
        np.stack([both.min(0), both.max(0)]),
        elev,
        azim,
        title or f"slot {slot} (part {i}) against slot {other} (part {j})",
    )
    fig.colorbar(sc, ax=ax, shrink=0.6, label="residual |T_i p - T_j q*| - d_o(p)")
    return fig, ax, residual


def plot_loss_curves(curves, labels=None, ax=None, config=None, figsize=(6.0, 3.2)):
    """Loss per iteration (log scale) of one or more runs, the scale turns of the schedule shaded."""
    if ax is None:
        fig, ax = plt.subplots(figsize=figsize)
    fig = ax.figure
    for k, curve in enumerate(curves):
        ax.semilogy(
            np.arange(len(curve)),
            np.maximum(curve, 1e-12),
            color=part_colour(k),
            lw=1.2,
            label=None if labels is None else labels[k],
        )
    if config is not None:
        start = config.translation_iterations
        for b in range(start, start + config.alternating_iterations, 2 * config.alternate_every):
            ax.axvspan(b, b + config.alternate_every, color=(0.9, 0.9, 0.9), zorder=0, lw=0)
    ax.set_xlabel("iteration")
    ax.set_ylabel("loss (Sec. 6 objective + scale prior)")
    if labels is not None:
        ax.legend(fontsize=8)
    return fig, ax
