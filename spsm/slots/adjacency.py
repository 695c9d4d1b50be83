"""Adjacency between parts (supp. A, "Detecting Adjacency").

Two parts are adjacent when the smallest distance between their point clouds is below
tau = theta * r, with r the average bounding-sphere radius of the two.  A first pass uses
theta = 0.05 (StructureNet's setting).  A second pass raises theta for pairs next to a symmetry
group (groups before pruning): to 0.1 if A is in a group and B touches another part of that group,
or vice versa, and to 0.3 if the group has more than 3 parts and at least 3 of its other parts
touch B.  The pair's final theta is also the one its slots are cut with (Sec. 4.2).
"""

from __future__ import annotations

import numpy as np

from ..config import ExtractionConfig
from ..geometry import box_gap
from .symmetry import PartCloud


def pair_radius(a: PartCloud, b: PartCloud) -> float:
    """r of supp. A: the average bounding-sphere radius of the two parts."""
    return 0.5 * (a.radius + b.radius)


def smallest_distances(clouds: list[PartCloud], bounds: list[np.ndarray], theta_max: float) -> dict:
    """Smallest point distance of every pair that could be adjacent at ``theta_max``.

    Pairs whose boxes are further apart than ``theta_max * r`` cannot be, and are skipped.
    """
    out = {}
    n = len(clouds)
    for i in range(n):
        for j in range(i + 1, n):
            limit = theta_max * pair_radius(clouds[i], clouds[j])
            if box_gap(bounds[i], bounds[j]) >= limit:
                continue
            d, _ = clouds[j].tree.query(clouds[i].points, k=1, distance_upper_bound=limit)
            dmin = float(d.min())
            if np.isfinite(dmin):
                out[(i, j)] = dmin
    return out


def second_pass_theta(i: int, j: int, first: set, groups, config: ExtractionConfig) -> float:
    """theta for pair (i, j) after the symmetry-aware second pass (supp. A)."""
    theta = config.theta
    for a, b in ((i, j), (j, i)):
        for _, members in groups:
            if a not in members:
                continue
            others = [g for g in members if g != a and (min(g, b), max(g, b)) in first]
            if not others:
                continue
            theta = max(theta, config.theta_symmetric)
            if len(members) >= config.large_group_min_parts and len(others) >= config.large_group_min_adjacent:
                theta = max(theta, config.theta_symmetric_large)
    return theta


def detect_adjacency(clouds, bounds, raw_groups, config: ExtractionConfig) -> dict[tuple[int, int], float]:
    """Adjacent pairs (i < j) mapped to the theta that made them so (both passes of supp. A)."""
    dist = smallest_distances(clouds, bounds, config.theta_symmetric_large)
    r = {p: pair_radius(clouds[p[0]], clouds[p[1]]) for p in dist}
    first = {p for p, d in dist.items() if d < config.theta * r[p]}
    adjacent = {}
    for p, d in dist.items():
        theta = second_pass_theta(p[0], p[1], first, raw_groups, config)
        if d < theta * r[p]:
            adjacent[p] = theta
    return adjacent
