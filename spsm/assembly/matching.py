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

    def at(self, t: torch.Tensor, s: torch.Tensor, shapes=None, previous=None) -> torch.Tensor:
        """The same for parts posed by translations ``t`` and scales ``s`` (P, 3); with ``shapes`` (graph
        indices), only their points are searched and the others keep their row of ``previous``."""
        p = self.problem
        match = self(p.points * s[p.point_part] + t[p.point_part])
        if shapes is None:
            return match
        searched = torch.isin(p.point_shape, torch.as_tensor(shapes, device=match.device))
        return torch.where(searched, match, previous)


class TreeMatcher:
    """The same search with k-d trees (scipy), exact in float64, each slot's tree built once.

    Slot b's tree holds its points in its part's frame times the part's scale, ``s_b * q``; a point
    p of slot a queries it at ``T_a p - t_b``, which finds the nearest point of the posed slot
    ``T_b q`` (the distances are the same).  So translations never rebuild a tree, and a slot's
    tree is rebuilt only when its part's scale has changed (the schedule's scale phases).  A tree
    query costs O(log k) per point instead of the k_a * k_b of a dense block: on a CPU it is the
    faster search.
    """

    def __init__(self, problem: Problem):
        self.problem = problem
        self.local = problem.points.detach().cpu().numpy().astype(np.float64)
        self.part_of = problem.point_part.cpu().numpy()
        self.rows = [problem.slot_rows(s) for s in range(len(problem.slot_partner))]
        self.slot_part = self.part_of[problem.slot_start] if len(self.rows) else np.zeros(0, np.int64)
        self.slot_shape = problem.slot_shape.cpu().numpy()
        self.partner = [int(b) for b in problem.slot_partner]
        self.trees: list = [None] * len(self.rows)  # per slot: its tree at its part's current scale
        self.scales = None  # the part scales the trees were built at

    @torch.no_grad()
    def at(self, t: torch.Tensor, s: torch.Tensor, shapes=None, previous=None) -> torch.Tensor:
        """(N,) row of the nearest partner point of every slot point, for parts posed by (t, s); with
        ``shapes`` (graph indices), only their points are searched and the others keep ``previous``."""
        from scipy.spatial import cKDTree

        t = t.detach().cpu().numpy().astype(np.float64)
        s = s.detach().cpu().numpy().astype(np.float64)
        if self.scales is not None:  # drop the trees of parts whose scale changed
            for b in np.flatnonzero(np.isin(self.slot_part, np.flatnonzero((s != self.scales).any(1)))):
                self.trees[b] = None
        self.scales = s
        if shapes is None:
            slots = range(len(self.rows))
            match = np.empty(len(self.local), np.int64)
        else:
            slots = np.flatnonzero(np.isin(self.slot_shape, shapes))
            match = previous.cpu().numpy().copy()
        for a in slots:
            rows, b = self.rows[a], self.partner[a]
            pa, pb = self.slot_part[a], self.slot_part[b]
            if self.trees[b] is None:
                self.trees[b] = cKDTree(self.local[self.rows[b]] * s[pb])
            query = self.local[rows] * s[pa] + (t[pa] - t[pb])
            match[rows] = self.trees[b].query(query)[1] + self.rows[b].start
        return torch.as_tensor(match, device=self.problem.points.device)


def make_matcher(problem: Problem, kind: str = "tree"):
    """``"tree"`` (scipy k-d trees, the CPU default) or ``"blocks"`` (padded torch blocks, any device)."""
    if kind == "tree":
        return TreeMatcher(problem)
    if kind == "blocks":
        return NearestMatcher(problem)
    raise ValueError(f"unknown nearest-neighbour search {kind!r}; use 'tree' or 'blocks'.")
