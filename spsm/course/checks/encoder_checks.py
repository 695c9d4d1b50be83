"""The encoder's module exercise (notebook 02): the student's ``EncoderScaffold`` subclass beside spsm's encoder.

The shipped chair where module's encoder (ten rounds, one highlight bit, Sec. 4.3 with supp. D's sizes) is loaded
into the student's class, and both run on the same batch of the toy chairs' partial graphs, some slots
highlighted as the where module highlights its chosen ones.  The probes follow the lesson's order: one message
per edge, their sum per node, the update, the gated terms and their sums, then the whole ``forward``; last the
gradient that training sends back through it.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator

import numpy as np
import torch

from .values import gradient


def encoder_batch(steps, seed: int):
    """The partial graphs of ``steps`` as one batch, each with a seeded subset of its slots highlighted, and
    that subset as a boolean mask (the where module's chosen slots, ``WhereModule.score``)."""
    from ...nn.batch import batch_graphs

    rng = np.random.default_rng(seed)
    highlights = []
    for s in steps:
        h = np.zeros((len(s.partial_slots), 1), np.float32)
        h[rng.random(len(s.partial_slots)) < 0.3, 0] = 1
        highlights.append(h)
    batch = batch_graphs([s.graph for s in steps], highlights=highlights, nodes=[s.partial_slots for s in steps])
    return batch, batch.x[:, -1] > 0


def projection_loss(outputs, seed: int) -> torch.Tensor:
    """A fixed random linear function of the encoder's three outputs: its gradient is the one any loss of the
    where, what or how module sends back through the encoder, up to the weights of that loss."""
    g = torch.Generator().manual_seed(seed)
    total = 0.0
    for out in outputs:
        weights = torch.randn(out.shape, generator=g, dtype=out.dtype)
        total = total + (out * weights).sum()
    return total


def encoder_probes(m, steps, bank, seed) -> Iterator[tuple[str, Callable]]:
    """(what is compared, a thunk computing it with module ``m``), in the order a student writes the methods.

    The inputs of each method are computed with spsm's own arithmetic from the shared weights (``f_init`` and
    earlier rounds), so a method is judged on its own, not on the one before it."""
    batch, subset = encoder_batch(steps, seed)
    with torch.no_grad():  # the states of rounds 0 and 1 by spsm's arithmetic: h differs from h0 from round 1 on
        h0 = m.f_init(batch.x)
        edges = {0: batch.part_edges, 1: batch.contact_edges}

        def messages(t, h):
            u, v = edges[t]
            return m.f_msg[t](torch.cat([h[u], h[v], h0[u], h0[v]], 1))

        def summed(t, h):
            return torch.zeros_like(h0).index_add(0, edges[t][0], messages(t, h))

        h1 = m.norm[0](m.f_update[0](torch.cat([h0, summed(0, h0), h0], 1)))
        # the aggregate on part edges: a slot has one contact but several part edges, so a mean is not a sum there
        sent, arrived = messages(0, h1), summed(1, h1)
    kinds = {0: "part edges (round 1)", 1: "contact edges (round 2)"}
    yield f"the messages (message) over the {kinds[0]}", lambda: m.message(0, h0, h0, edges[0])
    yield f"the messages (message) over the {kinds[1]}, after round 1", lambda: m.message(1, h1, h0, edges[1])
    yield "the sum of the messages at each node (aggregate)", lambda: m.aggregate(sent, edges[0], batch.num_nodes)
    yield "the node states after round 2 (update)", lambda: m.update(1, h1, arrived, h0)
    last = m.rounds // 2
    for k in (0, last):
        yield f"the gated terms of readout {k} (gated)", lambda k=k: m.gated(k, h1)
    with torch.no_grad():
        z = m.f_project[0](h0) * torch.sigmoid(m.f_gate[0](h0))
    yield "the graph readout of the gated terms (readout)", lambda: m.readout(z, batch.graph, batch.num_graphs)
    yield (
        "the readout over the highlighted slots only (readout with a mask)",
        lambda: m.readout(z, batch.graph, batch.num_graphs, subset),
    )
    names = ("node features h_u", "graph features h_G", "readout over the highlighted slots")
    for j, name in enumerate(names):
        yield f"forward's {name}", lambda j=j: m(batch, subset)[j]
    yield "forward's graph features without a subset", lambda: m(batch)[1]
    for parameter in ("f_msg.0.0.weight", "f_update.9.0.weight", "f_gate.0.0.weight", "f_init.0.weight"):
        yield (
            f"the gradient of a fixed linear function of forward's outputs for {parameter}",
            lambda p=parameter: gradient(projection_loss(m(batch, subset), seed), m, p),
        )
