"""The Sec. 4.3 encoder: invariant to slot order, batch = one at a time, every round trained."""

import numpy as np
import torch

from spsm.nn.batch import batch_graphs
from spsm.nn.encoder import SlotGraphEncoder


def permuted(graph, perm):
    """The same slot graph with its slots listed in another order."""
    import copy

    inv = np.argsort(perm)
    g = copy.copy(graph)
    g.features = graph.features[perm]
    g.slot_part = graph.slot_part[perm]
    g.slot_other = graph.slot_other[perm]
    g.contact_edges = inv[graph.contact_edges]
    g.part_edges = inv[graph.part_edges]
    return g


def test_graph_feature_ignores_slot_order_and_node_features_follow_it(toy_graphs):
    torch.manual_seed(0)
    enc = SlotGraphEncoder(rounds=4).eval()
    _, graphs = toy_graphs("chair", 2)
    g = graphs[0]
    perm = np.random.default_rng(0).permutation(g.num_slots)
    n1, f1, _ = enc(batch_graphs([g]))
    n2, f2, _ = enc(batch_graphs([permuted(g, perm)]))
    assert torch.allclose(f1, f2, atol=1e-5)
    assert torch.allclose(n1[perm], n2, atol=1e-5)


def test_a_batch_equals_each_graph_alone(toy_graphs):
    torch.manual_seed(1)
    enc = SlotGraphEncoder(rounds=10).eval()
    _, graphs = toy_graphs("table", 4)
    nodes, feats, _ = enc(batch_graphs(graphs))
    start = 0
    for k, g in enumerate(graphs):
        n1, f1, _ = enc(batch_graphs([g]))
        assert torch.allclose(feats[k], f1[0], atol=1e-5)
        assert torch.allclose(nodes[start : start + g.num_slots], n1, atol=1e-5)
        start += g.num_slots


def test_subset_readout_of_all_nodes_is_the_graph_feature(toy_graphs):
    enc = SlotGraphEncoder(rounds=4).eval()
    _, graphs = toy_graphs("lamp", 3)
    b = batch_graphs(graphs)
    _, g, sub = enc(b, subset=torch.ones(b.num_nodes, dtype=torch.bool))
    assert torch.allclose(g, sub)


def test_gradients_reach_every_rounds_weights(toy_graphs):
    enc = SlotGraphEncoder(rounds=10, highlight=1)
    _, graphs = toy_graphs("storage", 2)
    hl = [np.eye(1, g.num_slots, 0).T for g in graphs]
    nodes, g, _ = enc(batch_graphs(graphs, highlights=hl))
    (nodes.sum() + g.sum()).backward()
    for name, p in enc.named_parameters():
        assert p.grad is not None and p.grad.abs().sum() > 0, name


def test_contact_edges_matter_only_in_even_rounds(toy_graphs):
    """With two rounds the contact edges feed round 2 only: cutting them changes the result."""
    torch.manual_seed(2)
    enc = SlotGraphEncoder(rounds=2).eval()
    _, graphs = toy_graphs("chair", 1)
    with_c = enc(batch_graphs(graphs))[1]
    without = enc(batch_graphs(graphs, use_contacts=False))[1]
    assert not torch.allclose(with_c, without)
