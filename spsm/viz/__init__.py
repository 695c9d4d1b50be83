"""Pictures of the pipeline's objects: matplotlib stills (``still``) and pythreejs widgets (``widgets``).

Nothing upstream imports this package.  ``palette`` holds the paper's part colours, ``scene`` the
backend-free geometry both kinds of picture draw.  The widgets are imported lazily (pythreejs is
only needed for them).
"""

from .palette import PALETTE_HEX, PALETTE_RGB, TABLEAU_10, TABLEAU_20_EXTRA, part_colour, part_colours
from .still import gallery, plot_shape, plot_slot_graph, save_png


def __getattr__(name):
    if name in ("show_shape", "show_slot_graph"):
        from . import widgets

        return getattr(widgets, name)
    raise AttributeError(f"module 'spsm.viz' has no attribute {name!r}")


__all__ = [
    "PALETTE_HEX",
    "PALETTE_RGB",
    "TABLEAU_10",
    "TABLEAU_20_EXTRA",
    "part_colour",
    "part_colours",
    "gallery",
    "plot_shape",
    "plot_slot_graph",
    "save_png",
    "show_shape",
    "show_slot_graph",
]
