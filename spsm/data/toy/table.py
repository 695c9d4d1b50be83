"""Toy tables: a box or disc top on four legs (with aprons or a shelf), a pedestal, or trestles.

Every draw of ``rng`` happens in a fixed order (top, base, then the base's parts), so a shape is
the same for the same ``(seed, category, index)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..primitives import BOX
from .builder import GAP, OVERLAP, PI, Builder

BASES = ("four_legs", "legs_apron", "pedestal", "trestles")

# The part hierarchy (node -> parent), like PartNet's top levels.
HIERARCHY = {"table_top": "table", "table_base": "table"}


@dataclass(frozen=True)
class Top:
    part: int
    width: float  # along x (the diameter of a disc)
    depth: float  # along z
    underside: float  # height of the top's underside: the length of legs, column and trestles
    disc: bool


@dataclass(frozen=True)
class Legs:
    parts: list[int]
    x: float  # |x| of the leg centres
    z: float  # |z| of the leg centres
    size: float  # a leg's width (or diameter)


def build(b: Builder) -> str:
    """One table into ``b``; returns its family, e.g. ``"legs_apron/box/shelf"``."""
    underside = b.uniform(0.66, 0.78)
    thickness = b.uniform(0.03, 0.06)
    base = BASES[b.rng.integers(4)]
    disc = base in ("four_legs", "pedestal") and b.rng.random() < 0.4
    if disc:
        radius = b.uniform(0.32, 0.5)
        width = depth = 2 * radius
        part = b.cylinder((0, underside + thickness / 2, 0), radius, thickness, "top", "table_top")
    else:
        width = b.uniform(0.8, 1.4)
        depth = b.uniform(0.5, min(0.9, width - 0.12))  # clearly oblong: no accidental 4-fold symmetry
        part = b.box(
            (-width / 2, underside, -depth / 2), (width / 2, underside + thickness, depth / 2), "top", "table_top"
        )
    top = Top(part, width, depth, underside, disc)
    shelf = base in ("four_legs", "legs_apron") and b.rng.random() < 0.35

    if base in ("four_legs", "legs_apron"):
        legs = _legs(b, top)
        if base == "legs_apron":
            _aprons(b, top, legs)
        if shelf:
            _shelf(b, legs)
    elif base == "pedestal":
        _pedestal(b, top)
    else:
        _trestles(b, top)
    return f"{base}/{'disc' if disc else 'box'}" + ("/shelf" if shelf else "")


def _legs(b: Builder, top: Top) -> Legs:
    """Four legs under the top, square or round; on a disc, at 55 % of its radius."""
    size = b.uniform(0.04, 0.07)
    if top.disc:
        offset = (top.width / 2) * 0.55
        xs, zs = offset, offset
    else:
        xs, zs = top.width / 2 - size / 2 - b.uniform(0.02, 0.06), top.depth / 2 - size / 2 - b.uniform(0.02, 0.06)
    round_legs = bool(b.rng.random() < 0.4)
    legs = []
    for x in (-1, 1):
        for z in (-1, 1):
            cx, cz = x * xs, z * zs
            if round_legs:
                i = b.cylinder(
                    (cx, (top.underside + OVERLAP) / 2, cz), size / 2, top.underside + OVERLAP, "leg", "table_base"
                )
            else:
                i = b.box(
                    (cx - size / 2, 0, cz - size / 2),
                    (cx + size / 2, top.underside + OVERLAP, cz + size / 2),
                    "leg",
                    "table_base",
                )
            b.touch((i, top.part))
            legs.append(i)
    b.group("translation", legs)
    return Legs(legs, xs, zs, size)


def _aprons(b: Builder, top: Top, legs: Legs):
    """Two long aprons just under the top, each between the two legs of one long side."""
    apron_height = b.uniform(0.06, 0.10)
    apron_thickness = b.uniform(0.02, 0.03)
    y1 = top.underside - GAP
    y0 = y1 - apron_height
    aprons = []  # long aprons only: side aprons would meet them inside the legs
    for z, pair in zip((-1, 1), ((legs.parts[0], legs.parts[2]), (legs.parts[1], legs.parts[3]))):
        cz = z * legs.z
        i = b.box(
            (-legs.x + legs.size / 2 - OVERLAP, y0, cz - apron_thickness / 2),
            (legs.x - legs.size / 2 + OVERLAP, y1, cz + apron_thickness / 2),
            "apron",
            "table_base",
        )
        b.touch((i, pair[0]), (i, pair[1]))
        aprons.append(i)
    b.group("translation", aprons)


def _shelf(b: Builder, legs: Legs):
    """A low shelf whose corners reach into the four legs."""
    shelf_y = b.uniform(0.10, 0.22)
    shelf_thickness = b.uniform(0.02, 0.03)
    xs, zs, size = legs.x, legs.z, legs.size
    k = b.box(
        (-xs - size / 2 + 0.3 * size, shelf_y, -zs - size / 2 + 0.3 * size),
        (xs + size / 2 - 0.3 * size, shelf_y + shelf_thickness, zs + size / 2 - 0.3 * size),
        "shelf",
        "table_base",
    )
    # the shelf's corners reach into the four legs, its only contacts
    b.touch(*[(k, i) for i in legs.parts])


def _pedestal(b: Builder, top: Top):
    """A column on a disc foot or on four feet (along the diagonals under a box top)."""
    column_radius = b.uniform(0.04, 0.07)
    foot_disc = b.rng.random() < 0.5
    foot_height = b.uniform(0.03, 0.05)
    column = b.cylinder(
        (0, (top.underside + OVERLAP) / 2, 0), column_radius, top.underside + OVERLAP, "column", "table_base"
    )
    b.touch((column, top.part))
    if foot_disc:
        foot = b.cylinder(
            (0, foot_height / 2, 0), b.uniform(0.2, 0.3), foot_height, "foot", "table_base", top_radius=None
        )
        b.touch((foot, column))
        return
    length = b.uniform(0.22, 0.32)
    foot_width = b.uniform(0.04, 0.06)
    feet = []
    for k in range(4):
        angle = k * PI / 2 + (PI / 4 if not top.disc else 0.0)
        mid = 0.8 * column_radius + length / 2
        centre = (mid * math.cos(angle), foot_height / 2, -mid * math.sin(angle))
        i = b.prim(BOX, centre, (length, foot_height, foot_width), "foot", "table_base", 0.0, angle)
        b.touch((i, column))
        feet.append(i)
    b.group("rotation-y4", feet)


def _trestles(b: Builder, top: Top):
    """Two trestles on floor feet, joined by one stretcher."""
    trestle_width = b.uniform(0.03, 0.05)
    trestle_depth = top.depth * b.uniform(0.5, 0.75)
    foot_height = b.uniform(0.03, 0.05)
    trestle_x = top.width / 2 - trestle_width / 2 - b.uniform(0.05, 0.12)
    trestles, feet = [], []
    for x in (-1, 1):
        cx = x * trestle_x
        foot = b.box(
            (cx - 0.03, 0, -trestle_depth / 2 - 0.05),
            (cx + 0.03, foot_height, trestle_depth / 2 + 0.05),
            "foot",
            "table_base",
        )
        i = b.box(
            (cx - trestle_width / 2, foot_height - OVERLAP, -trestle_depth / 2),
            (cx + trestle_width / 2, top.underside + OVERLAP, trestle_depth / 2),
            "trestle",
            "table_base",
        )
        b.touch((i, top.part), (i, foot))
        trestles.append(i)
        feet.append(foot)
    b.group("translation", trestles)
    b.group("translation", feet)
    stretcher_height = b.uniform(0.05, 0.08)
    stretcher_y = b.uniform(0.25, 0.40)
    k = b.box(
        (-trestle_x + trestle_width / 2 - OVERLAP, stretcher_y, -0.015),
        (trestle_x - trestle_width / 2 + OVERLAP, stretcher_y + stretcher_height, 0.015),
        "stretcher",
        "table_base",
    )
    b.touch((k, trestles[0]), (k, trestles[1]))
