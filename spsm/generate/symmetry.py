"""Symmetry-aware re-ranking of the what module's candidates (Sec. 5, supp. B).

"When retrieving a part to connect with slots that were part of a symmetry group in their original
shape, we alter the rank order of parts returned by our "what" module to prioritize (a) parts that
occurred in symmetry groups in the dataset, followed by (b) parts that are approximately
symmetrical according to chamfer distance" (Sec. 5).

Our reading, where the paper leaves room (the closing note of issue 5 explains it):

- A target slot u_ij "was part of a symmetry group" when the part j it touched in its source shape
  was in a symmetry group there (a seat's slot where a leg of four symmetric legs sat).
- Its *siblings* are the parts already attached, in G', at other slots of the same part whose
  source neighbours were in the same group (the legs already standing on that seat).
- Tiers, best first, NLL order inside a tier:
  0. a sibling itself, or a part that was in the same source symmetry group as a sibling (its
     symmetric copy in the dataset) -- "(a)" in its strongest form;
  1. any part that was in a symmetry group in its source shape -- "(a)";
  2. a part approximately symmetric to a sibling by chamfer distance -- "(b)";
  3. every other candidate.
- The margin of rule 3 is then 100 instead of 60 (``rules.nll_margin``).
"""

from __future__ import annotations

import numpy as np

from ..geometry import reflect, rotate_y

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


def group_tiers(candidates: np.ndarray, bank, siblings: set[int]) -> np.ndarray:
    """Tier 0, 1 or (provisionally) 3 of each candidate; tier 2 needs geometry (``chamfer_tiers``)."""
    groups = bank.group_of[candidates]
    tier = np.where(groups >= 0, TIER_IN_GROUP, TIER_OTHER)
    sib = np.array(sorted(siblings), np.int64)
    if len(sib):
        sib_groups = bank.group_of[sib]
        same = np.isin(candidates, sib) | ((groups >= 0) & np.isin(groups, sib_groups[sib_groups >= 0]))
        tier = np.where(same, TIER_SIBLING_GROUP, tier)
    return tier


def _centred(points: np.ndarray) -> np.ndarray:
    p = np.asarray(points, float)
    return p - 0.5 * (p.min(0) + p.max(0))


def _chamfer(a: np.ndarray, b: np.ndarray) -> float:
    d = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2)
    return 0.5 * (d.min(1).mean() + d.min(0).mean())


def symmetric_chamfer(a: np.ndarray, b: np.ndarray) -> float:
    """Chamfer distance of two centred point samples under the best of the supp. A symmetry kinds
    (identity for translation, mirrors in x and z, quarter turns about y), over their mean radius."""
    a, b = _centred(a), _centred(b)
    radius = 0.5 * (np.linalg.norm(a, axis=1).max() + np.linalg.norm(b, axis=1).max())
    images = [a, reflect(a, 0, 0.0), reflect(a, 2, 0.0)] + [rotate_y(a, k, np.zeros(2)) for k in (1, 2, 3)]
    return min(_chamfer(m, b) for m in images) / max(radius, 1e-9)


def similar_boxes(extents: np.ndarray, other: np.ndarray) -> np.ndarray:
    """Which rows of ``extents`` (M, 3) are within ``EXTENT_PREFILTER`` of the box ``other`` (3,)."""
    radius = 0.25 * (np.linalg.norm(extents, axis=1) + np.linalg.norm(other))
    limit = (EXTENT_PREFILTER * radius)[:, None]
    same = (np.abs(extents - other) <= limit).all(1)
    turned = (np.abs(extents[:, [2, 1, 0]] - other) <= limit).all(1)
    return same | turned


def chamfer_tiers(candidates: np.ndarray, siblings: set[int], bank, points_of) -> np.ndarray:
    """TIER_CHAMFER for candidates approximately symmetric to some sibling, TIER_OTHER otherwise.

    ``points_of(entry)`` gives a bank entry's surface sample (any pose; it is centred here).
    """
    candidates = np.asarray(candidates, np.int64)
    out = np.full(len(candidates), TIER_OTHER)
    for s in sorted(siblings):
        near = np.flatnonzero((out == TIER_OTHER) & similar_boxes(bank.extents[candidates], bank.extents[s]))
        ps = points_of(s)
        for k in near:
            if symmetric_chamfer(points_of(int(candidates[k])), ps) < APPROX_SYMMETRY_TOLERANCE:
                out[k] = TIER_CHAMFER
    return out
