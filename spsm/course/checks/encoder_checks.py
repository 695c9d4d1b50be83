"""The encoder's module exercise (notebook 02): the student's ``EncoderScaffold`` subclass beside spsm's encoder.

The shipped chair where module's encoder (ten rounds, one highlight bit, Sec. 4.3 with supp. D's sizes) is loaded
into the student's class, and both run on the same batch of the toy chairs' partial graphs, some slots
highlighted as the where module highlights its chosen ones.  The probes follow the lesson's order: one message
per edge, their sum per node, the update, the gated terms and their sums, then the whole ``forward``; last the
gradient that training sends back through it: after each method's values, the gradient of a fixed linear function
of its outputs with respect to its inputs and every parameter, and last that of ``forward``'s outputs with respect
to every parameter of the encoder.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator

import numpy as np
import torch

from .gradients import loss_gradients, method_gradients, projection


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

    def grads(words, method, inputs):
        return lambda: method_gradients(f"a fixed linear function of {words}", method, inputs, m, seed)

    yield f"the messages (message) over the {kinds[0]}", lambda: m.message(0, h0, h0, edges[0])
    yield f"the messages (message) over the {kinds[1]}, after round 1", lambda: m.message(1, h1, h0, edges[1])
    for t, h in ((0, h0), (1, h1)):
        yield (
            f"message's gradients over the {kinds[t]}",
            grads(
                f"the messages over the {kinds[t]}",
                lambda h_, h0_, t=t: m.message(t, h_, h0_, edges[t]),
                [("the node states h", h), ("the initial states h0", h0)],
            ),
        )
    yield "the sum of the messages at each node (aggregate)", lambda: m.aggregate(sent, edges[0], batch.num_nodes)
    yield (
        "aggregate's gradients",
        grads("the sums at each node", lambda x: m.aggregate(x, edges[0], batch.num_nodes), [("the messages", sent)]),
    )
    yield "the node states after round 2 (update)", lambda: m.update(1, h1, arrived, h0)
    yield (
        "update's gradients",
        grads(
            "the node states after round 2 (update)",
            lambda h_, s_, h0_: m.update(1, h_, s_, h0_),
            [("the node states h", h1), ("the summed messages m", arrived), ("the initial states h0", h0)],
        ),
    )
    last = m.rounds // 2
    for k in (0, last):
        yield f"the gated terms of readout {k} (gated)", lambda k=k: m.gated(k, h1)
        yield (
            f"gated's gradients for readout {k}",
            grads(f"the gated terms of readout {k}", lambda h_, k=k: m.gated(k, h_), [("the node states h", h1)]),
        )
    with torch.no_grad():
        z = m.f_project[0](h0) * torch.sigmoid(m.f_gate[0](h0))
    yield "the graph readout of the gated terms (readout)", lambda: m.readout(z, batch.graph, batch.num_graphs)
    yield (
        "the readout over the highlighted slots only (readout with a mask)",
        lambda: m.readout(z, batch.graph, batch.num_graphs, subset),
    )
    for mask, words in ((None, "the graph readout"), (subset, "the readout over the highlighted slots")):
        yield (
            f"readout's gradients ({words})",
            grads(words, lambda z_, mask=mask: m.readout(z_, batch.graph, batch.num_graphs, mask), [("z", z)]),
        )
    names = ("node features h_u", "graph features h_G", "readout over the highlighted slots")
    for j, name in enumerate(names):
        yield f"forward's {name}", lambda j=j: m(batch, subset)[j]
    yield "forward's graph features without a subset", lambda: m(batch)[1]
    yield (
        "forward's gradients",
        lambda: loss_gradients(
            "a fixed linear function of forward's three outputs", m, lambda: projection(m(batch, subset), seed)
        ),
    )
