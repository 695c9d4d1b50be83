"""Stills of the where / what / how modules (Sec. 5): a step's input as Fig. 4 draws it, the where
module's rollout, the retrieval gallery, the how module's pair probabilities, the embedding."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ..palette import part_colour
from ..scene import edge_segments, slot_centres
from .axes import AZIM, BLACK, ELEV, draw_meshes, draw_segments, exploded_bounds, finish_axes, new_axes, save_png

GREY = (0.62, 0.62, 0.62)
GREEN = (0.17, 0.63, 0.17)
RED = (0.84, 0.15, 0.16)


def _step_meshes(graph, parts):
    meshes = [graph.part_meshes[int(i)] for i in parts]
    if any(m is None for m in meshes):
        raise ValueError(
            f"{graph.name or 'this graph'} has no meshes (a graph from toy_data/graphs?): "
            "give it meshes with spsm.nn.inspect_graph.with_meshes(graph, spsm.load_toy(category, split))."
        )
    return meshes


def plot_step(
    step, ax=None, show_target=True, colours="paper", title=None, slot_size=30, elev=ELEV, azim=AZIM, figsize=(3.0, 3.0)
):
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
    finish_axes(ax, exploded_bounds(meshes, np.zeros((len(meshes), 3))), elev, azim, title)
    return fig, ax


def plot_clique(clique, ax=None, colour=GREEN, title=None, slot_size=22, elev=ELEV, azim=AZIM, figsize=(3.0, 3.0)):
    """One part clique in its source pose: the part mesh and the centres of all its slots (red), Fig. 4."""
    meshes = _step_meshes(clique, range(clique.num_parts))
    fig, ax = new_axes(ax, figsize)
    draw_meshes(ax, meshes, [colour] * len(meshes), alpha=0.45)
    sc = ax.scatter(*slot_centres(clique).T, s=slot_size, c=[RED], depthshade=False, zorder=5)
    sc.set_gid("clique-slots")
    finish_axes(ax, exploded_bounds(meshes, np.zeros((len(meshes), 3))), elev, azim, title)
    return fig, ax


def plot_retrieval(rows, size=1.9, path=None, dpi=110, nll=True):
    """The paper's Fig. 4: one row per query, ``rows`` = [(step, candidates)] with candidates from
    ``spsm.nn.inspect_what.retrieval_row`` (GT first, then ranks 1 / 2 / 5 / 25 / 50 %).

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

        def axis(k, r=r):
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
    (``spsm.nn.inspect_where.where_rollout``): G' in the part colours, each candidate slot (unattached,
    not yet chosen) a dot coloured by p_next (0 .. the largest p_next of the rollout) with its value,
    the slots chosen so far red squares, the true V_target ringed in black, p_continue in the title.
    Returns ``(figure, axes list)``.
    """
    g = step.graph
    parts = [int(p) for p in step.partial_parts]
    meshes = _step_meshes(g, parts)
    centres = slot_centres(g)
    truth = set(int(v) for v in step.target_slots)
    fig = plt.figure(figsize=(size * len(rollout) + 0.6, size + 0.3))
    axes = []
    top = max([p for st in rollout for p in st.p_next.values()], default=1.0)
    norm = plt.Normalize(0.0, top)  # colours span 0 .. the largest p_next shown
    colormap = plt.get_cmap(cmap)
    sc = None
    for k, st in enumerate(rollout):
        ax = fig.add_subplot(1, len(rollout), k + 1, projection="3d", computed_zorder=False)
        axes.append(ax)
        draw_meshes(ax, meshes, [part_colour(p) for p in parts], alpha=0.18)
        cand = sorted(st.p_next)
        if cand:
            pts = centres[cand]
            sc = ax.scatter(
                *pts.T,
                s=55,
                c=[st.p_next[v] for v in cand],
                cmap=colormap,
                norm=norm,
                depthshade=False,
                zorder=5,
                edgecolors=[BLACK if v in truth else (1, 1, 1) for v in cand],
                linewidths=[1.8 if v in truth else 0.5 for v in cand],
            )
            sc.set_gid(f"p-next:{k}")
            for v, q in zip(cand, pts):
                ax.text(*q, f" {st.p_next[v]:.2f}", fontsize=7, zorder=6)
        if st.chosen:
            ch = ax.scatter(
                *centres[st.chosen].T,
                s=70,
                marker="s",
                c=[RED],
                depthshade=False,
                zorder=6,
                edgecolors=[BLACK if v in truth else (1, 1, 1) for v in st.chosen],
                linewidths=1.5,
            )
            ch.set_gid(f"chosen:{k}")
        what = "stop" if st.pick is None else f"next: slot {st.pick}"
        finish_axes(
            ax,
            exploded_bounds(meshes, np.zeros((len(meshes), 3))),
            elev,
            azim,
            f"step {k + 1}: |V^i| = {len(st.chosen)}\np_continue = {st.p_continue:.2f} -> {what}",
        )
    if sc is not None:
        fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=colormap), ax=axes, shrink=0.6, label="p_next")
    return fig, axes


def plot_pair_matrix(
    matrix, row_labels=None, col_labels=None, truth=None, chosen=None, ax=None, title=None, cmap="Blues", figsize=None
):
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
    ax.set_xticks(
        range(m.shape[1]),
        col_labels if col_labels is not None else [str(j) for j in range(m.shape[1])],
        fontsize=8,
        rotation=30 if col_labels is not None else 0,
        ha="right" if col_labels is not None else "center",
        rotation_mode="anchor",
    )
    ax.set_yticks(
        range(m.shape[0]), row_labels if row_labels is not None else [str(i) for i in range(m.shape[0])], fontsize=8
    )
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
    shift[step.target_part] = (
        explode * (d / norm if norm > 1e-9 else np.array([0.0, 1.0, 0.0])) * float(np.ptp(centres_all, 0).max() or 1.0)
    )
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
    finish_axes(ax, exploded_bounds(meshes, shift[parts]), elev, azim, title)
    return fig, ax


def plot_embedding(points, labels, ranked=None, target=None, ax=None, title=None, figsize=(5.2, 4.2), top=10):
    """Part cliques in the what module's embedding space (Sec. 5: X_C = f_emb(h_C)), flattened to 2D
    (e.g. ``spsm.nn.inspect_what.pca_2d``): one dot per clique, coloured by part label (sorted labels in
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
        star = ax.scatter(
            *pts[int(target)],
            s=220,
            marker="*",
            c=[colour[labels[int(target)]]],
            edgecolors=[BLACK],
            linewidths=1.0,
            zorder=5,
        )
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
