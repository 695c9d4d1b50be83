"""The min over q of Sec. 6: for every slot point, its nearest point on the partner slot.

All contacts of a batch are searched together.  Contacts are grouped into buckets of similar slot
sizes; each bucket is one padded batched matrix product (padding points sit far away), which
serves both directions of a contact (argmin over rows and over columns).  The search runs without
gradient: only the matched pairs' distances are differentiated (``objective.py``), which gives the
same gradient as differentiating the min itself.
"""

from __future__ import annotations

import math

import numpy as np
import torch

from .problem import Problem

MAX_BLOCK = 1 << 22  # distance entries per cdist call (about 16 MB in float32)


def _size_bin(k: int) -> int:
    """Round k up to the next power of sqrt(2), so that padding wastes at most half of a block side."""
    return int(math.ceil(2 ** (math.ceil(2 * math.log2(max(k, 1))) / 2)))


FAR = 1e3  # padding points sit this far away, so they are never anyone's nearest


def _padded_rows(problem: Problem, slots, width: int):
    """(B, width) point rows of ``slots``, padded with row N (the far point), and the mask."""
    start = torch.as_tensor(problem.slot_start[slots])[:, None]
    count = torch.as_tensor(problem.slot_count[slots])[:, None]
    offs = torch.arange(width)[None, :]
    mask = offs < count
    rows = torch.where(mask, start + offs, torch.full_like(start, len(problem.points)))
    return rows.to(problem.points.device), mask.to(problem.points.device)


class NearestMatcher:
    """Exact nearest partner point of every slot point, for any pose of the parts."""

    def __init__(self, problem: Problem):
        self.problem = problem
        a = np.flatnonzero(np.arange(len(problem.slot_partner)) < problem.slot_partner)  # each contact once
        b = problem.slot_partner[a]
        keys = {}
        for sa, sb in zip(a, b):
            keys.setdefault((_size_bin(problem.slot_count[sa]), _size_bin(problem.slot_count[sb])), []).append((sa, sb))
        self.blocks = []
        for (ka, kb), pairs in sorted(keys.items()):
            per_call = max(1, MAX_BLOCK // (ka * kb))
            for i in range(0, len(pairs), per_call):
                chunk = np.array(pairs[i : i + per_call])
                rows_a, mask_a = _padded_rows(problem, chunk[:, 0], ka)
                rows_b, mask_b = _padded_rows(problem, chunk[:, 1], kb)
                self.blocks.append((rows_a, mask_a, rows_b, mask_b))

    @torch.no_grad()
    def __call__(self, world: torch.Tensor) -> torch.Tensor:
        """(N,) row of the nearest partner point of each row of ``world`` (N, 3), posed points."""
        match = torch.empty(len(world), dtype=torch.long, device=world.device)
        world = torch.cat([world, world.new_full((1, 3), FAR)])  # row N: the far padding point
        for rows_a, mask_a, rows_b, mask_b in self.blocks:
            a, b = world[rows_a], world[rows_b]
            # |a - b|^2 = |a|^2 + |b|^2 - 2 a.b in one BLAS call; the argmin over b ignores |a|^2 and
            # vice versa.  Matched distances themselves are recomputed exactly in objective.py.
            ab = torch.bmm(a, b.transpose(1, 2))
            near_b = ((b * b).sum(-1)[:, None, :] - 2 * ab).argmin(2)  # for each a point
            near_a = ((a * a).sum(-1)[:, None, :] - 2 * ab.transpose(1, 2)).argmin(2)  # for each b point
            match[rows_a[mask_a]] = rows_b.gather(1, near_b)[mask_a]
            match[rows_b[mask_b]] = rows_a.gather(1, near_a)[mask_b]
        return match


class TreeMatcher:
    """The same search with one k-d tree per slot and contact (scipy), exact in float64.

    It visits contacts in a Python loop, but a tree query costs O(k log k) instead of the k_a * k_b
    of a dense block, which on this CPU makes it the faster search for slots of hundreds of points.
    """

    def __init__(self, problem: Problem):
        self.problem = problem
        self.pairs = [
            (problem.slot_rows(a), problem.slot_rows(int(problem.slot_partner[a])))
            for a in np.flatnonzero(np.arange(len(problem.slot_partner)) < problem.slot_partner)
        ]

    @torch.no_grad()
    def __call__(self, world: torch.Tensor) -> torch.Tensor:
        from scipy.spatial import cKDTree

        posed = world.detach().cpu().numpy().astype(np.float64)
        match = np.empty(len(posed), np.int64)
        for ra, rb in self.pairs:
            a, b = posed[ra], posed[rb]
            match[ra] = cKDTree(b).query(a)[1] + rb.start
            match[rb] = cKDTree(a).query(b)[1] + ra.start
        return torch.as_tensor(match, device=world.device)


def make_matcher(problem: Problem, kind: str = "tree"):
    """``"tree"`` (scipy k-d trees, the CPU default) or ``"blocks"`` (padded torch blocks, any device)."""
    if kind == "tree":
        return TreeMatcher(problem)
    if kind == "blocks":
        return NearestMatcher(problem)
    raise ValueError(f"unknown nearest-neighbour search {kind!r}; use 'tree' or 'blocks'.")
