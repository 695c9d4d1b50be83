"""The where module step by step (Sec. 5, Eq. where-to-attach), for notebook 03.

``where_rollout`` keeps the full p_next distribution at every step of MAP selection, ``where_factors``
the factors of p(V_target | G'), ``attach_hits`` the per-step outcome behind Attach Acc (Sec. 7).
"""

from __future__ import annotations

from dataclasses import dataclass

import torch


@dataclass
class WhereStep:
    """One step of the where module's autoregression."""

    chosen: list  # slot ids (of the graph) chosen before this step, V^i_target
    p_continue: float  # p_continue(h_G' | V^i_target)
    p_next: dict  # slot id -> p_next over the unattached, unchosen slots
    pick: int | None  # the slot chosen next (argmax p_next), None when the module stops


@torch.no_grad()
def where_distribution(where, graph, partial_slots, free_slots, chosen) -> tuple[float, dict]:
    """(p_continue, {slot id: p_next}) for one state V^i = ``chosen`` (slot ids of the graph)."""
    local = {int(v): i for i, v in enumerate(partial_slots)}
    ch = [local[int(v)] for v in chosen]
    cont, nxt, _ = where.score([graph], [partial_slots], [ch])
    cand = [int(v) for v in free_slots if int(v) not in set(int(c) for c in chosen)]
    probs = torch.softmax(nxt[torch.tensor([local[v] for v in cand], dtype=torch.long)], 0) if cand else []
    return float(torch.sigmoid(cont[0])), {v: float(p) for v, p in zip(cand, probs)}


@torch.no_grad()
def where_rollout(where, graph, partial_slots, free_slots, first=None, max_slots=None) -> list[WhereStep]:
    """MAP selection as ``WhereModule.select`` does it, keeping every step's whole p_next.

    Stops when p_continue < 0.5, no candidate is left, or ``max_slots`` are chosen; the chosen
    slots are the ``pick`` of each step (plus ``first``), the same as ``select`` returns.
    """
    chosen = [] if first is None else [int(first)]
    limit = max_slots or len(free_slots)
    out = []
    while True:
        p_cont, p_next = where_distribution(where, graph, partial_slots, free_slots, chosen)
        stop = p_cont < 0.5 or not p_next or len(chosen) >= limit
        pick = None if stop else max(p_next, key=p_next.get)
        out.append(WhereStep(list(chosen), p_cont, p_next, pick))
        if stop:
            return out
        chosen.append(pick)


@torch.no_grad()
def where_factors(where, step, order=None) -> list[tuple[str, float]]:
    """The factors of p(V_target | G') (Sec. 5) for one teacher-forcing step, V_target in ``order``.

    [("p_cont^1", ..), ("p_next^1[u]", ..), ..., ("1 - p_cont^k", ..)]; their product is the
    likelihood whose negative log ``WhereModule.loss`` averages.
    """
    order = [int(v) for v in (step.target_slots if order is None else order)]
    out = []
    for i in range(len(order) + 1):
        p_cont, p_next = where_distribution(where, step.graph, step.partial_slots, step.unattached(), order[:i])
        if i < len(order):
            out += [(f"p_cont^{i + 1}", p_cont), (f"p_next^{i + 1}[slot {order[i]}]", p_next[order[i]])]
        else:
            out.append((f"1 - p_cont^{i + 1}", 1.0 - p_cont))
    return out


@torch.no_grad()
def attach_hits(where, steps) -> list[bool]:
    """Per step, whether the where module selects exactly V_target given its first slot (Sec. 7 Attach Acc)."""
    out = []
    for s in steps:
        chosen = where_rollout(where, s.graph, s.partial_slots, s.unattached(), first=s.target_slots[0])[-1].chosen
        out.append(set(chosen) == set(int(v) for v in s.target_slots))
    return out
