"""The answer key of the module exercises (notebooks 03-05), written as a student would write them.

These are the classes the notebooks' collapsed answers show, line for line; notebook 09 builds its shape from
them when the student brings no classes of their own.  They are written from the equations, not copied from
``spsm/nn/``: a loop where the package batches, ``torch.log_softmax`` where it uses ``logsumexp``.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from scipy.optimize import linear_sum_assignment

from .scaffolds import HowScaffold, WhatScaffold, WhereScaffold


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
