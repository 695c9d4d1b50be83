"""How to attach? (Sec. 5): which slot of V_target joins which slot of the retrieved clique.

    p(e_ij | G', V_target, C_target) = f_edge(h_u_ij, h'_u_ji)

h from an encoder over G' (V_target highlighted), h' from an encoder over C_target.  In training,
V_target is augmented with random unattached slots of G' (Sec. 5), whose pairs are all negatives.
When V_target and C_target both have one slot the module is skipped: they must connect.
"""

from __future__ import annotations

import numpy as np
import torch
import torch.nn.functional as F
from scipy.optimize import linear_sum_assignment
from torch import nn

from .batch import batch_graphs
from .encoder import SlotGraphEncoder
from .mlp import mlp


def one_to_one(p: np.ndarray) -> list[tuple[int, int]]:
    """MAP edges (Sec. 5): the one-to-one assignment of rows (V_target) to columns (C_target's slots) that
    maximises the summed log probability (ours: the paper does not say how pairs are chosen)."""
    rows, cols = linear_sum_assignment(-np.log(np.clip(p, 1e-9, 1)))
    return [(int(r), int(c)) for r, c in zip(rows, cols)]


class HowModule(nn.Module):
    encoder_class = SlotGraphEncoder  # the slot-graph encoder (Sec. 4.3); a lesson swaps in a student's own

    def __init__(self, rounds: int = 10, clique_rounds: int = 4, node_dim: int = 64, graph_dim: int = 128):
        super().__init__()
        self.encoder = self.encoder_class(rounds, highlight=1, node_dim=node_dim, graph_dim=graph_dim)
        self.clique_encoder = self.encoder_class(clique_rounds, node_dim=node_dim, graph_dim=graph_dim)
        self.f_edge = mlp(2 * node_dim, 1)

    def _flat_logits(self, graphs, partial_slots, v_slots, cliques, decoys=None):
        """Every (V slot, clique slot) pair of every case in one f_edge pass: (logits, case of each, sizes).

        Pairs are listed case by case, row-major within a case (V slot, then clique slot).  ``decoys``: per
        case, slots highlighted beside V whose pairs are not scored (test-time decoys, ``how_decoys.py``)."""
        dev = self.f_edge[0].weight.device
        decoys = decoys or [()] * len(graphs)
        hl = [
            np.isin(p, np.union1d(v, d)).astype(np.float32)[:, None] for p, v, d in zip(partial_slots, v_slots, decoys)
        ]
        b = batch_graphs(graphs, highlights=hl, nodes=partial_slots).to(dev)
        h, _, _ = self.encoder(b)
        bc = batch_graphs(cliques, use_contacts=False).to(dev)
        hc, _, _ = self.clique_encoder(bc)
        off, offc = b.offsets().tolist(), bc.offsets().tolist()
        rows, cols, case, sizes = [], [], [], []
        for k, (p, v) in enumerate(zip(partial_slots, v_slots)):
            local = np.searchsorted(p, v) + off[k]
            q = np.arange(offc[k], offc[k + 1])
            rows.append(np.repeat(local, len(q)))
            cols.append(np.tile(q, len(local)))
            case.append(np.full(len(local) * len(q), k))
            sizes.append((len(local), len(q)))
        rows, cols = (torch.from_numpy(np.concatenate(a).astype(np.int64)).to(dev) for a in (rows, cols))
        logits = self.edge_logits(h[rows], hc[cols])
        return logits, torch.from_numpy(np.concatenate(case).astype(np.int64)).to(dev), sizes

    def edge_logits(self, h_target, h_clique):
        """f_edge (Sec. 5): one logit of p(e_ij) per row, from a G' slot's and a clique slot's node features."""
        return self.f_edge(torch.cat([h_target, h_clique], 1)).squeeze(1)

    def edge_loss(self, logits, labels, case, num_cases: int):
        """Binary cross-entropy of every pair against E_target (Sec. 5): the mean per case, then over cases.

        ``logits``, ``labels`` (P,) for the pairs of all cases, ``case`` (P,) the case of each pair."""
        per_pair = F.binary_cross_entropy_with_logits(logits, labels, reduction="none")
        count = torch.bincount(case, minlength=num_cases).to(logits.dtype)
        return (logits.new_zeros(num_cases).index_add(0, case, per_pair) / count).mean()

    def assign(self, p: np.ndarray) -> list[tuple[int, int]]:
        """MAP edges from the pair probabilities (``one_to_one``)."""
        return one_to_one(p)

    def pair_logits(self, graphs, partial_slots, v_slots, cliques, decoys=None):
        """Per case, a (|V|, |C|) logit matrix for the slots ``v_slots`` of G' and the clique's slots."""
        logits, _, sizes = self._flat_logits(graphs, partial_slots, v_slots, cliques, decoys)
        return [m.reshape(r, c) for m, (r, c) in zip(logits.split([r * c for r, c in sizes]), sizes)]

    def loss(self, steps, rng: np.random.Generator, extra: int = 2) -> torch.Tensor:
        """Binary cross-entropy of every (V slot, clique slot) pair, mean per case, then mean over cases.

        One batch, no padding: all pairs of all cases go through f_edge together (``_flat_logits``)."""
        graphs, partial, vs, cliques, labels = [], [], [], [], []
        for s in steps:
            free = np.setdiff1d(s.unattached(), s.target_slots)
            add = rng.choice(free, size=min(extra, len(free)), replace=False) if len(free) else free
            v = np.sort(np.concatenate([s.target_slots, add]).astype(np.int64))
            clique = s.clique_slots
            y = np.zeros((len(v), len(clique)), np.float32)
            for a, b in s.target_edges:
                y[np.searchsorted(v, a), np.searchsorted(clique, b)] = 1
            graphs.append(s.graph)
            partial.append(s.partial_slots)
            vs.append(v)
            cliques.append(s.graph.clique(s.target_part))
            labels.append(y.ravel())
        logits, case, _ = self._flat_logits(graphs, partial, vs, cliques)
        return self.edge_loss(logits, torch.from_numpy(np.concatenate(labels)).to(logits.device), case, len(steps))

    @torch.no_grad()
    def attach(self, graph, partial_slots, v_target, clique, decoys=()):
        """(pairs (v slot id, clique slot index), their probabilities, the full probability matrix).

        One-to-one assignment of V_target to clique slots maximising the summed log probability.
        ``decoys``: unattached slots highlighted beside V_target (not in the paper, ``how_decoys.py``).
        """
        v_target = np.sort(np.asarray(v_target, np.int64))
        if len(v_target) == 1 and clique.num_slots == 1:
            return [(int(v_target[0]), 0)], [1.0], np.ones((1, 1))
        p = torch.sigmoid(self.pair_logits([graph], [partial_slots], [v_target], [clique], [decoys])[0]).cpu().numpy()
        pairs = self.assign(p)
        return [(int(v_target[r]), c) for r, c in pairs], [float(p[r, c]) for r, c in pairs], p
