"""Where to attach? (Sec. 5): pick the slots V_target of G' that the next part attaches to.

Autoregressive over V_target, already chosen slots highlighted with a one-hot input bit:

    p(V_target | G') = prod_i p_cont^i * p_next^i[V_target,i]
    p_cont^i = p_continue(h_G' | V^i)  for i < |V_target|,  1 - p_continue  for the last factor
    p_next^i = softmax over unattached, unchosen slots of f_next(h_u | V^i)

Both conditionings on V^i are the highlight bit (Sec. 5) plus, ours where the paper writes only
"| V^i": the readout h_V^i over the chosen slots (Sec. 4.3's subset readout, zero when none is chosen)
is an input of f_continue (beside h_G') and of f_next (beside h_u).  Without it in f_next, the second
slot of a two-slot target had to be told apart from distant look-alikes through ten rounds of summed
messages; measured on toy chairs (2000 steps, 1 thread), validation Attach Acc rose from 80-87 to 91-95.
"""

from __future__ import annotations

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from .batch import batch_graphs
from .encoder import SlotGraphEncoder
from .mlp import mlp


def segment_logsumexp(values: torch.Tensor, segment: torch.Tensor, num_segments: int) -> torch.Tensor:
    """log sum exp of ``values`` within each segment (the softmax denominator of p_next)."""
    top = values.new_full((num_segments,), -torch.inf).scatter_reduce(0, segment, values.detach(), "amax")
    top = torch.where(torch.isfinite(top), top, torch.zeros_like(top))
    total = values.new_zeros(num_segments).index_add(0, segment, torch.exp(values - top[segment]))
    return torch.log(total.clamp_min(1e-30)) + top


def sequence_log_prob(p_continue, p_next) -> float:
    """log p(V_target | G') from its factors (Eq. where-to-attach, Sec. 5).

    ``p_continue[i]`` is p_continue before pick i and, last, after the final pick (so one more than
    ``p_next``); ``p_next[i]`` is p_next of pick i: sum_i log p_cont^i + log p_next^i, plus log(1 - p_cont).
    """
    p_continue, p_next = [float(p) for p in p_continue], [float(p) for p in p_next]
    if len(p_continue) != len(p_next) + 1:
        raise ValueError(
            f"p_continue needs one more factor than p_next (the stop), got {len(p_continue)} and {len(p_next)}."
        )
    picks = sum(np.log(c) + np.log(n) for c, n in zip(p_continue, p_next))
    return float(picks + np.log1p(-p_continue[-1]))


def prefix_rows(steps, rng: np.random.Generator, prefixes: str = "all"):
    """The factors of each step's likelihood as rows: (graphs, kept slots, chosen, candidates, next, owner, weight).

    V_target in a random order (``rng.permutation``, one draw per step, in step order); row i of a step has
    the first i slots of that order chosen, the unattached slots not yet chosen as candidates, and the next
    slot of the order (local index; -1 for the stop).  ``prefixes="one"`` keeps one row per step, drawn
    uniformly, weighted by |V_target| + 1 (``WhereModule.loss``)."""
    if prefixes not in ("all", "one"):
        raise ValueError(f"prefixes must be 'all' or 'one', got {prefixes!r}.")
    graphs, nodes, chosen, cands, nexts = [], [], [], [], []
    owner, weight = [], []
    for k, s in enumerate(steps):
        local = {int(v): i for i, v in enumerate(s.partial_slots)}
        order = [local[int(v)] for v in rng.permutation(s.target_slots)]
        free = [local[int(v)] for v in s.unattached()]
        picks = range(len(order) + 1) if prefixes == "all" else [int(rng.integers(len(order) + 1))]
        for i in picks:
            graphs.append(s.graph)
            nodes.append(s.partial_slots)
            chosen.append(order[:i])
            cands.append([f for f in free if f not in order[:i]])
            nexts.append(order[i] if i < len(order) else -1)
            owner.append(k)
            weight.append(1.0 if prefixes == "all" else float(len(order) + 1))
    return graphs, nodes, chosen, cands, nexts, owner, weight


class WhereModule(nn.Module):
    encoder_class = SlotGraphEncoder  # the slot-graph encoder (Sec. 4.3); a lesson swaps in a student's own

    def __init__(self, rounds: int = 10, node_dim: int = 64, graph_dim: int = 128):
        super().__init__()
        self.encoder = self.encoder_class(rounds, highlight=1, node_dim=node_dim, graph_dim=graph_dim)
        # p_continue(h_G' | V^i): the graph feature and the readout over the chosen slots V^i
        # (Sec. 4.3's subset readout; empty when nothing is chosen yet)
        self.f_continue = mlp(2 * graph_dim, 1)
        self.f_next = mlp(node_dim + graph_dim, 1)  # f_next(h_u | V^i): h_u beside h_V^i (see above)

    def score(self, graphs, nodes, chosen):
        """For each (graph, kept slots, chosen local indices): continue logit and per-slot next logits."""
        highlights = []
        for keep, ch in zip(nodes, chosen):
            h = np.zeros((len(keep), 1), np.float32)
            h[list(ch), 0] = 1
            highlights.append(h)
        b = batch_graphs(graphs, highlights=highlights, nodes=nodes).to(self.f_next[0].weight.device)
        chosen_mask = b.x[:, -1] > 0
        node_feat, graph_feat, chosen_feat = self.encoder(b, subset=chosen_mask)
        empty = torch.bincount(b.graph[chosen_mask], minlength=b.num_graphs) == 0
        chosen_feat = torch.where(empty[:, None], torch.zeros_like(chosen_feat), chosen_feat)
        cont, nxt = self.heads(node_feat, graph_feat, chosen_feat, b.graph)
        return cont, nxt, b.offsets()

    def heads(self, node_feat, graph_feat, chosen_feat, node_graph):
        """f_continue and f_next (Eq. where-to-attach, Sec. 5): (continue logit per graph, next logit per slot).

        ``node_feat`` (N, node_dim) for every slot of the batch, ``graph_feat`` and ``chosen_feat`` (G, graph_dim)
        per graph (h_G' and the readout over the chosen slots), ``node_graph`` (N,) the graph of each slot."""
        cont = self.f_continue(torch.cat([graph_feat, chosen_feat], 1)).squeeze(1)
        # index_select: the rows chosen_feat[node_graph], with less indexing overhead on a generation hot path
        nxt = self.f_next(torch.cat([node_feat, chosen_feat.index_select(0, node_graph)], 1)).squeeze(1)
        return cont, nxt

    def factor_nll(self, cont, next_logits, target):
        """-log of one factor of p(V_target | G') (Eq. where-to-attach, Sec. 5), from logits.

        ``target`` None: the stop, -log(1 - p_continue).  Else -log p_continue - log p_next[target], with
        p_next the softmax of ``next_logits`` over the candidate slots.  ``loss`` computes the same for
        every factor of a batch at once."""
        if target is None:
            return F.softplus(cont)
        return F.softplus(-cont) + torch.logsumexp(next_logits, 0) - next_logits[target]

    def loss(self, steps, rng: np.random.Generator, prefixes: str = "all") -> torch.Tensor:
        """Negative log of the factorised likelihood, V_target in a random order, mean over steps.

        The likelihood has one factor per prefix V^0, ..., V^|V_target| of the order, and each prefix is
        its own encoder pass (its chosen slots are highlighted).  ``prefixes="all"`` scores every prefix
        (the full negative log likelihood).  ``prefixes="one"`` (not in the paper) scores one prefix per
        step, drawn uniformly, times |V_target| + 1: an unbiased estimate of the same sum with one encoder
        pass per step instead of |V_target| + 1, so a step costs less (fewer FLOPs per step, the where
        step is compute-bound) at the price of a noisier gradient.
        """
        graphs, nodes, chosen, cands, nexts, owner, weight = prefix_rows(steps, rng, prefixes)
        cont, nxt, off = self.score(graphs, nodes, chosen)
        dev, off = cont.device, off.tolist()
        is_last = torch.tensor([n < 0 for n in nexts], device=dev)
        # -log(1 - p_continue) for the last factor, -log p_continue - log p_next otherwise
        terms = torch.where(is_last, F.softplus(cont), F.softplus(-cont))
        rows = [q for q in range(len(graphs)) if nexts[q] >= 0]
        q_of = torch.tensor([q for q in rows for _ in cands[q]], dtype=torch.long, device=dev)
        node_of = torch.tensor([off[q] + c for q in rows for c in cands[q]], dtype=torch.long, device=dev)
        target_node = torch.tensor([off[q] + nexts[q] for q in rows], dtype=torch.long, device=dev)
        picked = torch.tensor(rows, dtype=torch.long, device=dev)
        if len(picked):
            terms = terms.index_add(
                0, picked, segment_logsumexp(nxt[node_of], q_of, len(graphs))[picked] - nxt[target_node]
            )
        terms = terms * torch.tensor(weight, device=dev)
        per_step = torch.zeros(len(steps), device=dev).index_add_(0, torch.tensor(owner, device=dev), terms)
        return per_step.mean()

    @torch.no_grad()
    def select(self, graph, partial_slots, free_slots, first=None, max_slots: int | None = None):
        """MAP selection: (chosen slot ids, p_continue at each step, p_next of each chosen slot).

        ``first`` starts the selection (Attach Acc of Sec. 7 gives the module the first target slot).
        """
        local = {int(v): i for i, v in enumerate(partial_slots)}
        chosen = [] if first is None else [local[int(first)]]
        free = [local[int(v)] for v in free_slots]
        p_conts, p_nexts = [], []
        limit = max_slots or len(free)
        while True:
            cont, nxt, _ = self.score([graph], [partial_slots], [chosen])
            p_cont = float(torch.sigmoid(cont[0]))
            p_conts.append(p_cont)
            cand = [f for f in free if f not in chosen]
            if p_cont < 0.5 or not cand or len(chosen) >= limit:
                break
            probs = torch.softmax(nxt[torch.tensor(cand, device=nxt.device)], 0)
            k = int(probs.argmax())
            chosen.append(cand[k])
            p_nexts.append(float(probs[k]))
        return [int(partial_slots[c]) for c in chosen], p_conts, p_nexts
