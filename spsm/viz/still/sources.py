"""Where a generated shape's parts came from (the paper's Fig. 1 idea): the shape, then each training shape
it took parts from, the parts it took drawn in the colour they have in the new shape, the rest in grey.

One row per generated shape; the colour of a part is the colour of its source shape (one palette colour per
source, in order of first use, as ``plot_by_source``), so a part and the shape it came from match.
"""

from __future__ import annotations

import matplotlib.pyplot as plt

from ..evaluation import source_colours
from ..palette import mix
from ..scene import bounds_of
from .axes import draw_meshes, finish_axes, save_png

UNUSED_GREY = (0.78, 0.78, 0.78)
MAX_SOURCES = 6  # source shapes drawn per row; a row with more says how many it leaves out


def plot_sources(rows, path=None, size=2.2, dpi=100, max_sources: int = MAX_SOURCES):
    """``rows``: ``(title, part_meshes, part_sources, training)`` per generated shape, where ``part_meshes``
    are the assembled parts, ``part_sources`` their ``(source name, part index)`` and ``training`` maps a
    source name to its training ``Shape``.  Returns the figure (saved as a PNG at ``path``, atomically)."""
    rows = list(rows)
    if not rows:
        raise ValueError("plot_sources() needs at least one generated shape.")
    ncols = 1 + min(max_sources, max(len({n for n, _ in r[2]}) for r in rows))
    fig = plt.figure(figsize=(size * ncols, size * len(rows) + 0.2))
    for r, (title, meshes, sources, training) in enumerate(rows):
        colours, names = source_colours(sources)
        ax = fig.add_subplot(len(rows), ncols, r * ncols + 1, projection="3d", computed_zorder=False)
        draw_meshes(ax, meshes, colours=colours, alpha=0.6)
        finish_axes(ax, bounds_of(meshes), title=f"{title}\n{len(meshes)} parts, {len(names)} sources")
        ax.title.set_fontsize(8)
        for c, name in enumerate(names[: ncols - 1]):
            shape = training[name]
            used = {i for n, i in sources if n == name}
            colour = colours[[n for n, _ in sources].index(name)]
            ax = fig.add_subplot(len(rows), ncols, r * ncols + 2 + c, projection="3d", computed_zorder=False)
            rest = [p.mesh for i, p in enumerate(shape.parts) if i not in used]
            draw_meshes(ax, rest, colours=[UNUSED_GREY] * len(rest), alpha=0.12, outline=False)  # context only
            draw_meshes(ax, [shape.parts[i].mesh for i in sorted(used)], colours=[colour] * len(used), alpha=0.65)
            labels = ", ".join(sorted({shape.parts[i].label for i in used}))
            finish_axes(ax, bounds_of([p.mesh for p in shape.parts]), title=f"{name}\n{labels}")
            ax.title.set_fontsize(7)
            ax.title.set_color(mix(colour, (0, 0, 0), 0.35))
        if len(names) > ncols - 1:
            ax.text2D(1.0, 0.02, f"+{len(names) - ncols + 1} more", transform=ax.transAxes, ha="right", fontsize=7)
    fig.subplots_adjust(left=0, right=1, bottom=0, top=1 - 0.45 / (size * len(rows) + 0.2), wspace=0, hspace=0.25)
    if path is not None:
        save_png(fig, path, dpi=dpi)
    return fig
