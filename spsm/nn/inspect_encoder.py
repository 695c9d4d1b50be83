"""One encoder pass in the open (Sec. 4.3), for notebook 02 and its tests.

- ``trace_encoder``: every tensor of one pass: h^0, each round's edges, messages, summed messages
  and h^t, the node features, the readouts h_G^t and the graph feature;
- ``receptive_field`` / ``reachable``: which slots have heard of a given slot after each round,
  measured on the network and predicted from the alternating edge sets;
- ``permute_slots``: the same graph with its slots in another order (the encoder does not care).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import torch

from ..errors import SpsmError
from .batch import GraphBatch, batch_graphs


@dataclass
class EncoderTrace:
    """All tensors of one pass of a ``SlotGraphEncoder`` over a batch (no gradients)."""

    x: torch.Tensor  # (S, 12 + highlight) inputs
    h: list  # h^0 ... h^T, each (S, node_dim)
    kinds: list  # kinds[t-1] = "part" or "contact": the edge set of round t
    edges: list  # edges[t-1]: (2, E_t) directed edges (receiver, sender) of round t
    messages: list  # messages[t-1]: (E_t, node_dim), one per directed edge
    summed: list  # summed[t-1]: (S, node_dim) messages summed at each receiver
    nodes: torch.Tensor  # (S, node_dim) h_u = f_node(h^0, h^2, ..., h^T)
    readouts: list  # h_G^t for t = 0, 2, ..., T, each (B, graph_dim)
    graph: torch.Tensor  # (B, graph_dim) h_G = f_graph(h_G^0, h_G^2, ..., h_G^T)
    subset: torch.Tensor | None = None  # (B, graph_dim) the same readout over a subset of slots

    @property
    def rounds(self) -> int:
        return len(self.kinds)

    def shapes(self) -> list[tuple[str, tuple]]:
        """(name, shape) of every tensor in the order the encoder makes them."""
        out = [("x", tuple(self.x.shape)), ("h^0 = f_init(x)", tuple(self.h[0].shape))]
        for t in range(1, self.rounds + 1):
            out += [
                (f"round {t} ({self.kinds[t - 1]} edges) messages", tuple(self.messages[t - 1].shape)),
                (f"round {t} summed messages", tuple(self.summed[t - 1].shape)),
                (f"h^{t}", tuple(self.h[t].shape)),
            ]
        kept = ", ".join(f"h^{t}" for t in range(0, self.rounds + 1, 2))
        out.append((f"h_u = f_node({kept})", tuple(self.nodes.shape)))
        for k, r in enumerate(self.readouts):
            out.append((f"h_G^{2 * k} readout", tuple(r.shape)))
        out.append(("h_G = f_graph(readouts)", tuple(self.graph.shape)))
        return out


def _as_batch(graphs, highlights=None, nodes=None, use_contacts=True) -> GraphBatch:
    if isinstance(graphs, GraphBatch):
        return graphs
    if hasattr(graphs, "slot_part"):
        graphs = [graphs]
        highlights = None if highlights is None else [highlights]
        nodes = None if nodes is None else [nodes]
    return batch_graphs(graphs, highlights=highlights, nodes=nodes, use_contacts=use_contacts)


@torch.no_grad()
def trace_encoder(encoder, graphs, highlights=None, subset=None, use_contacts=True) -> EncoderTrace:
    """Run ``encoder`` step by step (its own ``message`` / ``aggregate`` / ``update`` / ``gated`` / ``readout``).

    ``graphs``: a SlotGraph, a list of them, or a GraphBatch; ``highlights`` as ``batch_graphs`` takes
    them (for one graph: an (S, H) array).  ``subset`` (S,) bool: also read out over those slots.
    The node and graph features equal ``encoder(batch)`` (tests check).
    """
    b = _as_batch(graphs, highlights, use_contacts=use_contacts)
    h0 = encoder.f_init(b.x)
    h, kinds, edges, messages, summed, kept = [h0], [], [], [], [], [h0]
    for t in range(encoder.rounds):
        kind = "part" if t % 2 == 0 else "contact"  # round t + 1: odd rounds use part edges
        e = b.part_edges if kind == "part" else b.contact_edges
        msg = encoder.message(t, h[-1], h0, e)
        m = encoder.aggregate(msg, e, b.num_nodes)
        h.append(encoder.update(t, h[-1], m, h0))
        kinds.append(kind)
        edges.append(e)
        messages.append(msg)
        summed.append(m)
        if t % 2 == 1:
            kept.append(h[-1])
    nodes = encoder.f_node(torch.cat(kept, 1))
    terms = [encoder.gated(k, hk) for k, hk in enumerate(kept)]
    readouts = [encoder.readout(z, b.graph, b.num_graphs) for z in terms]
    graph = encoder.f_graph(torch.cat(readouts, 1))
    sub = None
    if subset is not None:
        mask = torch.as_tensor(np.asarray(subset, bool))
        sub = encoder.f_graph(torch.cat([encoder.readout(z, b.graph, b.num_graphs, mask) for z in terms], 1))
    return EncoderTrace(b.x, h, kinds, edges, messages, summed, nodes, readouts, graph, sub)


def permute_slots(graph, perm):
    """The same slot graph with its slots listed in the order ``perm`` (new slot k = old slot perm[k])."""
    perm = np.asarray(perm, np.int64)
    if sorted(perm.tolist()) != list(range(graph.num_slots)):
        raise SpsmError(
            f"a slot order of {graph.name or 'this graph'} must list each of its {graph.num_slots} slots once."
        )
    inv = np.argsort(perm)
    return dataclasses.replace(
        graph,
        features=graph.features[perm],
        slot_part=graph.slot_part[perm],
        slot_other=graph.slot_other[perm],
        slot_points=[graph.slot_points[k] for k in perm] if graph.slot_points else [],
        slot_dists=[graph.slot_dists[k] for k in perm] if graph.slot_dists else [],
        contact_edges=inv[np.asarray(graph.contact_edges, np.int64)],
        part_edges=np.sort(inv[np.asarray(graph.part_edges, np.int64)], axis=1).reshape(-1, 2),
    )


def reachable(graph, slot: int, rounds: int) -> np.ndarray:
    """(rounds + 1, S) bool: which slots can have heard of ``slot`` after each round.

    Round t passes information along part edges when t is odd and contact edges when t is even
    (Sec. 4.3), so it spreads one edge of that kind per round.  Row 0 is ``slot`` alone.
    """
    s = graph.num_slots
    known = np.zeros((rounds + 1, s), bool)
    known[0, slot] = True
    pe = np.asarray(graph.part_edges, np.int64).reshape(-1, 2)
    ce = np.asarray(graph.contact_edges, np.int64).reshape(-1, 2)
    for t in range(1, rounds + 1):
        e = pe if t % 2 == 1 else ce
        now = known[t - 1].copy()
        if len(e):
            np.logical_or.at(now, e[:, 0], known[t - 1, e[:, 1]])  # (.at: a slot has many edges)
            np.logical_or.at(now, e[:, 1], known[t - 1, e[:, 0]])
        known[t] = now
    return known


def rounds_to_reach_all(graph, max_rounds: int = 64) -> np.ndarray:
    """(S,) for each slot, the number of rounds after which every slot can have heard of it
    (``reachable``); -1 where ``max_rounds`` do not suffice (a graph in several pieces)."""
    out = np.full(graph.num_slots, -1, np.int64)
    for s in range(graph.num_slots):
        done = reachable(graph, s, max_rounds).all(1)
        if done.any():
            out[s] = int(np.argmax(done))
    return out


@torch.no_grad()
def receptive_field(encoder, graph, slot: int, highlights=None, tol: float = 1e-6) -> np.ndarray:
    """(T + 1, S) bool, measured: which h^t_v change when slot ``slot``'s input features change.

    Adds 1 to every input feature of ``slot`` and compares the two traces.  Agrees with
    ``reachable(graph, slot, T)`` (messages only travel along the round's edges).
    """
    b = _as_batch(graph, highlights)
    x2 = b.x.clone()
    x2[slot] += 1.0
    b2 = GraphBatch(x2, b.part_edges, b.contact_edges, b.graph, b.num_graphs)
    ha, hb = trace_encoder(encoder, b).h, trace_encoder(encoder, b2).h
    return np.stack([((u - v).abs().amax(1) > tol).numpy() for u, v in zip(ha, hb)])
