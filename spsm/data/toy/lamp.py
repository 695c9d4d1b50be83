"""Toy lamps: standing lamps, jointed desk lamps, and hanging lamps and chandeliers from a ceiling.

Every draw of ``rng`` happens in a fixed order (family, then its parts from the bottom or the
ceiling down), so a shape is the same for the same ``(seed, category, index)``.
"""

from __future__ import annotations

import math

import numpy as np

from ..primitives import BOX
from .builder import OVERLAP, PI, Builder, distinct

FAMILIES = ("standing", "desk", "hanging", "chandelier")

# The part hierarchy (node -> parent), like PartNet's top levels.
HIERARCHY = {"lamp_base": "lamp", "lamp_body": "lamp", "lamp_head": "lamp"}


def build(b: Builder) -> str:
    """One lamp into ``b``; returns its family."""
    family = FAMILIES[b.rng.integers(4)]
    if family == "standing":
        _standing(b)
    elif family == "desk":
        _desk(b)
    else:
        cord, cord_end = _canopy_and_cord(b)
        if family == "hanging":
            _hanging_shade(b, cord, cord_end)
        else:
            _chandelier(b, cord, cord_end)
    return family


def _standing(b: Builder):
    """A round base, one to three pole segments, a shade on top."""
    base_height = b.uniform(0.03, 0.05)
    base_radius = b.uniform(0.12, 0.2)
    base = b.cylinder(
        (0, base_height / 2, 0),
        base_radius,
        base_height,
        "base",
        "lamp_base",
        top_radius=base_radius * b.uniform(0.6, 1.0),
    )
    count = int(b.rng.integers(1, 4))
    segment = b.uniform(1.0, 1.5) / count
    pole_radius = b.uniform(0.012, 0.02)
    poles, y = [], base_height - OVERLAP
    for _ in range(count):
        i = b.cylinder((0, y + segment / 2, 0), pole_radius, segment, "pole", "lamp_body")
        b.touch((i, base) if not poles else (i, poles[-1]))
        poles.append(i)
        y += segment - OVERLAP
    b.group("translation", poles)
    shade_height = b.uniform(0.18, 0.3)
    shade = b.cylinder(
        (0, y + shade_height / 2, 0),
        b.uniform(0.15, 0.25),
        shade_height,
        "shade",
        "lamp_head",
        top_radius=b.uniform(0.06, 0.12),
    )
    b.touch((shade, poles[-1]))


def _desk(b: Builder):
    """A round or square base, two or three straight arms in the xy plane, a cone head."""
    base_height = b.uniform(0.03, 0.05)
    if b.rng.random() < 0.5:
        base = b.cylinder((0, base_height / 2, 0), b.uniform(0.09, 0.14), base_height, "base", "lamp_base")
    else:
        base_width = b.uniform(0.16, 0.26)
        base = b.box(
            (-base_width / 2, 0, -base_width * 0.4),
            (base_width / 2, base_height, base_width * 0.4),
            "base",
            "lamp_base",
        )
    count = int(b.rng.integers(2, 4))
    # from vertical, towards +x; the second and third arm are never mirror images (a2 + a3 != pi)
    second_angle = b.uniform(0.7, 1.2)
    angles = [b.uniform(-0.45, -0.1), second_angle, distinct(b, 1.8, 2.3, PI - second_angle, 0.2)][:count]
    arm_width = b.uniform(0.02, 0.03)
    joint = np.array([0.0, base_height - OVERLAP, 0.0])
    previous = base
    for n_arm, angle in enumerate(angles):
        length = b.uniform(0.28, 0.4)
        if n_arm == 2:  # the downward arm may not bring the head near the floor
            length = min(length, (joint[1] - 0.3) / -math.cos(angle))
        direction = np.array([math.sin(angle), math.cos(angle), 0.0])
        centre = joint + direction * length / 2
        # a box along local y, turned about z by -angle so that it points along ``direction``
        i = b.prim(BOX, centre, (arm_width, length + arm_width, arm_width * 0.8), "arm", "lamp_body", -angle, 0.0)
        b.touch((i, previous))
        previous = i
        joint = joint + direction * length
    head_radius = b.uniform(0.05, 0.08)
    head_height = b.uniform(0.10, 0.16)
    # a cone opening downwards under the tip of the last arm
    head = b.cylinder(
        (joint[0], joint[1] - head_height / 2 + arm_width / 2, 0),
        head_radius,
        head_height,
        "head",
        "lamp_head",
        top_radius=0.4 * head_radius,
    )
    b.touch((head, previous))


def _canopy_and_cord(b: Builder) -> tuple[int, float]:
    """A ceiling canopy and the cord hanging from it; returns the cord and the height of its end."""
    ceiling = b.uniform(1.3, 1.7)
    canopy_height = b.uniform(0.02, 0.04)
    canopy = b.cylinder((0, ceiling - canopy_height / 2, 0), b.uniform(0.06, 0.1), canopy_height, "canopy", "lamp_base")
    cord_length = b.uniform(0.25, 0.6)
    cord_radius = b.uniform(0.005, 0.01)
    cord = b.cylinder(
        (0, ceiling - canopy_height - cord_length / 2 + OVERLAP, 0),
        cord_radius,
        cord_length + 2 * OVERLAP,
        "cord",
        "lamp_body",
    )
    b.touch((cord, canopy))
    return cord, ceiling - canopy_height - cord_length


def _hanging_shade(b: Builder, cord: int, cord_end: float):
    """One shade at the end of the cord."""
    shade_height = b.uniform(0.15, 0.3)
    shade = b.cylinder(
        (0, cord_end - shade_height / 2 + OVERLAP, 0),
        b.uniform(0.12, 0.3),
        shade_height,
        "shade",
        "lamp_head",
        top_radius=b.uniform(0.04, 0.08),
    )
    b.touch((shade, cord))


def _chandelier(b: Builder, cord: int, cord_end: float):
    """A hub at the end of the cord with four arms a quarter turn apart, a shade under each tip."""
    hub_radius = b.uniform(0.04, 0.06)
    hub_height = b.uniform(0.05, 0.09)
    hub = b.cylinder((0, cord_end - hub_height / 2 + OVERLAP, 0), hub_radius, hub_height, "hub", "lamp_body")
    b.touch((hub, cord))
    length = b.uniform(0.2, 0.35)
    arm_thickness = b.uniform(0.015, 0.025)
    arm_y = cord_end - hub_height / 2
    shade_radius = b.uniform(0.03, 0.05)
    shade_height = b.uniform(0.06, 0.12)
    arms, shades = [], []
    for k in range(4):
        angle = k * PI / 2
        mid = 0.8 * hub_radius + length / 2
        cx, cz = mid * math.cos(angle), -mid * math.sin(angle)
        arm = b.prim(BOX, (cx, arm_y, cz), (length, arm_thickness, arm_thickness), "arm", "lamp_body", 0.0, angle)
        tip = 0.8 * hub_radius + length - shade_radius
        sx, sz = tip * math.cos(angle), -tip * math.sin(angle)
        shade = b.cylinder(
            (sx, arm_y - arm_thickness / 2 - shade_height / 2 + OVERLAP, sz),
            shade_radius,
            shade_height,
            "shade",
            "lamp_head",
            top_radius=shade_radius * 0.7,
        )
        b.touch((arm, hub), (shade, arm))
        arms.append(arm)
        shades.append(shade)
    b.group("rotation-y4", arms)
    b.group("translation", shades)  # round shades: translation ties rotation, and wins
