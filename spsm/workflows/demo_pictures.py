"""The demo's two pictures, drawn one category at a time (in the category's worker) and stacked.

``<out>/<category>/gallery.png``: the category's shapes, each marked with its verdict, part count and
source count (``spsm.viz.marks``); ``<out>/<category>/sources.png``: its first shape beside the training
shapes its parts came from.  ``stack_rows`` puts the categories' pictures one under the other into
``<out>/gallery.png`` and ``<out>/sources.png``, so drawing runs beside generation, not after it.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..data.atomic import atomic_path

TILE = 2.6  # inches per gallery tile


def draw_category(category: str, shapes, marks, training, folder: Path) -> dict:
    """Draw the category's gallery row and sources row; returns their paths (str)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..viz.still import gallery
    from ..viz.still.sources import plot_sources

    titles = [s.name for s in shapes]
    fig = gallery(
        [s.assembled for s in shapes],
        ncols=len(shapes),
        titles=titles,
        marks=marks,
        size=TILE,
        path=folder / "gallery.png",
    )
    plt.close(fig)
    first = shapes[0]
    row = (first.name, first.assembled.part_meshes, list(first.graph.part_sources), training)
    fig = plot_sources([row], path=folder / "sources.png")
    plt.close(fig)
    return {"gallery": str(folder / "gallery.png"), "sources": str(folder / "sources.png")}


def stack_rows(paths, path) -> Path:
    """The PNGs at ``paths`` one under the other, each left-aligned on white, written atomically at ``path``."""
    import matplotlib.image as mpimg

    images = [mpimg.imread(p)[..., :3] for p in paths]
    width = max(im.shape[1] for im in images)
    rows = [np.pad(im, ((0, 0), (0, width - im.shape[1]), (0, 0)), constant_values=1.0) for im in images]
    with atomic_path(path, suffix=".png") as tmp:
        mpimg.imsave(tmp, np.concatenate(rows), format="png")
    return Path(path)
