"""The encoder and the where / what / how modules with their equations left for the student (notebooks 02-05).

Each scaffold is the package's module with the same constructor and the same parameter names (so trained
weights load into it, and the same seed starts it from the same weights) and the same plumbing (batching,
encoders, negatives, MAP selection); the methods that hold the module's equations raise until the student's
subclass writes them:

    class MyWhere(WhereScaffold):
        def heads(self, node_feat, graph_feat, chosen_feat, node_graph): ...
        def factor_nll(self, cont, next_logits, target): ...

``spsm.course.check("where-module", MyWhere)`` then loads the shipped weights into it and compares its
outputs with the package's module; ``spsm.course.train_live("where", module_class=MyWhere)`` trains it.
"""

from __future__ import annotations

import numpy as np
import torch

from ...nn.encoder import SlotGraphEncoder
from ...nn.how import HowModule
from ...nn.what import WhatModule
from ...nn.where import WhereModule, prefix_rows


class StudentMethodMissing(NotImplementedError):
    """A scaffold method the student's class has not written yet."""


def _missing(cls_name: str, method: str, task: str):
    raise StudentMethodMissing(f"write {method} in your subclass of {cls_name}: {task}")


class EncoderScaffold(SlotGraphEncoder):
    """Notebook 02: write one round of message passing (``message``, ``aggregate``, ``update``), the gated readout
    (``gated``, ``readout``) and ``forward`` (the rounds over part and contact edges, then the readouts)."""

    def message(self, t, h, h0, edges):
        _missing(
            "EncoderScaffold",
            "message(t, h, h0, edges)",
            "one message per directed edge u <- v: self.f_msg[t] on [h[u], h[v], h0[u], h0[v]]",
        )

    def aggregate(self, messages, edges, num_nodes):
        _missing("EncoderScaffold", "aggregate(messages, edges, num_nodes)", "the sum of the messages at each node")

    def update(self, t, h, m, h0):
        _missing("EncoderScaffold", "update(t, h, m, h0)", "h^t from self.f_update[t] on [h, m, h0], then self.norm[t]")

    def gated(self, k, h):
        _missing("EncoderScaffold", "gated(k, h)", "f_project^k(h_u) * sigmoid(f_gate^k(h_u)) for every node")

    def readout(self, z, graph, num_graphs, mask=None):
        _missing("EncoderScaffold", "readout(z, graph, num_graphs, mask)", "the sum of z over the nodes of each graph")

    def forward(self, batch, subset=None):
        _missing(
            "EncoderScaffold",
            "forward(batch, subset)",
            "(node features, graph features, subset graph features or None) after self.rounds rounds",
        )


class WhereScaffold(WhereModule):
    """Notebook 03: write ``heads`` (f_continue, f_next) and ``factor_nll`` (one factor of the likelihood)."""

    def heads(self, node_feat, graph_feat, chosen_feat, node_graph):
        _missing(
            "WhereScaffold",
            "heads(node_feat, graph_feat, chosen_feat, node_graph)",
            "(continue logit per graph, next logit per slot) from self.f_continue and self.f_next",
        )

    def factor_nll(self, cont, next_logits, target):
        _missing(
            "WhereScaffold",
            "factor_nll(cont, next_logits, target)",
            "-log(1 - p_continue) for the stop (target None), else -log p_continue - log p_next[target]",
        )

    def loss(self, steps, rng: np.random.Generator, prefixes: str = "all") -> torch.Tensor:
        """-log p(V_target | G'), mean over steps, summed factor by factor through ``factor_nll``.

        The package's ``WhereModule.loss`` computes every factor of the batch at once; this one calls the
        student's ``factor_nll`` once per factor, on the same rows (``prefix_rows``) and the same logits."""
        graphs, nodes, chosen, cands, nexts, owner, weight = prefix_rows(steps, rng, prefixes)
        cont, nxt, off = self.score(graphs, nodes, chosen)
        per_step = [cont.new_zeros(()) for _ in steps]
        for q in range(len(graphs)):
            candidates = torch.tensor(cands[q], dtype=torch.long, device=nxt.device)
            next_logits = nxt.index_select(0, off[q] + candidates)
            target = cands[q].index(nexts[q]) if nexts[q] >= 0 else None
            per_step[owner[q]] = per_step[owner[q]] + weight[q] * self.factor_nll(cont[q], next_logits, target)
        return torch.stack(per_step).mean()


class WhatScaffold(WhatModule):
    """Notebook 04: write ``mixture_head`` (the MDN), ``nll`` (the bank NLL) and ``negatives_loss`` (triplets)."""

    def mixture_head(self, g, g_target):
        _missing(
            "WhatScaffold",
            "mixture_head(g, g_target)",
            "(log pi (B, K), mu (B, K, D), log sigma (B, K, D)) from self.mdn on [h_G', h_G'_target]",
        )

    def nll(self, mixture, x):
        _missing("WhatScaffold", "nll(mixture, x)", "l(X) = -log sum_k pi_k N(x | mu_k, sigma_k^2) for each row of x")

    def negatives_loss(self, nll_pos, nll_neg, same, rng, use="one"):
        _missing(
            "WhatScaffold",
            "negatives_loss(nll_pos, nll_neg, same, rng, use)",
            "the triplet loss max(m + l(X_target) - l(X_negative), 0) over the semi-hard negatives (same is a numpy "
            "bool array)",
        )


class HowScaffold(HowModule):
    """Notebook 05: write ``edge_logits`` (f_edge), ``edge_loss`` (its training loss) and ``assign`` (MAP)."""

    def edge_logits(self, h_target, h_clique):
        _missing("HowScaffold", "edge_logits(h_target, h_clique)", "one f_edge logit per row of the two features")

    def edge_loss(self, logits, labels, case, num_cases):
        _missing(
            "HowScaffold",
            "edge_loss(logits, labels, case, num_cases)",
            "binary cross-entropy of every pair, the mean per case, then the mean over cases",
        )

    def assign(self, p):
        _missing("HowScaffold", "assign(p)", "the one-to-one (row, column) pairs that maximise the sum of log p")


SCAFFOLDS = {"encoder": EncoderScaffold, "where": WhereScaffold, "what": WhatScaffold, "how": HowScaffold}
HOOKS = {
    "encoder": ("message", "aggregate", "update", "gated", "readout", "forward"),
    "where": ("heads", "factor_nll"),
    "what": ("mixture_head", "nll", "negatives_loss"),
    "how": ("edge_logits", "edge_loss", "assign"),
}
"""The methods a student writes, per module: the ones the scaffold leaves raising."""
