"""Root (Sec. 7, Table 1): is there a connected path of contacts from the ground to every part?

Protocol (ShapeAssembly's ``check_rooted``, which the paper says it follows):
- the ground is the plane y = lowest y of the shape (generated shapes have no absolute floor);
- a part stands on the ground when its lowest vertex is within ``tol`` of that plane;
- two parts are in contact when their surfaces come within ``tol`` of each other, or one lies
  inside the other;
- ``tol`` = 2 % of the shape's bounding-box diagonal (ShapeAssembly's ``0.02 * mesh.scale``);
- the shape is rooted when every part is reached from the ground through contacts.

Surface distance is measured on points sampled from each surface (plus its vertices) with a
KD-tree.  Sampling can only overestimate a distance, never underestimate it, so a floating part
is never joined by accident; the sample spacing is half the tolerance so touching parts, whose
true distance is 0, come out far below it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh
from scipy.spatial import ConvexHull, cKDTree

from ..geometry import box_gap


@dataclass(frozen=True)
class RootConfig:
    tolerance: float = 0.02  # contact tolerance, share of the shape's bounding-box diagonal (ShapeAssembly)
    spacing: float = 0.5  # sample spacing on each surface, share of the tolerance
    min_points: int = 32  # per part
    max_points: int = 20000  # per part
    seed: int = 0


def contact_tolerance(meshes, config: RootConfig = RootConfig()) -> float:
    """The absolute contact tolerance for one shape: ``config.tolerance`` x its box diagonal."""
    b = np.stack([np.asarray(m.bounds, float) for m in meshes])
    lo, hi = b[:, 0].min(0), b[:, 1].max(0)
    return float(config.tolerance * np.linalg.norm(hi - lo))


def _surface_points(mesh: trimesh.Trimesh, spacing: float, config: RootConfig) -> np.ndarray:
    count = int(np.clip(np.ceil(mesh.area / spacing**2), config.min_points, config.max_points))
    points, _ = trimesh.sample.sample_surface(mesh, count, seed=config.seed)
    return np.concatenate([np.asarray(points, float), np.asarray(mesh.vertices, float)])


def _inside_hull(point: np.ndarray, vertices: np.ndarray) -> bool:
    """Whether ``point`` lies in the convex hull of ``vertices`` (a part's hull stands in for the part)."""
    try:
        eq = ConvexHull(vertices).equations
    except Exception:  # flat or degenerate part: it has no inside
        return False
    return bool((eq[:, :3] @ point + eq[:, 3] <= 1e-9).all())


def contact_pairs(meshes, config: RootConfig = RootConfig(), tol: float | None = None) -> list[tuple[int, int]]:
    """Sorted (i, j), i < j, of parts whose surfaces are within ``tol`` (or nested one in the other)."""
    meshes = list(meshes)
    tol = contact_tolerance(meshes, config) if tol is None else tol
    spacing = max(config.spacing * tol, 1e-9)
    boxes = [np.asarray(m.bounds, float) for m in meshes]
    points = [None] * len(meshes)
    trees = [None] * len(meshes)

    def tree(i):
        if trees[i] is None:
            points[i] = _surface_points(meshes[i], spacing, config)
            trees[i] = cKDTree(points[i])
        return trees[i]

    pairs = []
    for i in range(len(meshes)):
        for j in range(i + 1, len(meshes)):
            if box_gap(boxes[i], boxes[j]) > tol:
                continue  # boxes apart: the parts are too
            ti, tj = tree(i), tree(j)
            small, big = (i, tj) if len(points[i]) <= len(points[j]) else (j, ti)
            d, _ = big.query(points[small], k=1, distance_upper_bound=tol)
            if np.isfinite(d).any():
                pairs.append((i, j))
                continue
            # no surface within tol: still in contact if one part sits wholly inside the other
            for a, b in ((i, j), (j, i)):
                if (
                    (boxes[a][0] >= boxes[b][0] - tol).all()
                    and (boxes[a][1] <= boxes[b][1] + tol).all()
                    and _inside_hull(np.asarray(meshes[a].vertices[0], float), np.asarray(meshes[b].vertices, float))
                ):
                    pairs.append((i, j))
                    break
    return pairs


@dataclass
class RootResult:
    rooted: bool
    grounded: list[int]  # parts standing on the ground
    unreached: list[int]  # parts with no contact path to the ground
    contacts: list[tuple[int, int]]
    tolerance: float


def root_check(meshes, config: RootConfig = RootConfig(), ground: float | None = None) -> RootResult:
    """Rootedness of one shape with its details.  ``ground`` = the floor's y (default: the lowest y)."""
    meshes = list(meshes)
    tol = contact_tolerance(meshes, config)
    lows = np.array([float(np.asarray(m.vertices)[:, 1].min()) for m in meshes])
    floor = lows.min() if ground is None else float(ground)
    grounded = [int(i) for i in np.flatnonzero(lows <= floor + tol)]
    contacts = contact_pairs(meshes, config, tol)
    nbrs = {i: [] for i in range(len(meshes))}
    for i, j in contacts:
        nbrs[i].append(j)
        nbrs[j].append(i)
    seen, stack = set(grounded), list(grounded)
    while stack:
        for k in nbrs[stack.pop()]:
            if k not in seen:
                seen.add(k)
                stack.append(k)
    unreached = [i for i in range(len(meshes)) if i not in seen]
    return RootResult(not unreached, grounded, unreached, contacts, tol)


def is_rooted(meshes, config: RootConfig = RootConfig(), ground: float | None = None) -> bool:
    return root_check(meshes, config, ground).rooted
