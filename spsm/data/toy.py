"""The procedural toy dataset: chairs, tables, storage and lamps made of boxes and frusta.

Each category has four or more structure families (DESIGN.md section 5) with continuous
dimensions.  Parts that belong together touch or overlap by ``OVERLAP``; parts that do not
belong together keep a clear gap (``GAP``), so that the true contact graph is unambiguous.
Every shape records its ground truth while it is built: labels, a small hierarchy, the true
contact pairs and the symmetry groups that the paper's rules (supp. A) should find, with their
kind chosen by the paper's tie rule (larger group first; translation > rotation > reflection).

Everything is deterministic from ``(seed, category, index)``.
"""

from __future__ import annotations

import math

import numpy as np

from .primitives import BOX, FRUSTUM

CATEGORIES = ("chair", "table", "storage", "lamp")
SPLITS = ("train", "val", "test")
SPLIT_SIZES = {"train": 400, "val": 50, "test": 100}
DEFAULT_SEED = 2022

OVERLAP = 0.004   # how far touching parts interpenetrate
GAP = 0.05        # the least clearance between parts that do not touch
PI = math.pi


class _Builder:
    """Collects primitives with their labels, contacts and symmetry groups."""

    def __init__(self, rng: np.random.Generator):
        self.rng = rng
        self.kinds: list[int] = []
        self.params: list[list[float]] = []
        self.labels: list[str] = []
        self.parents: list[str] = []
        self.contacts: set[tuple[int, int]] = set()
        self.groups: list[tuple[str, tuple[int, ...]]] = []

    def u(self, lo, hi):
        return float(self.rng.uniform(lo, hi))

    def prim(self, kind, centre, size, label, parent, rot_z=0.0, rot_y=0.0) -> int:
        self.kinds.append(kind)
        self.params.append([*map(float, centre), *map(float, size), float(rot_z), float(rot_y)])
        self.labels.append(label)
        self.parents.append(parent)
        return len(self.kinds) - 1

    def box(self, lo, hi, label, parent) -> int:
        lo, hi = np.asarray(lo, float), np.asarray(hi, float)
        return self.prim(BOX, (lo + hi) / 2, hi - lo, label, parent)

    def cylinder(self, centre, radius, length, label, parent, axis="y", top_radius=None) -> int:
        """A frustum along ``axis``; ``top_radius`` defaults to ``radius`` (a cylinder)."""
        rt = radius if top_radius is None else top_radius
        rot = {"y": (0.0, 0.0), "x": (PI / 2, 0.0), "z": (PI / 2, PI / 2)}[axis]
        return self.prim(FRUSTUM, centre, (2 * radius, length, 2 * rt), label, parent, *rot)

    def touch(self, *pairs):
        for i, j in pairs:
            self.contacts.add((min(i, j), max(i, j)))

    def group(self, kind, parts):
        if len(parts) > 1:
            self.groups.append((kind, tuple(sorted(parts))))


def _distinct(b: _Builder, lo, hi, avoid, margin):
    """A uniform draw from [lo, hi] at least ``margin`` away from ``avoid`` (avoids accidental symmetry)."""
    for _ in range(100):
        x = b.u(lo, hi)
        if abs(x - avoid) >= margin:
            return x
    return lo if abs(lo - avoid) > abs(hi - avoid) else hi


# ----------------------------------------------------------------------------------- chair
def _chair(b: _Builder):
    w = b.u(0.42, 0.56)
    d = _distinct(b, 0.38, 0.52, w, 0.04)        # never square: no accidental 4-fold symmetry
    t = b.u(0.04, 0.07)
    seat_y = b.u(0.40, 0.48)                      # height of the seat's underside
    seat = b.box((-w / 2, seat_y, -d / 2), (w / 2, seat_y + t, d / 2), "seat", "chair_seat")
    top = seat_y + t
    base = ["four_legs", "legs_stretchers", "pedestal_star", "runners"][b.rng.integers(4)]
    back = ["panel", "posts_slats", "posts_rails"][b.rng.integers(3)]
    arms = bool(b.rng.random() < 0.35)
    leg_h = seat_y

    if base in ("four_legs", "legs_stretchers"):
        s = b.u(0.03, 0.05)
        inset = s / 2 + b.u(0.01, 0.03)
        round_legs = bool(b.rng.random() < 0.4)
        legs = []
        for x in (-1, 1):
            for z in (-1, 1):
                cx, cz = x * (w / 2 - inset), z * (d / 2 - inset)
                if round_legs:
                    i = b.cylinder((cx, (seat_y + OVERLAP) / 2, cz), s / 2, seat_y + OVERLAP, "leg", "chair_base")
                else:
                    i = b.box((cx - s / 2, 0, cz - s / 2), (cx + s / 2, seat_y + OVERLAP, cz + s / 2), "leg", "chair_base")
                legs.append(i)
                b.touch((i, seat))
        b.group("translation", legs)
        if base == "legs_stretchers":
            fl_bl = [(legs[0], legs[1]), (legs[2], legs[3])]      # same x, front/back legs
            r = b.u(0.008, 0.012)
            hs = b.u(0.10, 0.18)
            side = []
            for (i, j), x in zip(fl_bl, (-1, 1)):
                cx = x * (w / 2 - inset)
                length = d - 2 * inset - s + 2 * OVERLAP
                k = b.cylinder((cx, hs, 0), r, length, "stretcher", "chair_base", axis="z")
                b.touch((k, i), (k, j))
                side.append(k)
            b.group("translation", side)
            if b.rng.random() < 0.5:   # H stretcher: one cross bar between the side stretchers
                length = w - 2 * inset + 2 * OVERLAP - 2 * r
                k = b.cylinder((0, hs, 0), r * 0.9, length, "stretcher", "chair_base", axis="x")
                b.touch((k, side[0]), (k, side[1]))
            else:                       # a box of stretchers, front and back higher than the sides
                hf = hs + b.u(0.06, 0.10)
                fb = []
                for z, (i, j) in zip((-1, 1), ((legs[0], legs[2]), (legs[1], legs[3]))):
                    length = w - 2 * inset - s + 2 * OVERLAP
                    k = b.cylinder((0, hf, z * (d / 2 - inset)), r * 0.9, length, "stretcher", "chair_base", axis="x")
                    b.touch((k, i), (k, j))
                    fb.append(k)
                b.group("translation", fb)
    elif base == "pedestal_star":
        rc = b.u(0.03, 0.05)
        fh = b.u(0.03, 0.05)
        col = b.cylinder((0, (seat_y + OVERLAP) / 2, 0), rc, seat_y + OVERLAP, "column", "chair_base")
        b.touch((col, seat))
        length = b.u(0.20, 0.27)
        fw = b.u(0.03, 0.045)
        feet = []
        for k in range(4):
            ang = PI / 4 + k * PI / 2
            r0 = 0.8 * rc
            mid = r0 + length / 2
            centre = (mid * math.cos(ang), fh / 2, -mid * math.sin(ang))
            # a box along x, turned about y so that it points along ``ang``
            i = b.prim(BOX, centre, (length, fh, fw), "foot", "chair_base", 0.0, ang)
            b.touch((i, col))
            feet.append(i)
        b.group("rotation-y4", feet)
    else:  # runners: two floor bars and four uprights
        rh = b.u(0.025, 0.04)
        rw = b.u(0.025, 0.04)
        xin = w / 2 - rw / 2 - b.u(0.0, 0.03)
        run = [b.box((x * xin - rw / 2, 0, -d / 2 - 0.04), (x * xin + rw / 2, rh, d / 2 + 0.04), "runner", "chair_base")
               for x in (-1, 1)]
        b.group("translation", run)
        us = b.u(0.02, 0.03)
        ups = []
        for x, ri in zip((-1, 1), run):
            for z in (-1, 1):
                cz = z * (d / 2 - us / 2 - 0.02)
                i = b.box((x * xin - us / 2, rh - OVERLAP, cz - us / 2), (x * xin + us / 2, seat_y + OVERLAP, cz + us / 2),
                          "upright", "chair_base")
                b.touch((i, ri), (i, seat))
                ups.append(i)
        b.group("translation", ups)

    bw = b.u(0.8, 1.0) * w
    bh = _distinct(b, 0.30, 0.48, leg_h, 0.08)   # back posts never copy the legs
    zb = -d / 2
    if back == "panel":
        bt = b.u(0.03, 0.05)
        p = b.box((-bw / 2, top - OVERLAP, zb), (bw / 2, top + bh, zb + bt), "back_panel", "chair_back")
        b.touch((p, seat))
        back_depth = bt
    else:
        pw = b.u(0.03, 0.045)
        pd = 0.7 * pw
        posts = []
        for x in (-1, 1):
            cx = x * (bw / 2 - pw / 2)
            i = b.box((cx - pw / 2, top - OVERLAP, zb), (cx + pw / 2, top + bh, zb + pd), "back_post", "chair_back")
            b.touch((i, seat))
            posts.append(i)
        b.group("translation", posts)
        inner = bw / 2 - pw
        back_depth = pd
        if back == "posts_slats":
            rail_h = b.u(0.05, 0.08)
            ry0 = top + bh - rail_h - b.u(0.0, 0.03)
            rail = b.box((-inner - OVERLAP, ry0, zb + 0.1 * pd), (inner + OVERLAP, ry0 + rail_h, zb + 0.9 * pd),
                         "back_rail", "chair_back")
            b.touch((rail, posts[0]), (rail, posts[1]))
            n = int(b.rng.integers(2, 5))
            sw = b.u(0.015, 0.025)
            xs = np.linspace(-inner, inner, n + 2)[1:-1]
            slats = []
            for x in xs:
                i = b.box((x - sw / 2, top - OVERLAP, zb + 0.2 * pd), (x + sw / 2, ry0 + OVERLAP, zb + 0.8 * pd),
                          "back_slat", "chair_back")
                b.touch((i, seat), (i, rail))
                slats.append(i)
            b.group("translation", slats)
        else:  # posts_rails
            n = int(b.rng.integers(2, 4))
            rh = b.u(0.03, 0.05)
            lowest = top + b.u(0.08, 0.12)
            ys = np.linspace(lowest, top + bh - rh - 0.02, n)
            rails = []
            for y in ys:
                i = b.box((-inner - OVERLAP, y, zb + 0.15 * pd), (inner + OVERLAP, y + rh, zb + 0.85 * pd),
                          "back_rail", "chair_back")
                b.touch((i, posts[0]), (i, posts[1]))
                rails.append(i)
            b.group("translation", rails)

    if arms:
        ah = b.u(0.17, 0.24)
        sw = b.u(0.025, 0.035)
        aw = b.u(0.04, 0.06)
        at = b.u(0.025, 0.035)
        sup, arm = [], []
        for x in (-1, 1):
            cx = x * (w / 2 - aw / 2)
            cz = d / 2 - b.u(0.05, 0.09)
            s_i = b.box((cx - sw / 2, top - OVERLAP, cz - sw / 2), (cx + sw / 2, top + ah + OVERLAP, cz + sw / 2),
                        "arm_support", "chair_arm")
            a_i = b.box((cx - aw / 2, top + ah, zb + back_depth + GAP + 0.01), (cx + aw / 2, top + ah + at, d / 2),
                        "arm", "chair_arm")
            b.touch((s_i, seat), (s_i, a_i))
            sup.append(s_i)
            arm.append(a_i)
        b.group("translation", sup)
        b.group("translation", arm)
    return f"{base}/{back}" + ("/arms" if arms else "")


# ----------------------------------------------------------------------------------- table
def _table(b: _Builder):
    h = b.u(0.66, 0.78)                # underside of the top
    t = b.u(0.03, 0.06)
    base = ["four_legs", "legs_apron", "pedestal", "trestles"][b.rng.integers(4)]
    disc = base in ("four_legs", "pedestal") and b.rng.random() < 0.4
    if disc:
        rad = b.u(0.32, 0.5)
        w = d = 2 * rad
        top = b.cylinder((0, h + t / 2, 0), rad, t, "top", "table_top")
    else:
        w = b.u(0.8, 1.4)
        d = b.u(0.5, min(0.9, w - 0.12))          # clearly oblong: no accidental 4-fold symmetry
        top = b.box((-w / 2, h, -d / 2), (w / 2, h + t, d / 2), "top", "table_top")
    shelf = base in ("four_legs", "legs_apron") and b.rng.random() < 0.35

    if base in ("four_legs", "legs_apron"):
        s = b.u(0.04, 0.07)
        if disc:
            off = (w / 2) * 0.55
            xs, zs = off, off
        else:
            xs, zs = w / 2 - s / 2 - b.u(0.02, 0.06), d / 2 - s / 2 - b.u(0.02, 0.06)
        round_legs = bool(b.rng.random() < 0.4)
        legs = []
        for x in (-1, 1):
            for z in (-1, 1):
                cx, cz = x * xs, z * zs
                if round_legs:
                    i = b.cylinder((cx, (h + OVERLAP) / 2, cz), s / 2, h + OVERLAP, "leg", "table_base")
                else:
                    i = b.box((cx - s / 2, 0, cz - s / 2), (cx + s / 2, h + OVERLAP, cz + s / 2), "leg", "table_base")
                b.touch((i, top))
                legs.append(i)
        b.group("translation", legs)
        if base == "legs_apron":
            ah = b.u(0.06, 0.10)
            at = b.u(0.02, 0.03)
            y1 = h - GAP
            y0 = y1 - ah
            fb = []   # long aprons only: side aprons would meet them inside the legs
            for z, pair in zip((-1, 1), ((legs[0], legs[2]), (legs[1], legs[3]))):
                cz = z * zs
                i = b.box((-xs + s / 2 - OVERLAP, y0, cz - at / 2), (xs - s / 2 + OVERLAP, y1, cz + at / 2), "apron", "table_base")
                b.touch((i, pair[0]), (i, pair[1]))
                fb.append(i)
            b.group("translation", fb)
        if shelf:
            sy = b.u(0.10, 0.22)
            st = b.u(0.02, 0.03)
            k = b.box((-xs - s / 2 + 0.3 * s, sy, -zs - s / 2 + 0.3 * s), (xs + s / 2 - 0.3 * s, sy + st, zs + s / 2 - 0.3 * s),
                      "shelf", "table_base")
            # the shelf's corners reach into the four legs, its only contacts
            b.touch(*[(k, i) for i in legs])
    elif base == "pedestal":
        rc = b.u(0.04, 0.07)
        foot_disc = b.rng.random() < 0.5
        fh = b.u(0.03, 0.05)
        col = b.cylinder((0, (h + OVERLAP) / 2, 0), rc, h + OVERLAP, "column", "table_base")
        b.touch((col, top))
        if foot_disc:
            f = b.cylinder((0, fh / 2, 0), b.u(0.2, 0.3), fh, "foot", "table_base", top_radius=None)
            b.touch((f, col))
        else:
            length = b.u(0.22, 0.32)
            fw = b.u(0.04, 0.06)
            feet = []
            for k in range(4):
                ang = k * PI / 2 + (PI / 4 if not disc else 0.0)
                mid = 0.8 * rc + length / 2
                centre = (mid * math.cos(ang), fh / 2, -mid * math.sin(ang))
                i = b.prim(BOX, centre, (length, fh, fw), "foot", "table_base", 0.0, ang)
                b.touch((i, col))
                feet.append(i)
            b.group("rotation-y4", feet)
    else:  # trestles
        tw = b.u(0.03, 0.05)
        td = d * b.u(0.5, 0.75)
        fh = b.u(0.03, 0.05)
        xin = w / 2 - tw / 2 - b.u(0.05, 0.12)
        tr, ft = [], []
        for x in (-1, 1):
            cx = x * xin
            f = b.box((cx - 0.03, 0, -td / 2 - 0.05), (cx + 0.03, fh, td / 2 + 0.05), "foot", "table_base")
            i = b.box((cx - tw / 2, fh - OVERLAP, -td / 2), (cx + tw / 2, h + OVERLAP, td / 2), "trestle", "table_base")
            b.touch((i, top), (i, f))
            tr.append(i)
            ft.append(f)
        b.group("translation", tr)
        b.group("translation", ft)
        sh = b.u(0.05, 0.08)
        sy = b.u(0.25, 0.40)
        k = b.box((-xin + tw / 2 - OVERLAP, sy, -0.015), (xin - tw / 2 + OVERLAP, sy + sh, 0.015), "stretcher", "table_base")
        b.touch((k, tr[0]), (k, tr[1]))
    return f"{base}/{'disc' if disc else 'box'}" + ("/shelf" if shelf else "")


# --------------------------------------------------------------------------------- storage
def _storage(b: _Builder):
    w = b.u(0.5, 1.0)
    hb = b.u(0.6, 1.3)                     # height of the body (sides)
    d = b.u(0.3, 0.5)
    t = b.u(0.02, 0.03)
    base = ["legs", "plinth", "none"][b.rng.integers(3)]
    base_h = 0.0 if base == "none" else b.u(0.06, 0.14)
    y0, y1 = base_h, base_h + hb
    sides = [b.box((x * w / 2 - (t if x > 0 else 0), y0, -d / 2), (x * w / 2 + (t if x < 0 else 0), y1, d / 2), "side", "storage_frame")
             for x in (-1, 1)]
    b.group("translation", sides)
    xi = w / 2 - t                          # inner faces of the sides
    top = b.box((-w / 2, y1 - OVERLAP, -d / 2), (w / 2, y1 + t, d / 2), "top", "storage_frame")
    bottom = b.box((-xi - OVERLAP, y0, -d / 2), (xi + OVERLAP, y0 + t, d / 2), "bottom", "storage_frame")
    back = b.box((-xi - OVERLAP, y0 + t + GAP, -d / 2), (xi + OVERLAP, y1 - GAP, -d / 2 + t), "back", "storage_frame")
    b.touch((top, sides[0]), (top, sides[1]), (bottom, sides[0]), (bottom, sides[1]),
            (back, sides[0]), (back, sides[1]))
    n = int(b.rng.integers(1, 5))
    doors = b.rng.random() < 0.4
    z_back = -d / 2 + t + GAP
    z_front = d / 2 - (t + GAP if doors else 0.0)
    ys = np.linspace(y0 + t, y1, n + 2)[1:-1]
    shelves = []
    for y in ys:
        i = b.box((-xi - OVERLAP, y - t / 2, z_back), (xi + OVERLAP, y + t / 2, z_front), "shelf", "storage_shelves")
        b.touch((i, sides[0]), (i, sides[1]))
        shelves.append(i)
    b.group("translation", shelves)
    if doors:
        dd = []
        for x in (-1, 1):
            lo, hi = sorted((x * (xi + OVERLAP), x * GAP / 2))
            i = b.box((lo, y0 + t + GAP, d / 2 - t), (hi, y1 - GAP, d / 2), "door", "storage_doors")
            b.touch((i, sides[0] if x < 0 else sides[1]))
            dd.append(i)
        b.group("translation", dd)
    if base == "legs":
        s = b.u(0.03, 0.05)
        xs = xi - s / 2 - b.u(0.03, 0.06)
        zs = d / 2 - s / 2 - b.u(0.02, 0.05)
        legs = []
        for x in (-1, 1):
            for z in (-1, 1):
                i = b.box((x * xs - s / 2, 0, z * zs - s / 2), (x * xs + s / 2, y0 + OVERLAP, z * zs + s / 2), "leg", "storage_base")
                b.touch((i, bottom))
                legs.append(i)
        b.group("translation", legs)
    elif base == "plinth":
        m = b.u(0.03, 0.06)
        p = b.box((-xi + m, 0, -d / 2 + m), (xi - m, y0 + OVERLAP, d / 2 - m), "plinth", "storage_base")
        b.touch((p, bottom))
    return f"{base}/{n}shelves" + ("/doors" if doors else "")


# ------------------------------------------------------------------------------------ lamp
def _lamp(b: _Builder):
    family = ["standing", "desk", "hanging", "chandelier"][b.rng.integers(4)]
    if family == "standing":
        bh = b.u(0.03, 0.05)
        br = b.u(0.12, 0.2)
        base = b.cylinder((0, bh / 2, 0), br, bh, "base", "lamp_base", top_radius=br * b.u(0.6, 1.0))
        k = int(b.rng.integers(1, 4))
        seg = b.u(1.0, 1.5) / k
        pr = b.u(0.012, 0.02)
        poles, y = [], bh - OVERLAP
        for _ in range(k):
            i = b.cylinder((0, y + seg / 2, 0), pr, seg, "pole", "lamp_body")
            b.touch((i, base) if not poles else (i, poles[-1]))
            poles.append(i)
            y += seg - OVERLAP
        b.group("translation", poles)
        sh = b.u(0.18, 0.3)
        shade = b.cylinder((0, y + sh / 2, 0), b.u(0.15, 0.25), sh, "shade", "lamp_head", top_radius=b.u(0.06, 0.12))
        b.touch((shade, poles[-1]))
    elif family == "desk":
        bh = b.u(0.03, 0.05)
        if b.rng.random() < 0.5:
            base = b.cylinder((0, bh / 2, 0), b.u(0.09, 0.14), bh, "base", "lamp_base")
        else:
            bw = b.u(0.16, 0.26)
            base = b.box((-bw / 2, 0, -bw * 0.4), (bw / 2, bh, bw * 0.4), "base", "lamp_base")
        k = int(b.rng.integers(2, 4))
        # from vertical, towards +x; the second and third arm are never mirror images (a2 + a3 != pi)
        a2 = b.u(0.7, 1.2)
        angles = [b.u(-0.45, -0.1), a2, _distinct(b, 1.8, 2.3, PI - a2, 0.2)][:k]
        aw = b.u(0.02, 0.03)
        p = np.array([0.0, bh - OVERLAP, 0.0])
        prev = base
        for n_arm, a in enumerate(angles):
            length = b.u(0.28, 0.4)
            if n_arm == 2:   # the downward arm may not bring the head near the floor
                length = min(length, (p[1] - 0.3) / -math.cos(a))
            direction = np.array([math.sin(a), math.cos(a), 0.0])
            centre = p + direction * length / 2
            # a box along local y, turned about z by -a so that it points along ``direction``
            i = b.prim(BOX, centre, (aw, length + aw, aw * 0.8), "arm", "lamp_body", -a, 0.0)
            b.touch((i, prev))
            prev = i
            p = p + direction * length
        hr = b.u(0.05, 0.08)
        hh = b.u(0.10, 0.16)
        # a cone opening downwards under the tip of the last arm
        head = b.cylinder((p[0], p[1] - hh / 2 + aw / 2, 0), hr, hh, "head", "lamp_head", top_radius=0.4 * hr)
        b.touch((head, prev))
    else:
        ceiling = b.u(1.3, 1.7)
        ch = b.u(0.02, 0.04)
        canopy = b.cylinder((0, ceiling - ch / 2, 0), b.u(0.06, 0.1), ch, "canopy", "lamp_base")
        cord = b.u(0.25, 0.6)
        cr = b.u(0.005, 0.01)
        c = b.cylinder((0, ceiling - ch - cord / 2 + OVERLAP, 0), cr, cord + 2 * OVERLAP, "cord", "lamp_body")
        b.touch((c, canopy))
        y = ceiling - ch - cord
        if family == "hanging":
            sh = b.u(0.15, 0.3)
            shade = b.cylinder((0, y - sh / 2 + OVERLAP, 0), b.u(0.12, 0.3), sh, "shade", "lamp_head",
                               top_radius=b.u(0.04, 0.08))
            b.touch((shade, c))
        else:
            hr = b.u(0.04, 0.06)
            hh = b.u(0.05, 0.09)
            hub = b.cylinder((0, y - hh / 2 + OVERLAP, 0), hr, hh, "hub", "lamp_body")
            b.touch((hub, c))
            length = b.u(0.2, 0.35)
            at = b.u(0.015, 0.025)
            ay = y - hh / 2
            sr = b.u(0.03, 0.05)
            sh = b.u(0.06, 0.12)
            arms, shades = [], []
            for k in range(4):
                ang = k * PI / 2
                mid = 0.8 * hr + length / 2
                cx, cz = mid * math.cos(ang), -mid * math.sin(ang)
                a = b.prim(BOX, (cx, ay, cz), (length, at, at), "arm", "lamp_body", 0.0, ang)
                tip = 0.8 * hr + length - sr
                sx, sz = tip * math.cos(ang), -tip * math.sin(ang)
                s = b.cylinder((sx, ay - at / 2 - sh / 2 + OVERLAP, sz), sr, sh, "shade", "lamp_head", top_radius=sr * 0.7)
                b.touch((a, hub), (s, a))
                arms.append(a)
                shades.append(s)
            b.group("rotation-y4", arms)
            b.group("translation", shades)   # round shades: translation ties rotation, and wins
    return family


# The part hierarchy of each category (node -> parent), like PartNet's top levels.
HIERARCHY = {
    "chair": {"chair_seat": "chair", "chair_base": "chair", "chair_back": "chair", "chair_arm": "chair"},
    "table": {"table_top": "table", "table_base": "table"},
    "storage": {"storage_frame": "storage", "storage_shelves": "storage", "storage_doors": "storage",
                "storage_base": "storage"},
    "lamp": {"lamp_base": "lamp", "lamp_body": "lamp", "lamp_head": "lamp"},
}

_GENERATORS = {"chair": _chair, "table": _table, "storage": _storage, "lamp": _lamp}


def generate_shape_record(category: str, index: int, seed: int = DEFAULT_SEED) -> dict:
    """The primitives and ground truth of toy shape ``index`` of ``category`` (plain arrays)."""
    rng = np.random.default_rng([seed, CATEGORIES.index(category), index])
    b = _Builder(rng)
    family = _GENERATORS[category](b)
    return {
        "family": family,
        "kinds": np.array(b.kinds, np.int8),
        "params": np.array(b.params, np.float64),
        "labels": list(b.labels),
        "parents": list(b.parents),
        "contacts": sorted(b.contacts),
        "groups": sorted(b.groups, key=lambda g: (g[1], g[0])),
    }
