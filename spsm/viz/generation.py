"""Matplotlib stills of test-time generation (Sec. 5, supp. C): a trace step by step, outlier features.

- ``plot_generation_steps(frames)``: one 3D panel per where -> what -> how step of a replayed trace
  (``spsm.generate.replay.replay``): G' in the part colours, the target slots V_target as red dots,
  the attached part in green with the chosen contact edges, and under each panel the best
  candidates the loop looked at with their NLL and, when rejected, the rule that rejected them.
- ``plot_outlier_features(rows, ...)``: the 3(N-1) OCSVM features of several graphs of one size
  as a heat map (supp. C).
- ``plot_decisions(accepted, rejected)``: OCSVM decision values (minus the threshold) of accepted
  and rejected graphs, with the cut at 0.
- ``candidate_lines(step, top)``: the text the step panels print (shared with the widget).
- ``plot_rule_window(cands, outcome)``: one step's candidates against rules 2 and 3
  (``spsm.generate.rescore``): NLL above the best across, weakest edge over rule 2's threshold up.

Artists carry gids: ``"target-slots"``, ``"new-part"``, ``"chosen-edges"`` (per panel).
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .palette import part_colour
from .scene import edge_segments, slot_centres
from .still.axes import AZIM, BLACK, ELEV, draw_meshes, draw_segments, finish_axes
from .still.modules import GREEN, RED

REASON_SHORT = {"fewer-slots-than-targets": "|V|>|C|", "weak-edge": "weak edge"}


def candidate_lines(step, top: int = 3) -> list[str]:
    """The first ``top`` candidates of a StepTrace in the order tried: label, NLL, tier, verdict."""
    lines = []
    for c in step.candidates[:top]:
        if not c.evaluated:
            verdict = "not tried"
        elif c.reason is None:
            verdict = "kept"
        else:
            verdict = REASON_SHORT.get(c.reason, c.reason)
        tier = f" t{c.tier}" if step.symmetric else ""
        lines.append(f"{c.label} l={c.nll:.1f}{tier}: {verdict}")
    return lines


def step_title(step) -> str:
    """One line: step number, |V_target|, and how the step ended."""
    head = f"step {step.step}: |V|={len(step.v_target)}"
    if step.outcome != "attached":
        return f"{head}, {step.outcome}"
    return f"{head}, tried {step.tried}"


def _frame_bounds(meshes):
    b = np.stack([np.asarray(m.bounds, float) for m in meshes])
    return np.stack([b[:, 0].min(0), b[:, 1].max(0)])


def plot_generation_step(frame, next_frame=None, ax=None, top: int = 3, elev=ELEV, azim=AZIM, bounds=None):
    """One step of a replayed trace on ``ax`` (a 3D axes): G', V_target, the attached part and edges.

    ``next_frame`` (the frame after this one) supplies the attached part's mesh and slots; its
    graph needs meshes (``replay(..., geometry=...)``).  Returns the axes.
    """
    if ax is None:
        fig = plt.figure(figsize=(3.0, 3.4))
        ax = fig.add_subplot(projection="3d", computed_zorder=False)
    g = frame.graph
    after = next_frame.graph if (next_frame is not None and frame.new_part is not None) else g
    if any(m is None for m in after.part_meshes):
        raise ValueError("the replayed graphs have no meshes: replay the trace with geometry=<a hydrated graph>.")
    n = g.num_parts
    meshes = list(after.part_meshes[: after.num_parts])
    colours = [part_colour(i) for i in range(n)] + [GREEN] * (after.num_parts - n)
    alphas = [0.22] * n + [0.5] * (after.num_parts - n)
    draw_meshes(ax, meshes, colours, alphas=alphas, outline=False)
    centres = slot_centres(after)
    v = np.asarray(frame.v_target, np.int64)
    if len(v):
        sc = ax.scatter(*centres[v].T, s=26, c=[RED], depthshade=False, zorder=6)
        sc.set_gid("target-slots")
    if frame.trace is not None and frame.trace.edges and after is not g:
        pairs = np.asarray([(a, b) for a, b, _ in frame.trace.edges], np.int64)
        draw_segments(ax, edge_segments(centres, pairs), BLACK, 2.0, gid="chosen-edges", zorder=5)
    title = step_title(frame.trace) if frame.trace is not None else f"end: {n} parts"
    if frame.trace is not None and top:
        title = title + "\n" + "\n".join(candidate_lines(frame.trace, top))
    finish_axes(ax, _frame_bounds(meshes) if bounds is None else bounds, elev, azim, None)
    ax.set_title(title, fontsize=6.5, loc="left", family="monospace")
    return ax


def plot_generation_steps(frames, ncols: int = 4, top: int = 3, size: float = 2.6, suptitle=None):
    """One panel per step of a replayed trace (``frames[:-1]``; the last frame is the end state).

    All panels share the bounds of the final graph, so parts stay where they are.  Returns the figure.
    """
    steps = [f for f in frames if f.step is not None]
    if not steps:
        raise ValueError("plot_generation_steps() needs a trace with at least one step.")
    final = frames[-1].graph
    if any(m is None for m in final.part_meshes):
        raise ValueError("the replayed graphs have no meshes: replay the trace with geometry=<a hydrated graph>.")
    bounds = _frame_bounds(final.part_meshes)
    ncols = max(1, min(ncols, len(steps)))
    nrows = -(-len(steps) // ncols)
    extra = 0.13 * (top + 1)  # room for the title lines, in inches
    fig = plt.figure(figsize=(size * ncols, (size + extra) * nrows))
    for k, frame in enumerate(steps):
        ax = fig.add_subplot(nrows, ncols, k + 1, projection="3d", computed_zorder=False)
        nxt = frames[frames.index(frame) + 1]
        plot_generation_step(frame, nxt, ax=ax, top=top, bounds=bounds)
    if suptitle:
        fig.suptitle(suptitle, fontsize=10)
    fig.subplots_adjust(
        left=0.02,
        right=0.98,
        bottom=0.0,
        top=1 - (0.35 if suptitle else 0.1) / ((size + extra) * nrows),
        wspace=0.05,
        hspace=0.35,
    )
    return fig


def plot_outlier_features(rows, labels=None, ax=None, title=None, figsize=(7.0, 3.0)):
    """The supp. C features (``spsm.generate.outliers.graph_features``) of graphs of one size N as a
    heat map: one row per graph, columns degree 1..N-1 | within distance 2: 1..N-1 | eccentricity 1..N-1.
    Returns ``(figure, axes)``."""
    x = np.asarray(rows, float)
    if x.ndim != 2 or x.shape[1] % 3:
        raise ValueError(f"expected rows of 3(N-1) features, got an array of shape {x.shape}.")
    m = x.shape[1] // 3
    if ax is None:
        fig, ax = plt.subplots(figsize=figsize)
    else:
        fig = ax.figure
    im = ax.imshow(x, cmap="Blues", aspect="auto", vmin=0)
    for (i, j), val in np.ndenumerate(x):
        if val:
            ax.text(
                j,
                i,
                f"{int(val)}",
                ha="center",
                va="center",
                fontsize=7,
                color="white" if val > 0.6 * x.max() else "black",
            )
    for b in (m - 0.5, 2 * m - 0.5):
        ax.axvline(b, color=BLACK, lw=1.2)
    ax.set_xticks(range(3 * m), [str(k % m + 1) for k in range(3 * m)], fontsize=7)
    ax.set_xlabel("degree = k   |   k parts within distance 2   |   furthest part at distance k", fontsize=8)
    ax.set_yticks(range(len(x)), labels if labels is not None else [str(i) for i in range(len(x))], fontsize=7)
    if title:
        ax.set_title(title, fontsize=9)
    fig.colorbar(im, ax=ax, fraction=0.03, pad=0.01)
    return fig, ax


def plot_decisions(groups: dict, ax=None, title=None, figsize=(6.0, 2.8), symlog: float | None = 0.1):
    """OCSVM decision values minus the threshold (``OutlierModel.decision``), one row of dots per group
    (e.g. {"training": [...], "accepted": [...], "rejected as outlier": [...]}); the cut at 0 is dashed.
    ``symlog``: linear within +-symlog, logarithmic beyond (outliers sit far below 0); None: linear.
    Returns ``(figure, axes)``."""
    if ax is None:
        fig, ax = plt.subplots(figsize=figsize)
    else:
        fig = ax.figure
    names = list(groups)
    colours = [
        GREEN if "accept" in k else RED if "reject" in k or "outlier" in k else (0.45, 0.45, 0.45) for k in names
    ]
    rng = np.random.default_rng(0)  # fixed jitter: the picture is the same every run
    for r, (name, colour) in enumerate(zip(names, colours)):
        vals = np.asarray(groups[name], float)
        ax.scatter(
            vals, r + rng.uniform(-0.18, 0.18, len(vals)), s=14, color=colour, alpha=0.7, label=f"{name} ({len(vals)})"
        )
    ax.axvline(0.0, color=BLACK, ls="--", lw=1)
    if symlog:
        ax.set_xscale("symlog", linthresh=symlog)
    ax.set_yticks(range(len(names)), names, fontsize=8)
    ax.set_ylim(-0.6, len(names) - 0.4)
    ax.set_xlabel("OCSVM decision − threshold  (< 0: outlier)", fontsize=8)
    if title:
        ax.set_title(title, fontsize=9)
    fig.tight_layout()
    return fig, ax


def plot_rule_window(cands, outcome, ax=None, title=None, figsize=(6.4, 3.0)):
    """Rules 2 and 3 (supp. C) on one step's candidates (``spsm.generate.rescore``): each candidate at
    its NLL above the best (x) and its weakest MAP edge probability over rule 2's threshold (y, log).
    Rule 3's window is left of the dashed margin; rule 2 keeps a candidate on or above the dotted
    line (the threshold factor, 1 = the paper's).  Green star: the one attached (the first kept in
    the loop's order); red: rejected; grey circles: in the window, never tried; pale: outside it;
    triangles at the bottom: fewer slots than targets.  Returns ``(figure, axes)``."""
    from ..generate.rescore import KEPT, NOT_TRIED, OUTSIDE

    if ax is None:
        fig, ax = plt.subplots(figsize=figsize)
    else:
        fig = ax.figure
    floor = 1e-3
    x = np.array([c.nll - cands.best_nll for c in cands.candidates], float)
    y = np.array(
        [
            floor if c.weakest() is None else max(c.weakest() / c.threshold(cands.num_targets), floor)
            for c in cands.candidates
        ]
    )
    few = np.array([c.weakest() is None for c in cands.candidates], bool)
    v = np.array(outcome.verdicts, object)
    pale, grey = (0.82, 0.82, 0.82), (0.5, 0.5, 0.5)
    for mask, style in [
        ((v == OUTSIDE) & ~few, dict(s=10, color=pale, marker="o", label="outside the margin")),
        ((v == NOT_TRIED) & ~few, dict(s=16, facecolors="none", edgecolors=grey, marker="o", label="not tried")),
        ((v != OUTSIDE) & (v != NOT_TRIED) & (v != KEPT) & ~few, dict(s=18, color=RED, marker="x", label="rejected")),
        (few, dict(s=18, color=grey, marker="v", label="|V| > |C|")),
    ]:
        if mask.any():
            ax.scatter(x[mask], y[mask], **style)
    if outcome.kept is not None:
        k = outcome.kept
        ax.scatter([x[k]], [y[k]], s=140, color=GREEN, marker="*", zorder=5, label="attached")
    ax.axvline(outcome.margin, color=BLACK, ls="--", lw=1)
    if outcome.threshold_factor > 0:
        ax.axhline(outcome.threshold_factor, color=BLACK, ls=":", lw=1)
    ax.set_yscale("log")
    ax.set_ylim(floor / 1.5, max(10.0, float(y.max()) * 1.5 if len(y) else 10.0))
    ax.set_xlim(-0.02 * cands.reach, cands.reach * 1.02)
    ax.set_xlabel("l(X_C) − best l  (rule 3: within the margin, dashed)", fontsize=8)
    ax.set_ylabel("weakest edge p / rule 2 threshold", fontsize=8)
    ax.tick_params(labelsize=7)
    ax.legend(fontsize=7, loc="upper right", framealpha=0.9)
    ax.set_title(title or rule_title(cands, outcome), fontsize=9)
    fig.tight_layout()
    return fig, ax


def rule_title(cands, outcome) -> str:
    """One line: the step, its window at this margin and how rules 2 and 3 end it."""
    head = (
        f"step {cands.step}: |V_target| = {cands.num_targets}, margin {outcome.margin:g}, factor "
        f"{outcome.threshold_factor:g}: window {outcome.window} of {cands.pool}"
    )
    if outcome.kept is None:
        return f"{head}, all rejected: rule 3 rejects G'"
    c = cands.candidates[outcome.kept]
    return f"{head}, attaches {c.label} (tried {outcome.tried})"
