"""Not in the paper: the how module's edges chosen together when a part joins G' at two or more slots.

Sec. 5's how module scores every (target slot, clique slot) pair on its own, f_edge(h_u, h'_u'), and
MAP takes the one-to-one assignment with the largest summed log probability.  When a new part joins
G' at one slot, nothing else constrains the answer.  When it joins at two or more, the edges close a
cycle through G', and they must agree with each other: two legs under one apron meet two corners of
the top that lie along the apron, not two diagonal ones; four legs held by a stretcher ring meet the
four corners of the seat in the ring's order.  Scored pair by pair, either front corner fits each leg
alike, and MAP picks a mix that no layout of the parts can satisfy (the assembly of Sec. 6 moves and
scales parts, never turns them, so it cannot repair the mix).

With ``GenerationOptions(consistent_edges=True)`` the loop asks, for every multi-slot join: which of
the one-to-one assignments whose every edge passes rule 2's threshold (supp. C) lays out best?  The
layout is Sec. 6's slot start (``assembly/starts.py``): translations that, in least squares, make every
pair of touching slots meet, here with each slot's box centre (its first 6 features) standing in for
its contact core, as generation graphs carry no slot points.  Its residual measures how far the
contacts cannot all hold.  The how module's MAP stays unless another assignment's residual is smaller
by more than ``RESIDUAL_MARGIN`` of the parts' size: the module decides, the geometry only vetoes a mix.
"""

from __future__ import annotations

import numpy as np

from ..assembly.starts import contact_translations

RESIDUAL_MARGIN = 0.05
"""Not in the paper: MAP is replaced only by a layout whose residual is smaller by more than this share of
the median part diagonal.  Touching slots' box centres lie within about tau (supp. A: a tenth of a part's
size or less) of each other; a wrong corner leaves a gap of a part's width."""

MAX_ASSIGNMENTS = 5000
"""Not in the paper: a join with more admissible assignments than this keeps MAP (never reached on toy data)."""


def admissible_assignments(p: np.ndarray, threshold: float, limit: int = MAX_ASSIGNMENTS):
    """Every one-to-one (row -> column) assignment of ``p`` whose every probability is >= ``threshold``,
    as tuples of columns per row; None when there are more than ``limit``."""
    allowed = [np.flatnonzero(row >= threshold) for row in np.asarray(p, float)]
    out, cols = [], []

    def walk(r):
        if len(out) > limit:
            return
        if r == len(allowed):
            out.append(tuple(cols))
            return
        for c in allowed[r]:
            if c not in cols:
                cols.append(int(c))
                walk(r + 1)
                cols.pop()

    walk(0)
    return None if len(out) > limit else out


def layout_residual(slot_part: np.ndarray, centres: np.ndarray, edges, num_parts: int) -> float:
    """RMS gap between touching slots after the least-squares translations of the slot start
    (``c_a + t_i = c_b + t_j`` for every contact (a, b) of parts i, j; ``assembly/starts.py``)."""
    if not edges:
        return 0.0
    gap = contact_translations(slot_part, centres, edges, num_parts)[1]
    return float(np.sqrt((gap**2).sum(1).mean()))


def consistent_assignment(graph, targets, clique, p: np.ndarray, pairs, threshold: float):
    """The (row, column) pairs to join ``targets`` (slots of ``graph``) to ``clique``'s slots: ``pairs``
    (the how module's choice) unless an admissible assignment lays out better by more than the margin."""
    targets = [int(v) for v in targets]
    if len(targets) < 2:
        return pairs  # one new edge closes no cycle: nothing to check
    options = admissible_assignments(p, threshold)
    if not options or len(options) == 1:
        return pairs
    n, s = graph.num_parts, graph.num_slots
    slot_part = np.concatenate([np.asarray(graph.slot_part, np.int64), np.full(clique.num_slots, n)])
    centres = np.concatenate([graph.slot_centres_local(), clique.slot_centres_local()])
    old = [(int(a), int(b)) for a, b in graph.contact_edges]

    def residual(cols):
        return layout_residual(slot_part, centres, old + [(v, s + c) for v, c in zip(targets, cols)], n + 1)

    chosen = tuple(c for _, c in sorted(pairs))
    scores = {cols: residual(cols) for cols in options}
    best = min(scores, key=lambda cols: (scores[cols], -_log_prob(p, cols)))
    diagonals = np.linalg.norm(np.concatenate([graph.part_extents, clique.part_extents]), axis=1)
    margin = RESIDUAL_MARGIN * float(np.median(diagonals))
    if chosen in scores and scores[best] >= scores[chosen] - margin:
        return pairs
    return [(r, int(c)) for r, c in enumerate(best)]


def _log_prob(p: np.ndarray, cols) -> float:
    return float(sum(np.log(max(float(p[r, c]), 1e-12)) for r, c in enumerate(cols)))
