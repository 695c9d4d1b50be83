"""Edge sets as good as the true one: how much of Edge Acc no model can win.

Sec. 7 scores the how module by whether it recovers exactly the true edge set E_target, and says the
module numbers are lowered by "inherent multimodality of the data".  For the how module that can be
counted.  The module sees slot features (boxes in each part's own frame), the graph and the
highlighted slots V_target, never where the parts stand.  So two teacher-forcing steps of one shape
can look exactly alike and still want different answers: a lone leg meeting the seat is the same
input whichever of the four legs it is, and each wants its own corner.  A model gives one answer to
one input, so on such a step it is right 1 time in k at best, on average.

Not in the paper: this module finds those look-alike steps.  For a step (G', V_target, target part T)
of a shape, a *twin* is a map phi of G''s parts onto parts of the same shape, T excluded, that keeps
labels, keeps every slot's 12 features (within ``FEATURE_TOLERANCE``), keeps the contact edges inside
G' and adds none, and sends V_target onto exactly the slots of the image that touch T.  The twin's own
true edges, pulled back through phi, {(v, partner(phi(v)))}, are an edge set the module cannot tell
from E_target.
phi = identity gives E_target itself; a symmetric G' (two legs of one apron) can be its own twin.

``equivalent_edge_sets`` lists the distinct edge sets; ``symmetric_edge_scores`` gives, over steps,
Edge Acc as Sec. 7 defines it, Edge Acc counting an equivalent edge set as right, and the ceiling on
exact Edge Acc: the mean of 1/k over steps, k the number of distinct edge sets.  The twins of a step are
sampled as often as the step itself (the sampler is uniform over start parts and frontier parts), so no
model's expected exact Edge Acc exceeds the ceiling.  The search may miss a twin (it pairs each part's
slots one way), which only raises the ceiling: the bound stays a bound.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linear_sum_assignment

FEATURE_TOLERANCE = (0.01, 0.05)
"""Not in the paper: two slots look alike when their first 6 features (the slot box in the part's frame,
metres) differ by at most 0.01 each and their last 6 (the same box in the part's unit box) by at most
0.05.  Slot boxes are cut from sampled points, so the slots of two identical toy parts differ by a few
millimetres, which on a 4 cm leg is a few hundredths of its unit box.  On the toy test steps the
ceiling moves by at most 0.4 points between (0.01, 0.05) and (0.05, 0.2)."""


MAX_NODES = 20000
"""Not in the paper: the twin search stops after this many partial maps (never reached on toy data)."""


def _slot_map(graph, p: int, q: int):
    """A feature-preserving bijection of part p's slots onto part q's ({slot of p: slot of q}), or None."""
    if graph.part_labels[p] != graph.part_labels[q]:
        return None
    a, b = graph.slots_of(p), graph.slots_of(q)
    if len(a) != len(b):
        return None
    fa, fb = np.asarray(graph.features[a], float), np.asarray(graph.features[b], float)
    scale = np.repeat(np.asarray(FEATURE_TOLERANCE, float), 6)
    cost = (np.abs(fa[:, None, :] - fb[None, :, :]) / scale).max(-1)
    rows, cols = linear_sum_assignment(cost)
    if cost[rows, cols].max() > 1.0:
        return None
    return {int(a[r]): int(b[c]) for r, c in zip(rows, cols)}


def equivalent_edge_sets(step) -> list[frozenset]:
    """The distinct edge sets of the step's twins, E_target first: frozensets of (V_target slot,
    target-part slot) pairs, graph indices."""
    graph = step.graph
    truth = frozenset((int(a), int(b)) for a, b in step.target_edges)
    target = int(step.target_part)
    partner = graph.partners
    part_of = np.asarray(graph.slot_part, np.int64)
    parts = [int(p) for p in step.partial_parts]
    inside = set(parts)
    v_set = {int(v) for v in step.target_slots}
    maps = {
        p: {q: m for q in range(graph.num_parts) if q != target for m in [_slot_map(graph, p, q)] if m is not None}
        for p in parts
    }
    out = [truth]
    nodes = 0

    def consistent(slot_map: dict, phi: dict, slots: dict) -> bool:
        for s, s2 in slot_map.items():
            o = int(partner[s])
            touches_t = int(partner[s2]) >= 0 and part_of[partner[s2]] == target
            if (s in v_set) != touches_t:  # V_target onto exactly the slots touching T
                return False
            if o >= 0 and part_of[o] in inside and part_of[o] in phi:
                if int(partner[s2]) != slots[o]:  # contact edges inside G' kept
                    return False
        return True

    def same_boundary(image: set, slots: dict) -> bool:
        # a slot whose partner lies outside G' must map to one whose partner lies outside the image:
        # an extra contact edge inside the image would make its input another graph
        for s, s2 in slots.items():
            o, o2 = int(partner[s]), int(partner[s2])
            if (o >= 0 and part_of[o] in inside) != (o2 >= 0 and part_of[o2] in image):
                return False
        return True

    def walk(k: int, phi: dict, slots: dict):
        nonlocal nodes
        nodes += 1
        if nodes > MAX_NODES:
            return
        if k == len(parts):
            if not same_boundary(set(phi.values()), slots):
                return
            image = frozenset((v, int(partner[slots[v]])) for v, _ in truth)
            if image not in out:
                out.append(image)
            return
        p = parts[k]
        used = set(phi.values())
        for q, slot_map in maps[p].items():
            if q in used or not consistent(slot_map, phi, slots):
                continue
            phi[p] = q
            slots.update(slot_map)
            walk(k + 1, phi, slots)
            del phi[p]
            for s in slot_map:
                del slots[s]

    walk(0, {}, {})
    return out


def symmetric_edge_scores(steps, predicted, digits: int | None = 1) -> dict:
    """Over teacher-forcing steps and the how module's edge sets for them (iterables of (v, c) pairs,
    graph indices): exact Edge Acc (Sec. 7), Edge Acc counting an equivalent edge set as right, the
    ceiling on exact Edge Acc (mean 1/k), all 0-100 rounded to ``digits`` (None: full precision, for records),
    and how many steps had k > 1."""
    exact = sym = 0
    ceiling = 0.0
    ambiguous = 0
    for step, edges in zip(steps, predicted):
        got = frozenset((int(a), int(b)) for a, b in edges)
        sets = equivalent_edge_sets(step)
        exact += got == sets[0]
        sym += got in sets
        ceiling += 1.0 / len(sets)
        ambiguous += len(sets) > 1
    n = max(len(steps), 1)
    shown = (lambda v: v) if digits is None else (lambda v: round(v, digits))  # noqa: E731
    return {
        "steps": len(steps),
        "edge_acc": shown(100.0 * exact / n),
        "edge_acc_up_to_twins": shown(100.0 * sym / n),
        "exact_ceiling": shown(100.0 * ceiling / n),
        "ambiguous_steps": ambiguous,
    }
