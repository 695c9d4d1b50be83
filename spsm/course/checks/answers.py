"""The answer key of the module exercises (notebooks 02-05), written as a student would write them.

These are the classes the notebooks' collapsed answers show, line for line; notebook 09 builds its shape from
them when the student brings no classes of their own.  They are written from the equations, not copied from
``spsm/nn/``: a loop where the package batches, ``torch.log_softmax`` where it uses ``logsumexp``.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from scipy.optimize import linear_sum_assignment

from .scaffolds import EncoderScaffold, HowScaffold, WhatScaffold, WhereScaffold


class MyEncoder(EncoderScaffold):
    def message(self, t, h, h0, edges):
        u, v = edges  # the message on u <- v reads both ends and their initial states
        return self.f_msg[t](torch.cat([h[u], h[v], h0[u], h0[v]], dim=1))

    def aggregate(self, messages, edges, num_nodes):
        total = torch.zeros(num_nodes, messages.shape[1], dtype=messages.dtype, device=messages.device)
        return total.index_add(0, edges[0], messages)

    def update(self, t, h, m, h0):
        return self.norm[t](self.f_update[t](torch.cat([h, m, h0], dim=1)))

    def gated(self, k, h):
        return self.f_project[k](h) * torch.sigmoid(self.f_gate[k](h))

    def readout(self, z, graph, num_graphs, mask=None):
        if mask is not None:
            z = z * mask[:, None].to(z.dtype)
        return torch.zeros(num_graphs, z.shape[1], dtype=z.dtype, device=z.device).index_add(0, graph, z)

    def forward(self, batch, subset=None):
        batch = batch.to(self.f_init[0].weight.device)
        h0 = self.f_init(batch.x)
        h, kept = h0, [h0]
        for t in range(self.rounds):  # rounds 1, 3, ... over part edges, 2, 4, ... over contact edges
            edges = batch.part_edges if t % 2 == 0 else batch.contact_edges
            h = self.update(t, h, self.aggregate(self.message(t, h, h0, edges), edges, batch.num_nodes), h0)
            if t % 2 == 1:
                kept.append(h)
        nodes = self.f_node(torch.cat(kept, dim=1))
        terms = [self.gated(k, hk) for k, hk in enumerate(kept)]
        g = self.f_graph(torch.cat([self.readout(z, batch.graph, batch.num_graphs) for z in terms], dim=1))
        if subset is None:
            return nodes, g, None
        subset = subset.to(nodes.device)
        sub = [self.readout(z, batch.graph, batch.num_graphs, subset) for z in terms]
        return nodes, g, self.f_graph(torch.cat(sub, dim=1))


class MyWhere(WhereScaffold):
    def heads(self, node_feat, graph_feat, chosen_feat, node_graph):
        cont = self.f_continue(torch.cat([graph_feat, chosen_feat], dim=1))[:, 0]
        nxt = self.f_next(torch.cat([node_feat, chosen_feat[node_graph]], dim=1))[:, 0]
        return cont, nxt

    def factor_nll(self, cont, next_logits, target):
        if target is None:  # the stop: -log(1 - p_continue)
            return -F.logsigmoid(-cont)
        return -F.logsigmoid(cont) - torch.log_softmax(next_logits, dim=0)[target]


class MyWhat(WhatScaffold):
    def mixture_head(self, g, g_target):
        out = self.mdn(torch.cat([g, g_target], dim=1))
        k, d = self.k, self.d
        log_pi = torch.log_softmax(out[:, :k], dim=1)
        mu = out[:, k : k + k * d].reshape(-1, k, d)
        log_sigma = out[:, k + k * d :].reshape(-1, k, d).clamp(-3.0, 3.0)
        return log_pi, mu, log_sigma

    def nll(self, mixture, x):
        log_pi, mu, log_sigma = mixture
        z = (x[:, None, :] - mu) / torch.exp(log_sigma)
        log_normal = (-0.5 * z**2 - log_sigma - 0.5 * torch.log(torch.tensor(2 * torch.pi))).sum(-1)
        return -torch.logsumexp(log_pi + log_normal, dim=1)

    def negatives_loss(self, nll_pos, nll_neg, same, rng, use="all"):
        losses = torch.clamp(self.margin + nll_pos[:, None] - nll_neg, min=0.0)
        keep = ~torch.as_tensor(same)
        if use == "all":  # the semi-hard ones: a loss above zero
            keep = keep & (losses.detach() > 0)
        return losses[keep].mean() if keep.any() else losses.sum() * 0.0


class MyHow(HowScaffold):
    def edge_logits(self, h_target, h_clique):
        return self.f_edge(torch.cat([h_target, h_clique], dim=1))[:, 0]

    def edge_loss(self, logits, labels, case, num_cases):
        per_pair = F.binary_cross_entropy_with_logits(logits, labels, reduction="none")
        per_case = [per_pair[case == c].mean() for c in range(num_cases)]
        return torch.stack(per_case).mean()

    def assign(self, p):
        rows, cols = linear_sum_assignment(-torch.log(torch.as_tensor(p).clamp_min(1e-9)).numpy())
        return [(int(r), int(c)) for r, c in zip(rows, cols)]
