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
    with torch.no_grad():
        h0 = m.f_init(batch.x)
        edges = {0: batch.part_edges, 1: batch.contact_edges}
        ref = {}
        for t in (0, 1):
            msg = torch.cat([h0[edges[t][0]], h0[edges[t][1]], h0[edges[t][0]], h0[edges[t][1]]], 1)
            ref[t] = m.f_msg[t](msg)
        summed = torch.zeros_like(h0).index_add(0, edges[1][0], ref[1])
    kinds = {0: "part edges (round 1)", 1: "contact edges (round 2)"}
    for t in (0, 1):
        yield f"the messages (message) over the {kinds[t]}", lambda t=t: m.message(t, h0, h0, edges[t])
    yield "the sum of the messages at each node (aggregate)", lambda: m.aggregate(ref[1], edges[1], batch.num_nodes)
    yield "the node states after round 2 (update)", lambda: m.update(1, h0, summed, h0)
    last = m.rounds // 2
    for k in (0, last):
        yield f"the gated terms of readout {k} (gated)", lambda k=k: m.gated(k, h0)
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
