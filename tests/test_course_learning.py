"""Module checks that see learning: right answers written other ways pass; answers that compute the right numbers
but cut a gradient fail, the message naming the tensor no gradient reaches and how to ask for a hint."""

import numpy as np
import pytest
import torch
import torch.nn.functional as F
from scipy.optimize import linear_sum_assignment

from spsm.course import check
from spsm.course.checks.answers import MyEncoder, MyHow, MyWhat, MyWhere
from spsm.course.checks.scaffolds import EncoderScaffold, HowScaffold, WhatScaffold, WhereScaffold


def verdict(capsys, exercise_id, answer):
    ok = check(exercise_id, answer)
    return ok, capsys.readouterr().out


# ------------------------------------------------------------------------------ right answers, written other ways
class WhereBySoftplus(WhereScaffold):
    def heads(self, node_feat, graph_feat, chosen_feat, node_graph):
        cont = self.f_continue(torch.hstack([graph_feat, chosen_feat])).squeeze(-1)
        nxt = self.f_next(torch.hstack([node_feat, chosen_feat.index_select(0, node_graph)])).squeeze(-1)
        return cont, nxt

    def factor_nll(self, cont, next_logits, target):
        if target is None:
            return F.softplus(cont)
        return F.softplus(-cont) + torch.logsumexp(next_logits, 0) - next_logits[target]


class WhereByProbabilities(WhereScaffold):
    def heads(self, node_feat, graph_feat, chosen_feat, node_graph):
        both = torch.cat((graph_feat, chosen_feat), dim=-1)
        return self.f_continue(both)[..., 0], self.f_next(torch.cat((node_feat, chosen_feat[node_graph]), -1))[..., 0]

    def factor_nll(self, cont, next_logits, target):
        p_continue = torch.sigmoid(cont)
        if target is None:
            return -torch.log1p(-p_continue)
        return -torch.log(p_continue) - F.log_softmax(next_logits, dim=-1)[target]


class WhatByPieces(WhatScaffold):
    def mixture_head(self, g, g_target):
        out = self.mdn(torch.cat([g, g_target], -1))
        logits, mu, log_sigma = out.split([self.k, self.k * self.d, self.k * self.d], dim=1)
        return (
            logits - torch.logsumexp(logits, 1, keepdim=True),
            mu.view(-1, self.k, self.d),
            (log_sigma.view(-1, self.k, self.d).clamp(min=-3.0, max=3.0)),
        )

    def nll(self, mixture, x):
        log_pi, mu, log_sigma = mixture
        normal = torch.distributions.Normal(mu, log_sigma.exp())
        return -torch.logsumexp(log_pi + normal.log_prob(x.unsqueeze(1)).sum(-1), dim=1)

    def negatives_loss(self, nll_pos, nll_neg, same, rng, use="all"):
        losses = F.relu(self.margin + nll_pos.unsqueeze(1) - nll_neg)
        weight = (~torch.from_numpy(np.asarray(same))).float()
        if use == "all":
            weight = weight * (losses > 0).float()
        return (losses * weight).sum() / weight.sum().clamp_min(1.0)


class WhatByLoops(MyWhat):
    def nll(self, mixture, x):
        log_pi, mu, log_sigma = mixture
        rows = []
        for b in range(len(x)):
            var = torch.exp(2 * log_sigma[b])
            log_normal = -0.5 * ((x[b] - mu[b]) ** 2 / var + torch.log(2 * np.pi * var)).sum(-1)
            rows.append(-torch.logsumexp(log_pi[b] + log_normal, 0))
        return torch.stack(rows)


class HowByIndexAdd(HowScaffold):
    def edge_logits(self, h_target, h_clique):
        return self.f_edge(torch.hstack([h_target, h_clique])).reshape(-1)

    def edge_loss(self, logits, labels, case, num_cases):
        per_pair = F.softplus(logits) - labels * logits  # the BCE with logits, written out
        total = torch.zeros(num_cases).index_add(0, case, per_pair)
        count = torch.zeros(num_cases).index_add(0, case, torch.ones_like(per_pair))
        return (total / count).mean()

    def assign(self, p):
        rows, cols = linear_sum_assignment(np.log(np.maximum(np.asarray(p), 1e-12)), maximize=True)
        return list(zip(rows.tolist(), cols.tolist()))


class HowByLoops(MyHow):
    def edge_loss(self, logits, labels, case, num_cases):
        means = []
        for c in range(num_cases):
            mine = case == c
            means.append(F.binary_cross_entropy(torch.sigmoid(logits[mine]), labels[mine]))
        return sum(means) / num_cases


class EncoderByScatter(EncoderScaffold):  # every method its own
    def message(self, t, h, h0, edges):
        receivers, senders = edges[0], edges[1]
        return self.f_msg[t](torch.cat([h.index_select(0, receivers), h[senders], h0[receivers], h0[senders]], -1))

    def aggregate(self, messages, edges, num_nodes):
        index = edges[0][:, None].expand(-1, messages.shape[1])
        return messages.new_zeros(num_nodes, messages.shape[1]).scatter_add(0, index, messages)

    def readout(self, z, graph, num_graphs, mask=None):
        keep = torch.ones_like(graph, dtype=z.dtype) if mask is None else mask.to(z.dtype)
        one_hot = F.one_hot(graph, num_graphs).to(z.dtype) * keep[:, None]
        return one_hot.T @ z

    def update(self, t, h, m, h0):
        return self.norm[t](self.f_update[t](torch.hstack([h, m, h0])))

    def gated(self, k, h):
        return self.f_project[k](h) * self.f_gate[k](h).sigmoid()

    def forward(self, batch, subset=None):
        batch = batch.to(self.f_init[0].weight.device)
        h0 = self.f_init(batch.x)
        states, h = [h0], h0
        for t in range(self.rounds):
            edges = (batch.part_edges, batch.contact_edges)[t % 2]
            summed = self.aggregate(self.message(t, h, h0, edges), edges, batch.num_nodes)
            h = self.update(t, h, summed, h0)
            if t % 2:
                states.append(h)
        terms = [self.gated(k, state) for k, state in enumerate(states)]

        def features(mask):
            return self.f_graph(torch.cat([self.readout(z, batch.graph, batch.num_graphs, mask) for z in terms], 1))

        sub = None if subset is None else features(subset.to(h0.device))
        return self.f_node(torch.cat(states, 1)), features(None), sub


class EncoderByGate(MyEncoder):
    def gated(self, k, h):
        return torch.mul(self.f_project[k](h), self.f_gate[k](h).sigmoid())

    def update(self, t, h, m, h0):
        return self.norm[t](self.f_update[t](torch.concat((h, m, h0), 1)))


RIGHT = [
    ("where-module", WhereBySoftplus),
    ("where-module", WhereByProbabilities),
    ("what-module", WhatByPieces),
    ("what-module", WhatByLoops),
    ("how-module", HowByIndexAdd),
    ("how-module", HowByLoops),
    ("encoder-module", MyEncoder),
    ("encoder-module", EncoderByScatter),
    ("encoder-module", EncoderByGate),
]


@pytest.mark.parametrize("exercise_id, right", RIGHT, ids=lambda x: getattr(x, "__name__", x))
def test_a_right_module_written_another_way_passes(capsys, exercise_id, right):
    ok, out = verdict(capsys, exercise_id, right)
    assert ok is True, out


# ------------------------------------------------------------------------------ right numbers, no learning
class ContinueDetached(MyWhere):  # the issue's: the where module then trains to test loss 60
    def factor_nll(self, cont, next_logits, target):
        return super().factor_nll(cont.detach() if target is not None else cont, next_logits, target)


class StopDetached(MyWhere):
    def factor_nll(self, cont, next_logits, target):
        return super().factor_nll(cont.detach() if target is None else cont, next_logits, target)


class NormaliserDetached(MyWhere):  # log_softmax's denominator taken out of autograd
    def factor_nll(self, cont, next_logits, target):
        if target is None:
            return F.softplus(cont)
        return F.softplus(-cont) + torch.logsumexp(next_logits.detach(), 0) - next_logits[target]


class ChosenDetachedInNext(MyWhere):
    def heads(self, node_feat, graph_feat, chosen_feat, node_graph):
        cont = self.f_continue(torch.cat([graph_feat, chosen_feat], dim=1))[:, 0]
        nxt = self.f_next(torch.cat([node_feat, chosen_feat[node_graph].detach()], dim=1))[:, 0]
        return cont, nxt


class LogSigmaDetached(MyWhat):
    def mixture_head(self, g, g_target):
        log_pi, mu, log_sigma = super().mixture_head(g, g_target)
        return log_pi, mu, log_sigma.detach()


class PositiveDetached(MyWhat):
    def negatives_loss(self, nll_pos, nll_neg, same, rng, use="all"):
        return super().negatives_loss(nll_pos.detach(), nll_neg, same, rng, use)


class EmbeddingDetached(MyWhat):
    def nll(self, mixture, x):
        return super().nll(mixture, x.detach())


class TargetDetached(MyHow):  # the issue's: h_target.detach()
    def edge_logits(self, h_target, h_clique):
        return super().edge_logits(h_target.detach(), h_clique)


class CliqueDetached(MyHow):
    def edge_logits(self, h_target, h_clique):
        return super().edge_logits(h_target, h_clique.detach())


class FirstCaseDetached(MyHow):
    def edge_loss(self, logits, labels, case, num_cases):
        per_pair = F.binary_cross_entropy_with_logits(logits, labels, reduction="none")
        per_case = [per_pair[case == c].mean() for c in range(num_cases)]
        per_case[0] = per_case[0].detach()
        return torch.stack(per_case).mean()


class InitialStateDetached(MyEncoder):
    def message(self, t, h, h0, edges):
        return super().message(t, h, h0.detach(), edges)


class GateDetached(MyEncoder):
    def gated(self, k, h):
        return self.f_project[k](h) * torch.sigmoid(self.f_gate[k](h)).detach()


class MessagesDetached(MyEncoder):
    def aggregate(self, messages, edges, num_nodes):
        return super().aggregate(messages.detach(), edges, num_nodes)


NO_LEARNING = {  # slip -> (exercise, words its message must hold)
    ContinueDetached: ("where-module", "no gradient reaches the continue logit cont from a pick factor"),
    StopDetached: ("where-module", "the stop factor -log(1 - p_continue) (factor_nll, case 1) carries no gradient"),
    NormaliserDetached: ("where-module", "sends a gradient to the candidates' next logits"),
    ChosenDetachedInNext: ("where-module", "encoder's readout over the highlighted slots"),
    LogSigmaDetached: ("what-module", "mixture (mixture_head) on the 12 test steps with respect to the parameter mdn."),
    PositiveDetached: ("what-module", "no gradient reaches the positive NLL terms l(X_target)"),
    EmbeddingDetached: ("what-module", "no gradient reaches the clique embedding x"),
    TargetDetached: ("how-module", "no gradient reaches encoder's node features h_u"),
    CliqueDetached: ("how-module", "no gradient reaches clique_encoder's node features h_u"),
    FirstCaseDetached: ("how-module", "the gradient of edge_loss on seeded pair logits"),
    InitialStateDetached: ("encoder-module", "no gradient reaches the initial states h0"),
    GateDetached: ("encoder-module", "gated"),
    MessagesDetached: ("encoder-module", "the sums at each node carries no gradient at all"),
}


@pytest.mark.parametrize("slip", list(NO_LEARNING), ids=lambda c: c.__name__)
def test_right_numbers_that_cannot_learn_fail_naming_the_tensor(capsys, slip):
    exercise_id, words = NO_LEARNING[slip]
    ok, out = verdict(capsys, exercise_id, slip)
    assert ok is False, out
    assert out.startswith(f"{exercise_id} — ") and words in out, out
    assert out.rstrip().endswith(f"spsm.course.hint({exercise_id!r}, 1) gives a hint."), out
