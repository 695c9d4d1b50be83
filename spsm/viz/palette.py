"""Part colours of the paper (supp. F, "More Results"): Tableau 10, then the other 10 of Tableau 20.

"We use the Tableau 10 color palette for the first 10 parts, and add the remaining 10 colors in the
Tableau 20 color palette for shapes more than 10 parts: the blue part is used for initialization,
and the subsequent parts inserted are colored orange, green, red, purple, etc. respectively."

So part 0 is blue, part 1 orange, ..., part 10 light blue, ..., part 19 light cyan; part 20 is blue
again.  The same colours are matplotlib's ``tab10`` and the light half of ``tab20``.
"""

from __future__ import annotations

TABLEAU_10 = (
    "#1f77b4",  # blue
    "#ff7f0e",  # orange
    "#2ca02c",  # green
    "#d62728",  # red
    "#9467bd",  # purple
    "#8c564b",  # brown
    "#e377c2",  # pink
    "#7f7f7f",  # grey
    "#bcbd22",  # olive
    "#17becf",  # cyan
)
"""The ten colours of Tableau 10 (classic), in their palette order."""

TABLEAU_20_EXTRA = (
    "#aec7e8",  # light blue
    "#ffbb78",  # light orange
    "#98df8a",  # light green
    "#ff9896",  # light red
    "#c5b0d5",  # light purple
    "#c49c94",  # light brown
    "#f7b6d2",  # light pink
    "#c7c7c7",  # light grey
    "#dbdb8d",  # light olive
    "#9edae5",  # light cyan
)
"""The ten colours Tableau 20 adds to Tableau 10 (its light shades), in palette order."""

PALETTE_HEX = TABLEAU_10 + TABLEAU_20_EXTRA
"""All 20 part colours in insertion order, as ``#rrggbb``."""


def hex_to_rgb(colour: str) -> tuple[float, float, float]:
    """``"#rrggbb"`` as three floats in [0, 1]."""
    c = colour.lstrip("#")
    return tuple(int(c[k : k + 2], 16) / 255.0 for k in (0, 2, 4))


def rgb_to_hex(rgb) -> str:
    """Three floats in [0, 1] as ``"#rrggbb"``."""
    return "#" + "".join(f"{int(round(min(max(float(v), 0.0), 1.0) * 255)):02x}" for v in rgb[:3])


PALETTE_RGB = tuple(hex_to_rgb(c) for c in PALETTE_HEX)
"""The same 20 colours as (r, g, b) floats in [0, 1]."""


def part_colour(i: int, as_hex: bool = False):
    """Colour of the i-th inserted part (0 = blue); the 20 colours repeat after part 19."""
    k = int(i) % len(PALETTE_HEX)
    return PALETTE_HEX[k] if as_hex else PALETTE_RGB[k]


def part_colours(n: int, as_hex: bool = False) -> list:
    """Colours of parts 0 .. n-1."""
    return [part_colour(i, as_hex) for i in range(n)]


def mix(colour, other=(1.0, 1.0, 1.0), amount: float = 0.5) -> tuple[float, float, float]:
    """``colour`` moved ``amount`` of the way towards ``other`` (both hex or RGB); RGB floats out.

    Used to dim things without transparency (e.g. fat lines in the widgets): ``mix(c, white, 0.8)``.
    """
    a = hex_to_rgb(colour) if isinstance(colour, str) else tuple(map(float, colour[:3]))
    b = hex_to_rgb(other) if isinstance(other, str) else tuple(map(float, other[:3]))
    return tuple((1 - amount) * x + amount * y for x, y in zip(a, b))
