"""Flat stills of the encoder's message passing (Sec. 4.3) on a small slot graph."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.collections import LineCollection
from matplotlib.patches import Circle

from ..palette import mix, part_colour
from .axes import BLACK

ACTIVE = (0.84, 0.15, 0.16)  # the edges a round passes messages along (Tableau red)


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
    for start in [root] + list(range(n)):  # BFS, then any part the root cannot reach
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
    ``source`` and ``known`` ((rounds + 1, S) bool, e.g. ``spsm.nn.inspect_encoder.reachable``) mark which
    slots have heard of slot ``source`` after each round: filled dots, the others hollow.
    Artists carry gids ``active:t`` (the round's edges) and ``slots:t``.  Returns ``(figure, axes)``.
    """
    pos, centres, r = schematic_layout(graph)
    pe = np.asarray(graph.part_edges, np.int64).reshape(-1, 2)
    ce = np.asarray(graph.contact_edges, np.int64).reshape(-1, 2)
    panels = rounds + 1
    lo, hi = centres.min(0) - 1.25 * r, centres.max(0) + np.array([1.25, 1.25]) * r
    lo[1] -= 0.5 * r  # room for the part labels
    aspect = (hi[1] - lo[1]) / (hi[0] - lo[0])
    ncols = ncols or min(panels, 3 if aspect < 0.6 else 5)
    nrows = -(-panels // ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(size * ncols, (size * aspect + 0.45) * nrows), squeeze=False)
    for t in range(panels):
        ax = axes[t // ncols][t % ncols]
        _draw_round(ax, graph, t, (pos, centres, r), pe, ce, source, known, labels)
        ax.set_xlim(lo[0], hi[0])
        ax.set_ylim(lo[1], hi[1])
        ax.set_aspect("equal")
        ax.set_axis_off()
    for k in range(panels, nrows * ncols):
        axes[k // ncols][k % ncols].set_axis_off()
    fig.tight_layout()
    return fig, axes


def _draw_round(ax, graph, t, layout, pe, ce, source, known, labels):
    """Panel ``t`` of ``plot_message_rounds``: the part circles, round t's edges in red, the slots."""
    pos, centres, r = layout
    for i, c in enumerate(centres):
        ax.add_patch(
            Circle(c, r, facecolor=mix(part_colour(i), (1, 1, 1), 0.85), edgecolor=part_colour(i), lw=1.0, zorder=0)
        )
        if labels:
            ax.text(
                c[0],
                c[1] - 1.08 * r,
                f"{i} {graph.part_labels[i]}",
                ha="center",
                va="top",
                fontsize=7,
                color=mix(part_colour(i), BLACK, 0.4),
            )
    kind = None if t == 0 else ("part" if t % 2 == 1 else "contact")
    for edges, name, style in ((pe, "part", (0, (3, 2))), (ce, "contact", "solid")):
        if not len(edges):
            continue
        on = kind == name
        lc = LineCollection(
            pos[edges],
            colors=[ACTIVE if on else (0.6, 0.6, 0.6)],
            linewidths=2.4 if on else 0.8,
            linestyles=style,
            alpha=1.0 if on else 0.5,
            zorder=2 if on else 1,
        )
        if on:
            lc.set_gid(f"active:{t}")
        ax.add_collection(lc)
    face = [part_colour(p) for p in graph.slot_part]
    if known is not None:
        face = [part_colour(p) if known[t, s] else (1, 1, 1) for s, p in enumerate(graph.slot_part)]
    sc = ax.scatter(
        *pos.T, s=70, c=face, edgecolors=[part_colour(p) for p in graph.slot_part], linewidths=1.6, zorder=3
    )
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
