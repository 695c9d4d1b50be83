"""The nearest dataset shape to each generated shape (the generalisation view of Fig. 8).

Fig. 8 shows generated shapes beside training shapes to argue they are new recombinations, not
copies.  ``nearest_shapes`` finds, for each query shape, the closest of a set of candidate shapes
(e.g. the category's train split) by one of two distances, both on normalised point clouds (centred
on the bounding-box centre, scaled into the unit sphere, as the PointNets see them):

- ``"chamfer"`` (default): symmetric Chamfer distance, mean nearest-point distance both ways;
- ``"features"``: Euclidean distance between the category PointNet's 64-d FD features.

Deterministic: query k is sampled with seed ``seed + k``, candidate k with ``seed + 10_000 + k``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial import cKDTree

from ..errors import SpsmError
from ..geometry import chamfer
from .pointnet import point_clouds
from .shapes import as_eval_shapes

DISTANCES = ("chamfer", "features")
CANDIDATE_SEED_OFFSET = 10_000


@dataclass(frozen=True)
class Neighbour:
    """The ``rank``-th nearest candidate to one query: its index in the candidates, name and distance."""

    index: int
    name: str
    distance: float
    rank: int = 0


def distance_matrix(
    shapes, candidates, by: str = "chamfer", classifier=None, points: int = 1024, seed: int = 0
) -> np.ndarray:
    """(len(shapes), len(candidates)) distances by ``"chamfer"`` or ``"features"``."""
    if by not in DISTANCES:
        raise SpsmError(f"unknown distance {by!r}; choose one of {', '.join(DISTANCES)}.")
    queries, cands = as_eval_shapes(shapes), as_eval_shapes(candidates)
    if by == "features":
        from .classifiers import load_category_classifier

        clf = load_category_classifier() if classifier is None else classifier
        fq, fc = clf.features(queries, seed), clf.features(cands, seed + CANDIDATE_SEED_OFFSET)
        return np.linalg.norm(fq[:, None, :] - fc[None, :, :], axis=-1)
    if points < 1:
        raise SpsmError(f"points must be positive, got {points}.")
    pq = point_clouds(queries, points, seed)
    pc = point_clouds(cands, points, seed + CANDIDATE_SEED_OFFSET)
    trees_q = [cKDTree(p) for p in pq]
    out = np.empty((len(pq), len(pc)))
    for j, c in enumerate(pc):
        tree_c = cKDTree(c)
        for i, q in enumerate(pq):
            out[i, j] = chamfer(q, c, tree_a=trees_q[i], tree_b=tree_c)
    return out


def nearest_shapes(
    shapes, candidates, by: str = "chamfer", k: int = 1, classifier=None, points: int = 1024, seed: int = 0
) -> list[list[Neighbour]]:
    """For each of ``shapes``, its ``k`` nearest ``candidates`` (closest first).

    ``shapes`` and ``candidates``: anything ``as_eval_shape`` takes (generated results, assembled
    shapes, dataset ``Shape``\\ s).  Ties keep the candidates' order.
    """
    candidates = list(candidates)
    if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or not 1 <= k <= len(candidates):
        raise SpsmError(f"k must be between 1 and the {len(candidates)} candidates, got {k!r}.")
    d = distance_matrix(shapes, candidates, by, classifier, points, seed)
    names = [s.name for s in as_eval_shapes(candidates)]
    out = []
    for row in d:
        order = np.argsort(row, kind="stable")[:k]
        out.append([Neighbour(int(j), names[j], float(row[j]), r) for r, j in enumerate(order)])
    return out
