"""Symmetry detection and pruning between parts (supp. A, "Detecting Symmetry", "Pruning Symmetry").

Three kinds of pairwise symmetry, as the paper restricts them: translation, reflection in planes
parallel to the coordinate planes, and quarter turns about the vertical (y) axis.  One graph per
kind joins symmetric pairs; its connected components are the symmetry groups.  Pruning then keeps
each part in at most one group: larger groups first, ties broken translation > rotation >
reflection ("the simpler explanation").
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from ..geometry import chamfer, quarter_turn_axis, reflect, rotate_y

# Pruning priority among groups of equal size (supp. A): translation > rotational > reflectional.
KIND_PRIORITY = {"translation": 0, "rotation-y4": 1, "reflection-x": 2, "reflection-y": 3, "reflection-z": 4}
AXES = "xyz"


@dataclass
class PartCloud:
    """What symmetry and adjacency tests need of one part."""

    points: np.ndarray  # (n, 3) world-space surface samples
    tree: cKDTree  # over ``points``
    centre: np.ndarray  # box centre
    extent: np.ndarray  # box size
    radius: float  # bounding-sphere radius about ``centre``
    probe: np.ndarray  # a subsample of ``points`` used as the query side of chamfer tests


def _close(a: np.ndarray, b: np.ndarray, tol: float) -> bool:
    return bool(np.all(np.abs(a - b) <= tol))


def _extent_tol(a: PartCloud, b: PartCloud, rel: float) -> float:
    return rel * 0.5 * (a.radius + b.radius)


def is_translation(a: PartCloud, b: PartCloud, tol: float) -> bool:
    """B is A moved by the difference of their box centres."""
    t = b.centre - a.centre
    if np.linalg.norm(t) < 1e-6 or not _close(a.extent, b.extent, _extent_tol(a, b, tol) / 2):
        return False
    # symmetric chamfer of T(A) and B as d(T A -> B) and d(T^-1 B -> A), so the stored trees serve
    return chamfer(a.probe + t, b.probe - t, tree_a=a.tree, tree_b=b.tree) < tol * 0.5 * (a.radius + b.radius)


def is_reflection(a: PartCloud, b: PartCloud, axis: int, tol: float) -> bool:
    """B is A mirrored in the plane x[axis] = the midpoint of their centres."""
    scale = 0.5 * (a.radius + b.radius)
    if abs(b.centre[axis] - a.centre[axis]) < 1e-6 or not _close(a.extent, b.extent, tol * scale / 2):
        return False
    other = [k for k in range(3) if k != axis]
    if not _close(a.centre[other], b.centre[other], tol * scale):
        return False
    plane = 0.5 * (a.centre[axis] + b.centre[axis])
    mirrored = chamfer(reflect(a.probe, axis, plane), reflect(b.probe, axis, plane), tree_a=a.tree, tree_b=b.tree)
    return mirrored < tol * scale


def _quarter_turn_matches(a: PartCloud, b: PartCloud, k: int, axis: np.ndarray, tol: float) -> bool:
    scale = 0.5 * (a.radius + b.radius)
    ext = a.extent[[2, 1, 0]] if k % 2 else a.extent
    if not _close(ext, b.extent, tol * scale / 2):
        return False
    centre = rotate_y(a.centre[None], k, axis)[0]
    if not _close(centre, b.centre, tol * scale):
        return False
    turned = chamfer(rotate_y(a.probe, k, axis), rotate_y(b.probe, -k, axis), tree_a=a.tree, tree_b=b.tree)
    return turned < tol * scale


def rotation_partners(a_index: int, clouds: list[PartCloud], tol: float) -> set[int]:
    """Parts that a quarter turn maps A onto, about an axis whose whole 4-orbit of A exists.

    Any two congruent upright parts at one height are one quarter turn apart about *some* axis,
    so a pair alone proves nothing; 4-way rotational symmetry needs all four images of A.
    """
    a = clouds[a_index]
    found: set[int] = set()
    for j, b in enumerate(clouds):
        if j == a_index or abs(a.centre[1] - b.centre[1]) > tol * a.radius:
            continue
        axis = quarter_turn_axis(a.centre, b.centre)
        if np.linalg.norm(axis - a.centre[[0, 2]]) < 1e-6:
            continue
        orbit = []
        for k in (1, 2, 3):
            match = [m for m, c in enumerate(clouds) if m != a_index and _quarter_turn_matches(a, c, k, axis, tol)]
            if not match:
                break
            orbit.append(match[0])
        if len(orbit) == 3 and len(set(orbit)) == 3:
            found.update(orbit)
    return found


def _components(n: int, pairs) -> list[tuple[int, ...]]:
    parent = list(range(n))

    def find(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for i, j in pairs:
        parent[find(i)] = find(j)
    comps: dict[int, list[int]] = {}
    for i in range(n):
        comps.setdefault(find(i), []).append(i)
    return sorted(tuple(c) for c in comps.values() if len(c) > 1)


def detect_symmetry_groups(clouds: list[PartCloud], tol: float) -> list[tuple[str, tuple[int, ...]]]:
    """All symmetry groups before pruning: connected components of each kind's pair graph."""
    n = len(clouds)
    pairs: dict[str, set] = {k: set() for k in KIND_PRIORITY}
    for i in range(n):
        for j in range(i + 1, n):
            if is_translation(clouds[i], clouds[j], tol):
                pairs["translation"].add((i, j))
            for axis in range(3):
                if is_reflection(clouds[i], clouds[j], axis, tol):
                    pairs[f"reflection-{AXES[axis]}"].add((i, j))
    for i in range(n):
        for j in rotation_partners(i, clouds, tol):
            pairs["rotation-y4"].add((min(i, j), max(i, j)))
    groups = [(kind, comp) for kind in KIND_PRIORITY for comp in _components(n, pairs[kind])]
    return sorted(groups, key=lambda g: (g[1], KIND_PRIORITY[g[0]]))


def prune_symmetry_groups(groups) -> list[tuple[str, tuple[int, ...]]]:
    """Keep each part in at most one group (supp. A, "Pruning Symmetry").

    Larger groups first; among equal sizes translation > rotation > reflection.  A group that
    shares a part with a group already kept is dropped whole (our choice: the paper does not say
    whether its remaining parts may regroup; dropping keeps every kept group a detected one).
    """
    taken: set[int] = set()
    kept = []
    for kind, members in sorted(groups, key=lambda g: (-len(g[1]), KIND_PRIORITY[g[0]], g[1])):
        if taken.isdisjoint(members):
            kept.append((kind, members))
            taken.update(members)
    return sorted(kept, key=lambda g: g[1])
