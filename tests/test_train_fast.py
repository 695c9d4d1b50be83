"""The cheaper training losses equal the ones they replace, and the class schedule's settings say what they are."""

import numpy as np
import pytest
import torch

from spsm.nn.encoder import SlotGraphEncoder
from spsm.nn.how import HowModule
from spsm.nn.where import WhereModule
from spsm.train.config import TrainConfig, class_schedule
from spsm.train.samples import TeacherForcingSamples
from spsm.train.workflow import module_configs


class FixedOrder:
    """An rng stand-in: V_target keeps its order and the one-prefix draw is prefix ``i``."""

    def __init__(self, i):
        self.i = i

    def permutation(self, x):
        return np.asarray(x)

    def integers(self, n):
        assert self.i < n
        return self.i


def steps_of(toy_graphs, category="chair", n=24):
    _, graphs = toy_graphs(category, 8)
    samples = TeacherForcingSamples(graphs, seed=0, length=n)
    return [samples[i] for i in range(n)]


def test_one_prefix_estimate_averages_to_the_full_where_loss(toy_graphs):
    # for a step with |V_target| = k the one-prefix loss takes k + 1 values with equal chance; their mean is
    # the full negative log likelihood (all k + 1 factors), whatever the weights
    torch.manual_seed(0)
    where = WhereModule(rounds=4)
    steps = [s for s in steps_of(toy_graphs) if len(s.target_slots) >= 2][:1]
    assert steps, "no toy step with two target slots"
    k = len(steps[0].target_slots)
    full = float(where.loss(steps, FixedOrder(0), "all").detach())
    ones = [float(where.loss(steps, FixedOrder(i), "one").detach()) for i in range(k + 1)]
    assert len(set(round(v, 4) for v in ones)) > 1  # the prefixes really differ
    assert np.mean(ones) == pytest.approx(full, rel=1e-5)


def test_one_prefix_loss_has_gradients_and_refuses_unknown_modes(toy_graphs):
    where = WhereModule(rounds=4)
    loss = where.loss(steps_of(toy_graphs), np.random.default_rng(0), "one")
    loss.backward()
    assert torch.isfinite(loss) and any(p.grad is not None and p.grad.abs().sum() > 0 for p in where.parameters())
    with pytest.raises(ValueError, match="prefixes"):
        where.loss(steps_of(toy_graphs), np.random.default_rng(0), "some")


def looped_how_loss(how, steps, rng, extra=2):
    """The how loss one case at a time: its own logit matrix and BCE per case, then the mean."""
    losses = []
    for s in steps:
        free = np.setdiff1d(s.unattached(), s.target_slots)
        add = rng.choice(free, size=min(extra, len(free)), replace=False) if len(free) else free
        v = np.sort(np.concatenate([s.target_slots, add]).astype(np.int64))
        y = np.zeros((len(v), len(s.clique_slots)), np.float32)
        for a, b in s.target_edges:
            y[np.searchsorted(v, a), np.searchsorted(s.clique_slots, b)] = 1
        (logits,) = how.pair_logits([s.graph], [s.partial_slots], [v], [s.graph.clique(s.target_part)])
        h = torch.sigmoid(logits)
        y = torch.from_numpy(y)
        losses.append(-(y * torch.log(h) + (1 - y) * torch.log(1 - h)).mean())
    return torch.stack(losses).mean()


def test_batched_how_loss_equals_the_per_case_loop(toy_graphs):
    torch.manual_seed(0)
    how = HowModule(rounds=4).eval()  # eval: no dropout anyway, and per-edge messages in both
    steps = steps_of(toy_graphs, "table")
    batched = how.loss(steps, np.random.default_rng(3))
    looped = looped_how_loss(how, steps, np.random.default_rng(3))
    assert float(batched.detach()) == pytest.approx(float(looped.detach()), rel=1e-4)


def test_per_node_messages_in_training_equal_per_edge_messages(toy_graphs):
    from spsm.nn.batch import batch_graphs

    torch.manual_seed(0)
    _, graphs = toy_graphs("chair", 8)
    enc = SlotGraphEncoder(rounds=4)
    b = batch_graphs(graphs)
    assert b.part_edges.shape[1] > b.num_nodes  # the per-node path is the one taken on part-edge rounds
    enc.train()
    nodes_train, graph_train, _ = enc(b)
    enc.eval()
    nodes_eval, graph_eval, _ = enc(b)
    assert torch.allclose(nodes_train, nodes_eval, atol=1e-5) and torch.allclose(graph_train, graph_eval, atol=1e-4)


def test_class_schedule_keeps_the_paper_numbers_and_labels_the_rest():
    table = class_schedule(seed=3)
    assert set(table) == {"where", "what", "how"}
    for tc in table.values():
        assert tc.batch_size == 32 and tc.negatives == 32 and tc.seed == 3  # supp. D
    assert table["where"].where_prefixes == "one"
    assert TrainConfig().where_prefixes == "all"  # the default stays the full likelihood
    assert "not in the paper" in (class_schedule.__doc__ or "").lower()
    assert module_configs(["how"], None, "class")["how"] == class_schedule(seed=0)["how"]
    default = module_configs(["where", "how"], None, None, seed=2)
    assert default["where"] == TrainConfig(seed=2)


def test_same_label_negatives_share_the_target_label_and_add_to_the_loss(toy_graphs):
    from spsm.nn.what import WhatModule

    torch.manual_seed(0)
    steps = steps_of(toy_graphs, "chair", 8)
    bank = [g.clique(i) for g in toy_graphs("chair", 8)[1] for i in range(g.num_parts)]
    what = WhatModule(rounds=4)
    targets = [s.graph.clique(s.target_part) for s in steps]
    drawn, names = what._same_label_negatives(targets, bank, np.random.default_rng(0), 5)
    assert len(drawn) == 5 * len(targets) and all(len(row) == 5 for row in names)
    for k, t in enumerate(targets):
        assert all(c.part_labels[0] == t.part_labels[0] for c in drawn[5 * k : 5 * k + 5])
    loss = what.loss(steps, bank, np.random.default_rng(0), 8, "all", True, 5)
    loss.backward()
    assert torch.isfinite(loss)


def test_negatives_from_graphs_take_every_clique_of_the_drawn_slot_graphs(toy_graphs):
    """Supp. D's "32 randomly selected slot graphs", read as the official code's loader reads it."""
    from spsm.nn.what import WhatModule

    torch.manual_seed(0)
    steps = steps_of(toy_graphs, "chair", 8)
    graphs = toy_graphs("chair", 8)[1]
    bank = [g.clique(i) for g in graphs for i in range(g.num_parts)]
    what = WhatModule(rounds=4)
    groups = what._graph_groups(bank)
    assert sorted(np.concatenate(groups).tolist()) == list(range(len(bank)))  # a partition of the bank
    assert [len(g) for g in groups] == [g.num_parts for g in graphs]
    seen = []
    embed = what.embed
    what.embed = lambda cliques: seen.append([c.name for c in cliques]) or embed(cliques)
    loss = what.loss(steps, bank, np.random.default_rng(0), 3, "all", negatives_from="graphs")
    loss.backward()
    assert torch.isfinite(loss)
    drawn = seen[0][len(steps) :]
    sources = {name.rsplit("[", 1)[0] for name in drawn}
    assert len(sources) == 3  # three slot graphs, every clique of each
    assert len(drawn) == sum(g.num_parts for g in graphs if g.name in sources)
    with pytest.raises(ValueError, match="negatives_from"):
        TrainConfig(negatives_from="shapes")
    # the paper's reading is the default; the class schedule keeps the cliques it was timed with
    assert TrainConfig().negatives_from == "graphs" and class_schedule()["what"].negatives_from == "cliques"


def test_on_validation_sees_each_validated_epoch_and_leaves_training_unchanged(toy_graphs):
    from spsm.train.loop import train_module

    _, graphs = toy_graphs("lamp", 8)
    tc = TrainConfig(epochs=3, steps_per_epoch=2, val_steps=4, val_from=1)
    seen = []
    watched, hist = train_module(
        "how", graphs, graphs, tc=tc, progress=False, on_validation=lambda e, m: seen.append((e, m.training))
    )
    plain, _ = train_module("how", graphs, graphs, tc=tc, progress=False)
    assert seen == [(1, False), (2, False)] == [(e, False) for e in hist.val_epochs]  # after scoring: eval mode
    assert all(torch.equal(v, plain.state_dict()[k]) for k, v in watched.state_dict().items())
