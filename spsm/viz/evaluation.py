"""Stills for the evaluation (Sec. 7): generated shapes by insertion order (Fig. 5/7) and by source
shape beside their nearest training shape (the generalisation view of Fig. 8).

Insertion order is the part order of a generated slot graph (part 0 = the start part, blue, as in
the paper's palette), so ``plot_assembly`` already draws Fig. 5/7; ``plot_by_source`` colours parts
by the training shape they were retrieved from instead, one palette colour per source shape in
order of first use.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from .palette import part_colour
from .still.axes import AZIM, ELEV, draw_meshes, finish_axes, new_axes
from .still.shape import plot_shape


def _meshes_and_sources(shape):
    """(part meshes in world pose, part sources, name) of a generated shape / assembled shape / EvalShape."""
    from ..evaluation.shapes import as_eval_shape

    s = as_eval_shape(shape)
    sources = s.sources or [(s.name, i) for i in range(s.num_parts)]
    return s.meshes, sources, s.name


def source_colours(sources) -> tuple[list, list[str]]:
    """One colour per part from its (source name, part index): same source, same colour.

    Returns ``(colours, source_names)``; source k (in order of first use) has palette colour k.
    """
    names: list[str] = []
    for name, _ in sources:
        if name not in names:
            names.append(name)
    return [part_colour(names.index(name)) for name, _ in sources], names


def plot_by_source(shape, ax=None, alpha=0.6, title=None, elev=ELEV, azim=AZIM, figsize=(4.5, 4.5)):
    """A generated shape with each part coloured by its source training shape (Fig. 8).

    Returns ``(figure, axes, source_names)``.
    """
    meshes, sources, name = _meshes_and_sources(shape)
    colours, names = source_colours(sources)
    fig, ax = new_axes(ax, figsize)
    draw_meshes(ax, meshes, colours=colours, alpha=alpha)
    b = np.stack([np.min([m.bounds[0] for m in meshes], 0), np.max([m.bounds[1] for m in meshes], 0)])
    finish_axes(ax, b, elev, azim, name if title is None else title)
    return fig, ax, names


def plot_generalisation(shapes, neighbours, candidates, size=2.6, titles=None):
    """Fig. 8-style pairs: each generated shape coloured by source, its nearest candidate beside it.

    ``neighbours``: ``nearest_shapes(shapes, candidates)`` (the first neighbour of each is drawn).
    Two columns per shape, up to three shapes per row.  Returns the figure.
    """
    shapes, candidates = list(shapes), list(candidates)
    if len(neighbours) != len(shapes):
        raise ValueError(f"{len(neighbours)} neighbour lists for {len(shapes)} shapes.")
    per_row = min(3, len(shapes))
    nrows = -(-len(shapes) // per_row)
    fig = plt.figure(figsize=(2 * size * per_row, size * nrows + 0.3))
    for k, (shape, near) in enumerate(zip(shapes, neighbours)):
        r, c = divmod(k, per_row)
        ax = fig.add_subplot(nrows, 2 * per_row, r * 2 * per_row + 2 * c + 1, projection="3d", computed_zorder=False)
        _, _, names = plot_by_source(shape, ax=ax, title="")
        label = titles[k] if titles else f"generated {k}"
        ax.set_title(f"{label}\n{len(names)} source shapes", fontsize=8)
        ax = fig.add_subplot(nrows, 2 * per_row, r * 2 * per_row + 2 * c + 2, projection="3d", computed_zorder=False)
        n0 = near[0]
        plot_shape(_meshes_and_sources(candidates[n0.index])[0], ax=ax, title="")
        ax.set_title(f"nearest: {n0.name}\nd = {n0.distance:.3f}", fontsize=8)
    fig.subplots_adjust(left=0, right=1, bottom=0, top=0.88 if nrows == 1 else 0.93, wspace=0, hspace=0.25)
    return fig
