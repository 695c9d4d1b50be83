"""Toy storage: a box of two sides, top, bottom and back, with shelves, maybe doors, on a base.

Every draw of ``rng`` happens in a fixed order (body, shelves, doors, base), so a shape is the same
for the same ``(seed, category, index)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .builder import GAP, OVERLAP, Builder

BASES = ("legs", "plinth", "none")

# The part hierarchy (node -> parent), like PartNet's top levels.
HIERARCHY = {
    "storage_frame": "storage",
    "storage_shelves": "storage",
    "storage_doors": "storage",
    "storage_base": "storage",
}


@dataclass(frozen=True)
class Body:
    sides: list[int]
    bottom: int
    width: float
    depth: float
    board: float  # the thickness of every board
    y0: float  # height of the body's bottom (the base's height)
    y1: float  # height of its top
    inner_x: float  # |x| of the sides' inner faces


def build(b: Builder) -> str:
    """One storage piece into ``b``; returns its family, e.g. ``"legs/3shelves/doors"``."""
    width = b.uniform(0.5, 1.0)
    body_height = b.uniform(0.6, 1.3)  # height of the body (sides)
    depth = b.uniform(0.3, 0.5)
    board = b.uniform(0.02, 0.03)  # the thickness of every board
    base = BASES[b.rng.integers(3)]
    base_height = 0.0 if base == "none" else b.uniform(0.06, 0.14)
    body = _body(b, width, depth, board, base_height, base_height + body_height)
    count = int(b.rng.integers(1, 5))
    doors = b.rng.random() < 0.4
    _shelves(b, body, count, doors)
    if doors:
        _doors(b, body)
    if base == "legs":
        _legs(b, body)
    elif base == "plinth":
        _plinth(b, body)
    return f"{base}/{count}shelves" + ("/doors" if doors else "")


def _body(b: Builder, width, depth, board, y0, y1) -> Body:
    """Two sides, a top over them, and a bottom and a back between them."""
    sides = [
        b.box(
            (x * width / 2 - (board if x > 0 else 0), y0, -depth / 2),
            (x * width / 2 + (board if x < 0 else 0), y1, depth / 2),
            "side",
            "storage_frame",
        )
        for x in (-1, 1)
    ]
    b.group("translation", sides)
    inner_x = width / 2 - board  # inner faces of the sides
    top = b.box((-width / 2, y1 - OVERLAP, -depth / 2), (width / 2, y1 + board, depth / 2), "top", "storage_frame")
    bottom = b.box(
        (-inner_x - OVERLAP, y0, -depth / 2), (inner_x + OVERLAP, y0 + board, depth / 2), "bottom", "storage_frame"
    )
    back = b.box(
        (-inner_x - OVERLAP, y0 + board + GAP, -depth / 2),
        (inner_x + OVERLAP, y1 - GAP, -depth / 2 + board),
        "back",
        "storage_frame",
    )
    b.touch(
        (top, sides[0]), (top, sides[1]), (bottom, sides[0]), (bottom, sides[1]), (back, sides[0]), (back, sides[1])
    )
    return Body(sides, bottom, width, depth, board, y0, y1, inner_x)


def _shelves(b: Builder, body: Body, count: int, doors: bool):
    """``count`` evenly spaced shelves between the sides, set back behind doors."""
    board = body.board
    z_back = -body.depth / 2 + board + GAP
    z_front = body.depth / 2 - (board + GAP if doors else 0.0)
    ys = np.linspace(body.y0 + board, body.y1, count + 2)[1:-1]
    shelves = []
    for y in ys:
        i = b.box(
            (-body.inner_x - OVERLAP, y - board / 2, z_back),
            (body.inner_x + OVERLAP, y + board / 2, z_front),
            "shelf",
            "storage_shelves",
        )
        b.touch((i, body.sides[0]), (i, body.sides[1]))
        shelves.append(i)
    b.group("translation", shelves)


def _doors(b: Builder, body: Body):
    """Two doors across the front, each touching only its own side (its hinge)."""
    board = body.board
    doors = []
    for x in (-1, 1):
        lo, hi = sorted((x * (body.inner_x + OVERLAP), x * GAP / 2))
        i = b.box(
            (lo, body.y0 + board + GAP, body.depth / 2 - board),
            (hi, body.y1 - GAP, body.depth / 2),
            "door",
            "storage_doors",
        )
        b.touch((i, body.sides[0] if x < 0 else body.sides[1]))
        doors.append(i)
    b.group("translation", doors)


def _legs(b: Builder, body: Body):
    """Four legs under the bottom."""
    size = b.uniform(0.03, 0.05)
    xs = body.inner_x - size / 2 - b.uniform(0.03, 0.06)
    zs = body.depth / 2 - size / 2 - b.uniform(0.02, 0.05)
    legs = []
    for x in (-1, 1):
        for z in (-1, 1):
            i = b.box(
                (x * xs - size / 2, 0, z * zs - size / 2),
                (x * xs + size / 2, body.y0 + OVERLAP, z * zs + size / 2),
                "leg",
                "storage_base",
            )
            b.touch((i, body.bottom))
            legs.append(i)
    b.group("translation", legs)


def _plinth(b: Builder, body: Body):
    """One block under the bottom, set in by a margin."""
    margin = b.uniform(0.03, 0.06)
    plinth = b.box(
        (-body.inner_x + margin, 0, -body.depth / 2 + margin),
        (body.inner_x - margin, body.y0 + OVERLAP, body.depth / 2 - margin),
        "plinth",
        "storage_base",
    )
    b.touch((plinth, body.bottom))
