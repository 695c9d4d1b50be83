"""The answer key of the module and step exercises (notebooks 02-07), written as a student would write them.

These are the classes and functions the notebooks' collapsed answers show, line for line; notebook 09 builds its
method from them wherever the student brings none of their own.  They are written from the equations, not copied from
``spsm/nn/``: a loop where the package batches, ``torch.log_softmax`` where it uses ``logsumexp``.
"""

from __future__ import annotations

import numpy as np
import torch
import torch.nn.functional as F
from scipy.optimize import linear_sum_assignment

from ...assembly.objective import reference_matches, reference_objective, scale_prior
from ...assembly.schedule import phase, total_iterations
from ...generate import rules
from ...nn.how import one_to_one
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


def train_step(module, opt, compute_loss):
    loss = compute_loss()
    opt.zero_grad()
    loss.backward()
    torch.nn.utils.clip_grad_norm_(module.parameters(), max_norm=5.0)
    opt.step()
    return loss.item()


def generation_step(tools, graph, free):
    chosen = []
    while True:
        p_continue, logits = tools.where(graph, chosen)
        if not chosen and rules.where_rejects(p_continue):  # rule 1
            return rules.WHERE_STOP
        if chosen and p_continue < rules.WHERE_CONTINUE_MIN:
            break
        rest = [f for f in free if f not in chosen]
        chosen.append(rest[int(np.argmax(logits[rest]))])
        if len(chosen) == len(free):
            break
    v = sorted(chosen)
    nll = tools.what(graph, v)
    window = np.flatnonzero(rules.within_margin(nll, rules.NLL_MARGIN))
    for entry in window[np.argsort(nll[window], kind="stable")]:
        n = tools.num_slots(entry)
        if rules.too_few_slots(len(v), n):  # rule 2, first half
            continue
        p = np.ones((1, 1)) if len(v) == n == 1 else tools.how(graph, v, entry)
        pairs = one_to_one(p)
        if rules.candidate_rejection(len(v), n, [p[r, c] for r, c in pairs]) is None:
            return v, int(entry), [(v[r], c) for r, c in pairs]
    return rules.ALL_CANDIDATES_REJECTED  # rule 3


def attempt(tools, rng, step):
    graph = tools.new_graph()
    start = int(rng.integers(tools.bank_size))  # a random part of the bank to start from
    graph.add_part(start, tools.clique(start))
    while not graph.complete():
        found = step(tools, graph.graph(), [int(f) for f in graph.unattached()])
        if isinstance(found, str):  # the step ends the attempt (rule 1 or 3)
            return graph, found
        v_target, entry, edges = found
        new = graph.add_part(entry, tools.clique(entry))
        for target, clique_slot in edges:
            graph.connect(target, new[clique_slot])
        if graph.num_parts > tools.max_parts:  # rule 4
            return graph, rules.TOO_MANY_PARTS
    score = tools.outlier_score(graph.graph())
    if score is None:
        return graph, rules.UNSEEN_SIZE
    return graph, rules.OUTLIER if score < 0 else "complete"


def optimize(graph, t0, config):
    t = t0.clone().requires_grad_(True)
    s = torch.ones_like(t0, requires_grad=True)
    opt_t = torch.optim.Adam([t], lr=config.learning_rate)
    opt_s = torch.optim.Adam([s], lr=config.learning_rate)
    for it in range(total_iterations(config)):
        matches = reference_matches(graph, t, s)
        loss = reference_objective(graph, t, s, matches) + scale_prior(s, config.scale_prior_weight).sum()
        opt = opt_t if phase(it, config) == "translation" else opt_s
        opt.zero_grad()
        loss.backward()
        opt.step()
        with torch.no_grad():
            s.clamp_(min=config.min_scale)
    return t.detach(), s.detach()
