"""Teacher-forcing samples and the where / what / how modules (Sec. 5, supp. B) on hand-checked cases."""

import math

import numpy as np
import torch

from spsm.nn.how import HowModule
from spsm.nn.what import WhatModule, mixture_nll, triplet_loss
from spsm.nn.where import WhereModule, segment_logsumexp
from spsm.train.samples import TeacherForcingSamples


def test_samples_really_attach_the_target_clique_at_v_target(toy_graphs):
    _, graphs = toy_graphs("chair", 6)
    samples = TeacherForcingSamples(graphs, seed=3, length=60)
    partner = {g.name: g.partners for g in graphs}
    for i in range(len(samples)):
        s = samples[i]
        g = s.graph
        assert 1 <= len(s.partial_parts) < g.num_parts and s.target_part not in s.partial_parts
        # G' is connected through its own contacts
        inside = [(a, b) for a, b in g.contacts if a in s.partial_parts and b in s.partial_parts]
        reach, stack = {int(s.partial_parts[0])}, [int(s.partial_parts[0])]
        while stack:
            v = stack.pop()
            for a, b in inside:
                for x, y in ((a, b), (b, a)):
                    if x == v and y not in reach:
                        reach.add(y)
                        stack.append(y)
        assert reach == set(map(int, s.partial_parts))
        # V_target: exactly the slots of G' whose partner is on the target part; E_target pairs them
        p = partner[g.name]
        want = {int(u) for u in s.partial_slots if g.slot_part[p[u]] == s.target_part}
        assert want == set(map(int, s.target_slots)) and len(want) >= 1
        for u, v in s.target_edges:
            assert p[u] == v and g.slot_part[v] == s.target_part
        assert set(map(int, s.target_slots)) <= set(map(int, s.unattached()))
    again = TeacherForcingSamples(graphs, seed=3, length=60)
    assert all(np.array_equal(samples[i].target_slots, again[i].target_slots) for i in range(20))


def test_mixture_nll_matches_a_hand_computation():
    x = torch.tensor([[1.0, -1.0]])
    log_pi = torch.log(torch.tensor([[0.25, 0.75]]))
    mu = torch.tensor([[[0.0, 0.0], [1.0, 1.0]]])
    log_sigma = torch.log(torch.tensor([[[1.0, 1.0], [2.0, 0.5]]]))
    n1 = math.exp(-0.5 * (1 + 1)) / (2 * math.pi)
    n2 = math.exp(-0.5 * ((0 / 2) ** 2 + (2 / 0.5) ** 2)) / (2 * math.pi * 2 * 0.5)
    assert torch.allclose(mixture_nll(x, log_pi, mu, log_sigma), torch.tensor([-math.log(0.25 * n1 + 0.75 * n2)]))


def test_triplet_loss_is_zero_once_the_margin_holds():
    assert float(triplet_loss(torch.tensor(1.0), torch.tensor(21.5), 20.0)) == 0.0
    assert float(triplet_loss(torch.tensor(1.0), torch.tensor(20.5), 20.0)) == 0.5


def test_segment_logsumexp_is_a_per_segment_softmax_denominator():
    v = torch.tensor([0.0, 1.0, 2.0, -1.0, 5.0])
    seg = torch.tensor([0, 0, 1, 1, 1])
    want = torch.stack([torch.logsumexp(v[:2], 0), torch.logsumexp(v[2:], 0)])
    assert torch.allclose(segment_logsumexp(v, seg, 2), want)


def test_modules_give_finite_losses_and_gradients(toy_graphs):
    torch.manual_seed(0)
    _, graphs = toy_graphs("table", 6)
    steps = [TeacherForcingSamples(graphs, seed=0, length=8)[i] for i in range(8)]
    rng = np.random.default_rng(0)
    bank = [g.clique(i) for g in graphs for i in range(g.num_parts)]
    for module, loss in (
        (WhereModule(rounds=4), lambda m: m.loss(steps, rng)),
        (WhatModule(rounds=4), lambda m: m.loss(steps, bank, rng, 8)),
        (HowModule(rounds=4), lambda m: m.loss(steps, rng)),
    ):
        value = loss(module)
        assert torch.isfinite(value)
        value.backward()
        assert any(p.grad is not None and p.grad.abs().sum() > 0 for p in module.parameters())
