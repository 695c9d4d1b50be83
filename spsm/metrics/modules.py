"""Module metrics of Sec. 7 on teacher-forcing steps of held-out shapes (0-100).

- Attach Acc: given the first target slot, the where module selects exactly V_target.
- Avg Rank: the mean percentile rank of the true clique among all cliques of the bank, by the what
  module's likelihood (100 = always first).
- Edge Acc: the how module's one-to-one assignment is exactly E_target.
"""

from __future__ import annotations

import numpy as np
import torch

from ..nn.how_decoys import decoys


@torch.no_grad()
def attach_accuracy(where, steps) -> float:
    where.eval()
    hits = 0
    for s in steps:
        chosen, _, _ = where.select(s.graph, s.partial_slots, s.unattached(), first=s.target_slots[0])
        hits += set(chosen) == set(int(v) for v in s.target_slots)
    return 100.0 * hits / max(len(steps), 1)


@torch.no_grad()
def average_rank(what, steps, bank, chunk: int = 64) -> float:
    """Mean percentile rank: the share of bank cliques scored worse than the true one."""
    what.eval()
    names = {c.name: k for k, c in enumerate(bank)}
    x = torch.cat([what.embed(bank[i : i + 256]) for i in range(0, len(bank), 256)])
    ranks = []
    for i in range(0, len(steps), chunk):
        part = steps[i : i + chunk]
        mix = what.mixture(part)
        for b, s in enumerate(part):
            one = tuple(t[b : b + 1].expand(len(bank), *t.shape[1:]) for t in mix)
            nll = what.nll(one, x)
            true = nll[names[f"{s.graph.name}[{s.target_part}]"]]
            ranks.append(float((nll > true).float().mean()))
    return 100.0 * float(np.mean(ranks))


@torch.no_grad()
def predicted_edges(how, steps, decoy_count: int = 0) -> list[set]:
    """The how module's edge set for each step: {(V_target slot, clique slot)}, graph slot indices.

    ``decoy_count``: unattached slots highlighted beside V_target (not in the paper, ``nn/how_decoys.py``)."""
    how.eval()
    out = []
    for s in steps:
        clique = s.graph.clique(s.target_part)
        key = s.graph.features.tobytes() + np.asarray(s.partial_slots, np.int64).tobytes()
        extra = decoys(s.unattached(), s.target_slots, decoy_count, key)
        pairs, _, _ = how.attach(s.graph, s.partial_slots, s.target_slots, clique, extra)
        out.append({(v, int(s.clique_slots[c])) for v, c in pairs})
    return out


def edge_accuracy(how, steps, decoy_count: int = 0) -> float:
    hits = sum(
        got == {(int(a), int(b)) for a, b in s.target_edges}
        for s, got in zip(steps, predicted_edges(how, steps, decoy_count))
    )
    return 100.0 * hits / max(len(steps), 1)
