"""Symmetry-aware re-ranking of the what module's candidates (Sec. 5).

"When retrieving a part to connect with slots that were part of a symmetry group in their original
shape, we alter the rank order of parts returned by our "what" module to prioritize (a) parts that
occurred in symmetry groups in the dataset, followed by (b) parts that are approximately
symmetrical according to chamfer distance" (Sec. 5).

Our reading, where the paper leaves room:

- A target slot u_ij "was part of a symmetry group" when the part j it touched in its source shape
  was in a symmetry group there (a seat's slot where a leg of four symmetric legs sat).
- Its *siblings* are the parts already attached, in G', at other slots of the same part whose
  source neighbours were in the same group (the legs already standing on that seat).
- Tiers, best first, NLL order inside a tier:
  0. a part that was in the same source symmetry group as a sibling (its symmetric copy in the
     dataset) -- "(a)" in its strongest form.  For a translation group this includes the sibling
     itself (a translated copy is the same part).  For mirror and rotation groups it excludes the
     parts already in G': assembly (Sec. 6) moves and scales parts but never turns or mirrors
     them, so the same mesh used again would stand in the same orientation (measured: four
     copies of one star foot on one spot), while the group's other members are the dataset's
     mirrored / turned copies;
  1. any part that was in a symmetry group in its source shape -- "(a)";
  2. a part approximately symmetric to a sibling by chamfer distance -- "(b)";
  3. every other candidate.
- The margin of rule 3 is then 100 instead of 60 (``rules.nll_margin``), and the tiers order only the candidates
  within it.  ``GenerationOptions.sibling_copies`` (not in the paper) lets tier 0 in beyond the margin too.
"""

from __future__ import annotations

import numpy as np

from ..geometry import chamfer, reflect, rotate_y

APPROX_SYMMETRY_TOLERANCE = 0.05
"""Not in the paper (Sec. 5 "(b) approximately symmetrical according to chamfer distance"): two parts
count as approximately symmetric when the chamfer distance of their centred point samples, under the
best of identity, x / z mirror and quarter turns about y, is below this share of their mean
bounding-sphere radius (the same scale as supp. A's symmetry test, a little looser)."""

EXTENT_PREFILTER = 0.3
"""Not in the paper, speed only: the chamfer of tier (b) is computed only for candidates whose box
sizes (x and z swapped for a quarter turn) differ from a sibling's by at most this share of their
mean bounding-sphere radius per axis; boxes further apart are never within the chamfer tolerance."""

TIER_SIBLING_GROUP, TIER_IN_GROUP, TIER_CHAMFER, TIER_OTHER = 0, 1, 2, 3


def targets_and_siblings(builder, bank, v_target) -> tuple[bool, set[int]]:
    """(is any target slot's source neighbour in a symmetry group, bank entries of its siblings)."""
    involved, siblings = False, set()
    slot_part = np.asarray(builder._slot_part)
    for v in v_target:
        group = bank.neighbour_group[builder.slot_bank[v]][builder.slot_local[v]]
        if group < 0:
            continue
        involved = True
        for u in np.flatnonzero(slot_part == slot_part[v]):
            if u == v or builder.partner[u] < 0:
                continue
            if bank.neighbour_group[builder.slot_bank[u]][builder.slot_local[u]] == group:
                siblings.add(builder.part_bank[slot_part[builder.partner[u]]])
    return involved, siblings


def group_tiers(candidates: np.ndarray, bank, siblings: set[int], used=()) -> np.ndarray:
    """Tier 0, 1 or (provisionally) 3 of each candidate; tier 2 needs geometry (``ApproxSymmetry``).

    ``used``: bank entries already in G' (excluded from tier 0 for mirror and rotation groups).
    """
    candidates = np.asarray(candidates, np.int64)
    groups = bank.group_of[candidates]
    tier = np.where(groups >= 0, TIER_IN_GROUP, TIER_OTHER)
    same = np.zeros(len(candidates), bool)
    fresh = ~np.isin(candidates, np.asarray(list(used), np.int64))
    for s in siblings:
        group = bank.group_of[s]
        if group < 0:
            same |= candidates == s  # no group: the part itself is its only copy
        elif bank.group_kind[group] == "translation":
            same |= groups == group
        else:
            same |= (groups == group) & fresh
    return np.where(same, TIER_SIBLING_GROUP, tier)


CHAMFER_CHUNK = 64
"""Candidates compared per vectorised chamfer call (memory only)."""


def _centred(points: np.ndarray) -> np.ndarray:
    p = np.asarray(points, float)
    return p - 0.5 * (p.min(0) + p.max(0))


def _images(p: np.ndarray) -> np.ndarray:
    """(6, k, 3): centred points under identity, x and z mirrors and three quarter turns about y."""
    return np.stack([p, reflect(p, 0, 0.0), reflect(p, 2, 0.0)] + [rotate_y(p, k, np.zeros(2)) for k in (1, 2, 3)])


def best_chamfer(candidates: np.ndarray, images: np.ndarray) -> np.ndarray:
    """(L,) symmetric chamfer distance of each candidate sample (L, k, 3) to the best of ``images``
    (I, m, 3), every set already centred.  The image set is closed under inversion, so moving the
    sibling instead of the candidate gives the same minimum."""
    return chamfer(candidates[:, None], images[None], dense=True).min(1)


def symmetric_chamfer(a: np.ndarray, b: np.ndarray) -> float:
    """Chamfer distance of two point samples, centred, under the best of the supp. A symmetry kinds
    (identity for translation, mirrors in x and z, quarter turns about y), over their mean radius."""
    a, b = _centred(a), _centred(b)
    radius = 0.5 * (np.linalg.norm(a, axis=1).max() + np.linalg.norm(b, axis=1).max())
    return float(best_chamfer(a[None], _images(b))[0]) / max(radius, 1e-9)


def similar_boxes(extents: np.ndarray, other: np.ndarray) -> np.ndarray:
    """Which rows of ``extents`` (M, 3) are within ``EXTENT_PREFILTER`` of the box ``other`` (3,)."""
    radius = 0.25 * (np.linalg.norm(extents, axis=1) + np.linalg.norm(other))
    limit = (EXTENT_PREFILTER * radius)[:, None]
    same = (np.abs(extents - other) <= limit).all(1)
    turned = (np.abs(extents[:, [2, 1, 0]] - other) <= limit).all(1)
    return same | turned


class ApproxSymmetry:
    """Tier (b): which candidates are approximately symmetric to a sibling by chamfer distance.

    ``points_of(entry)`` gives a bank entry's surface sample (any pose; it is centred here).  Answers
    are kept per (sibling, candidate) pair, so that attempts of a run reuse them.
    """

    def __init__(self, bank, points_of):
        self.bank, self.points_of = bank, points_of
        self._samples: dict[int, tuple[np.ndarray, float]] = {}
        self._pairs: dict[tuple[int, int], bool] = {}

    def _sample(self, entry: int):
        if entry not in self._samples:
            p = _centred(self.points_of(entry))
            self._samples[entry] = (p, float(np.linalg.norm(p, axis=1).max()))
        return self._samples[entry]

    def tiers(self, candidates: np.ndarray, siblings: set[int]) -> np.ndarray:
        """TIER_CHAMFER for candidates approximately symmetric to some sibling, TIER_OTHER otherwise."""
        candidates = np.asarray(candidates, np.int64)
        out = np.full(len(candidates), TIER_OTHER)
        for s in sorted(siblings):
            near = np.flatnonzero(
                (out == TIER_OTHER) & similar_boxes(self.bank.extents[candidates], self.bank.extents[s])
            )
            todo = [k for k in near if (s, int(candidates[k])) not in self._pairs]
            if todo:
                ps, rs = self._sample(s)
                images = _images(ps)
                for c0 in range(0, len(todo), CHAMFER_CHUNK):
                    chunk = todo[c0 : c0 + CHAMFER_CHUNK]
                    samples = [self._sample(int(candidates[k])) for k in chunk]
                    dist = best_chamfer(np.stack([p for p, _ in samples]), images)
                    radius = 0.5 * (np.array([r for _, r in samples]) + rs)
                    for k, d, r in zip(chunk, dist, radius):
                        self._pairs[(s, int(candidates[k]))] = bool(d / max(r, 1e-9) < APPROX_SYMMETRY_TOLERANCE)
            for k in near:
                if self._pairs[(s, int(candidates[k]))]:
                    out[k] = TIER_CHAMFER
        return out
