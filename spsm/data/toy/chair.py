"""Toy chairs: a seat on one of four bases, with one of three backs and, on about a third, arms.

Every draw of ``rng`` happens in a fixed order (seat, base, back, arms), so a shape is the same for
the same ``(seed, category, index)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..primitives import BOX
from .builder import GAP, OVERLAP, PI, Builder, distinct

BASES = ("four_legs", "legs_stretchers", "pedestal_star", "runners")
BACKS = ("panel", "posts_slats", "posts_rails")
ARMS_SHARE = 0.35

# The part hierarchy (node -> parent), like PartNet's top levels.
HIERARCHY = {"chair_seat": "chair", "chair_base": "chair", "chair_back": "chair", "chair_arm": "chair"}


@dataclass(frozen=True)
class Seat:
    part: int
    width: float  # along x
    depth: float  # along z
    underside: float  # height of the seat's underside: the length of legs and uprights
    top: float  # height of its top face, where the back and arm supports stand


@dataclass(frozen=True)
class BackFrame:
    """Two back posts and the space between them, where rails and slats go."""

    posts: list[int]
    inner: float  # half the clear width between the posts
    z: float  # the back face of the chair (posts and rails start here)
    depth: float  # post depth along z
    height: float  # post height above the seat's top


def build(b: Builder) -> str:
    """One chair into ``b``; returns its family, e.g. ``"runners/panel/arms"``."""
    width = b.uniform(0.42, 0.56)
    depth = distinct(b, 0.38, 0.52, width, 0.04)  # never square: no accidental 4-fold symmetry
    thickness = b.uniform(0.04, 0.07)
    underside = b.uniform(0.40, 0.48)
    part = b.box(
        (-width / 2, underside, -depth / 2), (width / 2, underside + thickness, depth / 2), "seat", "chair_seat"
    )
    seat = Seat(part, width, depth, underside, underside + thickness)
    base = BASES[b.rng.integers(4)]
    back = BACKS[b.rng.integers(3)]
    arms = bool(b.rng.random() < ARMS_SHARE)

    if base in ("four_legs", "legs_stretchers"):
        legs, inset, leg_size = _legs(b, seat)
        if base == "legs_stretchers":
            _stretchers(b, seat, legs, inset, leg_size)
    elif base == "pedestal_star":
        _pedestal_star(b, seat)
    else:
        _runners(b, seat)
    back_depth = _back(b, seat, back)
    if arms:
        _arms(b, seat, back_depth)
    return f"{base}/{back}" + ("/arms" if arms else "")


def _legs(b: Builder, seat: Seat) -> tuple[list[int], float, float]:
    """Four legs under the seat's corners, square or round; returns them, their inset and size."""
    size = b.uniform(0.03, 0.05)
    inset = size / 2 + b.uniform(0.01, 0.03)
    round_legs = bool(b.rng.random() < 0.4)
    legs = []
    for x in (-1, 1):
        for z in (-1, 1):
            cx, cz = x * (seat.width / 2 - inset), z * (seat.depth / 2 - inset)
            if round_legs:
                i = b.cylinder(
                    (cx, (seat.underside + OVERLAP) / 2, cz), size / 2, seat.underside + OVERLAP, "leg", "chair_base"
                )
            else:
                i = b.box(
                    (cx - size / 2, 0, cz - size / 2),
                    (cx + size / 2, seat.underside + OVERLAP, cz + size / 2),
                    "leg",
                    "chair_base",
                )
            legs.append(i)
            b.touch((i, seat.part))
    b.group("translation", legs)
    return legs, inset, size


def _stretchers(b: Builder, seat: Seat, legs: list[int], inset: float, leg_size: float):
    """Side stretchers between front and back legs, then an H bar or a higher front and back pair."""
    same_x_legs = [(legs[0], legs[1]), (legs[2], legs[3])]  # front and back leg of one side
    radius = b.uniform(0.008, 0.012)
    side_height = b.uniform(0.10, 0.18)
    side = []
    for (i, j), x in zip(same_x_legs, (-1, 1)):
        cx = x * (seat.width / 2 - inset)
        length = seat.depth - 2 * inset - leg_size + 2 * OVERLAP
        k = b.cylinder((cx, side_height, 0), radius, length, "stretcher", "chair_base", axis="z")
        b.touch((k, i), (k, j))
        side.append(k)
    b.group("translation", side)
    if b.rng.random() < 0.5:  # H stretcher: one cross bar between the side stretchers
        length = seat.width - 2 * inset + 2 * OVERLAP - 2 * radius
        k = b.cylinder((0, side_height, 0), radius * 0.9, length, "stretcher", "chair_base", axis="x")
        b.touch((k, side[0]), (k, side[1]))
    else:  # a box of stretchers, front and back higher than the sides
        front_back_height = side_height + b.uniform(0.06, 0.10)
        front_back = []
        for z, (i, j) in zip((-1, 1), ((legs[0], legs[2]), (legs[1], legs[3]))):
            length = seat.width - 2 * inset - leg_size + 2 * OVERLAP
            k = b.cylinder(
                (0, front_back_height, z * (seat.depth / 2 - inset)),
                radius * 0.9,
                length,
                "stretcher",
                "chair_base",
                axis="x",
            )
            b.touch((k, i), (k, j))
            front_back.append(k)
        b.group("translation", front_back)


def _pedestal_star(b: Builder, seat: Seat):
    """A column under the seat on four feet along the diagonals (a 4-way rotation group)."""
    column_radius = b.uniform(0.03, 0.05)
    foot_height = b.uniform(0.03, 0.05)
    column = b.cylinder(
        (0, (seat.underside + OVERLAP) / 2, 0), column_radius, seat.underside + OVERLAP, "column", "chair_base"
    )
    b.touch((column, seat.part))
    length = b.uniform(0.20, 0.27)
    foot_width = b.uniform(0.03, 0.045)
    feet = []
    for k in range(4):
        angle = PI / 4 + k * PI / 2
        foot_start = 0.8 * column_radius
        mid = foot_start + length / 2
        centre = (mid * math.cos(angle), foot_height / 2, -mid * math.sin(angle))
        # a box along x, turned about y so that it points along ``angle``
        i = b.prim(BOX, centre, (length, foot_height, foot_width), "foot", "chair_base", 0.0, angle)
        b.touch((i, column))
        feet.append(i)
    b.group("rotation-y4", feet)


def _runners(b: Builder, seat: Seat):
    """Two floor bars along z, each carrying two uprights that hold the seat."""
    runner_height = b.uniform(0.025, 0.04)
    runner_width = b.uniform(0.025, 0.04)
    runner_x = seat.width / 2 - runner_width / 2 - b.uniform(0.0, 0.03)
    runners = [
        b.box(
            (x * runner_x - runner_width / 2, 0, -seat.depth / 2 - 0.04),
            (x * runner_x + runner_width / 2, runner_height, seat.depth / 2 + 0.04),
            "runner",
            "chair_base",
        )
        for x in (-1, 1)
    ]
    b.group("translation", runners)
    upright_size = b.uniform(0.02, 0.03)
    uprights = []
    for x, runner in zip((-1, 1), runners):
        for z in (-1, 1):
            cz = z * (seat.depth / 2 - upright_size / 2 - 0.02)
            i = b.box(
                (x * runner_x - upright_size / 2, runner_height - OVERLAP, cz - upright_size / 2),
                (x * runner_x + upright_size / 2, seat.underside + OVERLAP, cz + upright_size / 2),
                "upright",
                "chair_base",
            )
            b.touch((i, runner), (i, seat.part))
            uprights.append(i)
    b.group("translation", uprights)


def _back(b: Builder, seat: Seat, back: str) -> float:
    """A panel, or two posts with slats or rails; returns the back's depth along z."""
    width = b.uniform(0.8, 1.0) * seat.width
    height = distinct(b, 0.30, 0.48, seat.underside, 0.08)  # back posts never copy the legs
    back_z = -seat.depth / 2
    if back == "panel":
        panel_depth = b.uniform(0.03, 0.05)
        panel = b.box(
            (-width / 2, seat.top - OVERLAP, back_z),
            (width / 2, seat.top + height, back_z + panel_depth),
            "back_panel",
            "chair_back",
        )
        b.touch((panel, seat.part))
        return panel_depth
    post_width = b.uniform(0.03, 0.045)
    post_depth = 0.7 * post_width
    posts = []
    for x in (-1, 1):
        cx = x * (width / 2 - post_width / 2)
        i = b.box(
            (cx - post_width / 2, seat.top - OVERLAP, back_z),
            (cx + post_width / 2, seat.top + height, back_z + post_depth),
            "back_post",
            "chair_back",
        )
        b.touch((i, seat.part))
        posts.append(i)
    b.group("translation", posts)
    frame = BackFrame(posts, width / 2 - post_width, back_z, post_depth, height)
    if back == "posts_slats":
        _slats(b, seat, frame)
    else:
        _rails(b, seat, frame)
    return post_depth


def _slats(b: Builder, seat: Seat, frame: BackFrame):
    """A top rail between the posts and two to four upright slats from the seat up to it."""
    rail_height = b.uniform(0.05, 0.08)
    rail_y = seat.top + frame.height - rail_height - b.uniform(0.0, 0.03)
    rail = b.box(
        (-frame.inner - OVERLAP, rail_y, frame.z + 0.1 * frame.depth),
        (frame.inner + OVERLAP, rail_y + rail_height, frame.z + 0.9 * frame.depth),
        "back_rail",
        "chair_back",
    )
    b.touch((rail, frame.posts[0]), (rail, frame.posts[1]))
    count = int(b.rng.integers(2, 5))
    slat_width = b.uniform(0.015, 0.025)
    xs = np.linspace(-frame.inner, frame.inner, count + 2)[1:-1]
    slats = []
    for x in xs:
        i = b.box(
            (x - slat_width / 2, seat.top - OVERLAP, frame.z + 0.2 * frame.depth),
            (x + slat_width / 2, rail_y + OVERLAP, frame.z + 0.8 * frame.depth),
            "back_slat",
            "chair_back",
        )
        b.touch((i, seat.part), (i, rail))
        slats.append(i)
    b.group("translation", slats)


def _rails(b: Builder, seat: Seat, frame: BackFrame):
    """Two or three horizontal rails between the posts, evenly spaced."""
    count = int(b.rng.integers(2, 4))
    rail_height = b.uniform(0.03, 0.05)
    lowest = seat.top + b.uniform(0.08, 0.12)
    ys = np.linspace(lowest, seat.top + frame.height - rail_height - 0.02, count)
    rails = []
    for y in ys:
        i = b.box(
            (-frame.inner - OVERLAP, y, frame.z + 0.15 * frame.depth),
            (frame.inner + OVERLAP, y + rail_height, frame.z + 0.85 * frame.depth),
            "back_rail",
            "chair_back",
        )
        b.touch((i, frame.posts[0]), (i, frame.posts[1]))
        rails.append(i)
    b.group("translation", rails)


def _arms(b: Builder, seat: Seat, back_depth: float):
    """Two arms, each on a support standing on the seat near its front, clear of the back."""
    arm_height = b.uniform(0.17, 0.24)  # of the arm's underside above the seat's top
    support_width = b.uniform(0.025, 0.035)
    arm_width = b.uniform(0.04, 0.06)
    arm_thickness = b.uniform(0.025, 0.035)
    back_z = -seat.depth / 2
    supports, arms = [], []
    for x in (-1, 1):
        cx = x * (seat.width / 2 - arm_width / 2)
        cz = seat.depth / 2 - b.uniform(0.05, 0.09)
        support = b.box(
            (cx - support_width / 2, seat.top - OVERLAP, cz - support_width / 2),
            (cx + support_width / 2, seat.top + arm_height + OVERLAP, cz + support_width / 2),
            "arm_support",
            "chair_arm",
        )
        arm = b.box(
            (cx - arm_width / 2, seat.top + arm_height, back_z + back_depth + GAP + 0.01),
            (cx + arm_width / 2, seat.top + arm_height + arm_thickness, seat.depth / 2),
            "arm",
            "chair_arm",
        )
        b.touch((support, seat.part), (support, arm))
        supports.append(support)
        arms.append(arm)
    b.group("translation", supports)
    b.group("translation", arms)
