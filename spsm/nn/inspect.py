"""Looking inside the encoder and the where / what / how modules, one case at a time (notebooks 02-05).

Everything here recomputes what the modules compute, through their public pieces, and returns it
in the open so that a picture can show it:

- ``trace_encoder``: every tensor of one encoder pass (Sec. 4.3): h^0, each round's edges, messages,
  summed messages and h^t, the node features, the readouts h_G^t and the graph feature;
- ``receptive_field`` / ``reachable``: which slots have heard of a given slot after each round,
  measured on the network and predicted from the alternating edge sets;
- ``where_rollout`` / ``where_factors``: the autoregressive where module (Sec. 5, Eq. where-to-attach)
  with the full p_next distribution at every step, and the factors of p(V_target | G');
- ``rank_bank``: the what module's ranking of the whole bank for one step (Sec. 7 Avg Rank, Fig. 4);
- ``with_meshes`` / ``retrieval_row``: meshes for point-free graphs (``toy_data/graphs``) and the
  Fig. 4 row of candidates at ranks 1 / 2 / 5 / 25 / 50 %.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from ..errors import SpsmError
from .batch import GraphBatch, batch_graphs
from .what import mixture_nll

FIG4_RANKS = (1, 2, 5, 25, "50%")
"""The candidates of the paper's Fig. 4: ranked 1st, 2nd, 5th, 25th and at the 50th percentile."""


# ------------------------------------------------------------------------------ encoder (Sec. 4.3)
@dataclass
class EncoderTrace:
    """All tensors of one pass of a ``SlotGraphEncoder`` over a batch (no gradients)."""

    x: torch.Tensor                  # (S, 12 + highlight) inputs
    h: list                          # h^0 ... h^T, each (S, node_dim)
    kinds: list                      # kinds[t-1] = "part" or "contact": the edge set of round t
    edges: list                      # edges[t-1]: (2, E_t) directed edges (receiver, sender) of round t
    messages: list                   # messages[t-1]: (E_t, node_dim), one per directed edge
    summed: list                     # summed[t-1]: (S, node_dim) messages summed at each receiver
    nodes: torch.Tensor              # (S, node_dim) h_u = f_node(h^0, h^2, ..., h^T)
    readouts: list                   # h_G^t for t = 0, 2, ..., T, each (B, graph_dim)
    graph: torch.Tensor              # (B, graph_dim) h_G = f_graph(h_G^0, h_G^2, ..., h_G^T)
    subset: torch.Tensor | None = None   # (B, graph_dim) the same readout over a subset of slots

    @property
    def rounds(self) -> int:
        return len(self.kinds)

    def shapes(self) -> list[tuple[str, tuple]]:
        """(name, shape) of every tensor in the order the encoder makes them."""
        out = [("x", tuple(self.x.shape)), ("h^0 = f_init(x)", tuple(self.h[0].shape))]
        for t in range(1, self.rounds + 1):
            out += [(f"round {t} ({self.kinds[t - 1]} edges) messages", tuple(self.messages[t - 1].shape)),
                    (f"round {t} summed messages", tuple(self.summed[t - 1].shape)),
                    (f"h^{t}", tuple(self.h[t].shape))]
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
    """Run ``encoder`` step by step (its own ``message`` / ``aggregate`` / ``update`` / ``readout``).

    ``graphs``: a SlotGraph, a list of them, or a GraphBatch; ``highlights`` as ``batch_graphs`` takes
    them (for one graph: an (S, H) array).  ``subset`` (S,) bool: also read out over those slots.
    The node and graph features equal ``encoder(batch)`` (tests check).
    """
    b = _as_batch(graphs, highlights, use_contacts=use_contacts)
    h0 = encoder.f_init(b.x)
    h, kinds, edges, messages, summed, kept = [h0], [], [], [], [], [h0]
    for t in range(encoder.rounds):
        kind = "part" if t % 2 == 0 else "contact"          # round t + 1: odd rounds use part edges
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
    readouts = [encoder.readout(k, hk, b.graph, b.num_graphs) for k, hk in enumerate(kept)]
    graph = encoder.f_graph(torch.cat(readouts, 1))
    sub = None
    if subset is not None:
        mask = torch.as_tensor(np.asarray(subset, bool))
        sub = encoder.f_graph(torch.cat([encoder.readout(k, hk, b.graph, b.num_graphs, mask)
                                         for k, hk in enumerate(kept)], 1))
    return EncoderTrace(b.x, h, kinds, edges, messages, summed, nodes, readouts, graph, sub)


def permute_slots(graph, perm):
    """The same slot graph with its slots listed in the order ``perm`` (new slot k = old slot perm[k])."""
    perm = np.asarray(perm, np.int64)
    if sorted(perm.tolist()) != list(range(graph.num_slots)):
        raise SpsmError(f"a slot order of {graph.name or 'this graph'} must list each of its {graph.num_slots} "
                        "slots once.")
    inv = np.argsort(perm)
    return dataclasses.replace(
        graph, features=graph.features[perm], slot_part=graph.slot_part[perm], slot_other=graph.slot_other[perm],
        slot_points=[graph.slot_points[k] for k in perm] if graph.slot_points else [],
        slot_dists=[graph.slot_dists[k] for k in perm] if graph.slot_dists else [],
        contact_edges=inv[np.asarray(graph.contact_edges, np.int64)],
        part_edges=np.sort(inv[np.asarray(graph.part_edges, np.int64)], axis=1).reshape(-1, 2))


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
            np.logical_or.at(now, e[:, 0], known[t - 1, e[:, 1]])      # (.at: a slot has many edges)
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


def slot_label(graph, slot: int) -> str:
    """A short name for a slot: ``"7 seat>leg"`` is slot 7, on the seat, where it touches a leg."""
    s = int(slot)
    other = int(graph.slot_other[s])
    touches = graph.part_labels[other] if 0 <= other < graph.num_parts else f"part {other}"
    return f"{s} {graph.part_labels[int(graph.slot_part[s])]}>{touches}"


# ------------------------------------------------------------------------------ where (Sec. 5)
@dataclass
class WhereStep:
    """One step of the where module's autoregression."""

    chosen: list                    # slot ids (of the graph) chosen before this step, V^i_target
    p_continue: float               # p_continue(h_G' | V^i_target)
    p_next: dict                    # slot id -> p_next over the unattached, unchosen slots
    pick: int | None                # the slot chosen next (argmax p_next), None when the module stops


@torch.no_grad()
def where_distribution(where, graph, partial_slots, free_slots, chosen) -> tuple[float, dict]:
    """(p_continue, {slot id: p_next}) for one state V^i = ``chosen`` (slot ids of the graph)."""
    local = {int(v): i for i, v in enumerate(partial_slots)}
    ch = [local[int(v)] for v in chosen]
    cont, nxt, _ = where.score([graph], [partial_slots], [ch])
    cand = [int(v) for v in free_slots if int(v) not in set(int(c) for c in chosen)]
    probs = torch.softmax(nxt[torch.tensor([local[v] for v in cand], dtype=torch.long)], 0) if cand else []
    return float(torch.sigmoid(cont[0])), {v: float(p) for v, p in zip(cand, probs)}


@torch.no_grad()
def where_rollout(where, graph, partial_slots, free_slots, first=None, max_slots=None) -> list[WhereStep]:
    """MAP selection as ``WhereModule.select`` does it, keeping every step's whole p_next.

    Stops when p_continue < 0.5, no candidate is left, or ``max_slots`` are chosen; the chosen
    slots are the ``pick`` of each step (plus ``first``), the same as ``select`` returns.
    """
    chosen = [] if first is None else [int(first)]
    limit = max_slots or len(free_slots)
    out = []
    while True:
        p_cont, p_next = where_distribution(where, graph, partial_slots, free_slots, chosen)
        stop = p_cont < 0.5 or not p_next or len(chosen) >= limit
        pick = None if stop else max(p_next, key=p_next.get)
        out.append(WhereStep(list(chosen), p_cont, p_next, pick))
        if stop:
            return out
        chosen.append(pick)


@torch.no_grad()
def where_factors(where, step, order=None) -> list[tuple[str, float]]:
    """The factors of p(V_target | G') (Sec. 5) for one teacher-forcing step, V_target in ``order``.

    [("p_cont^1", ..), ("p_next^1[u]", ..), ..., ("1 - p_cont^k", ..)]; their product is the
    likelihood whose negative log ``WhereModule.loss`` averages.
    """
    order = [int(v) for v in (step.target_slots if order is None else order)]
    out = []
    for i in range(len(order) + 1):
        p_cont, p_next = where_distribution(where, step.graph, step.partial_slots, step.unattached(), order[:i])
        if i < len(order):
            out += [(f"p_cont^{i + 1}", p_cont), (f"p_next^{i + 1}[slot {order[i]}]", p_next[order[i]])]
        else:
            out.append((f"1 - p_cont^{i + 1}", 1.0 - p_cont))
    return out


@torch.no_grad()
def attach_hits(where, steps) -> list[bool]:
    """Per step, whether the where module selects exactly V_target given its first slot (Sec. 7 Attach Acc)."""
    out = []
    for s in steps:
        chosen = where_rollout(where, s.graph, s.partial_slots, s.unattached(), first=s.target_slots[0])[-1].chosen
        out.append(set(chosen) == set(int(v) for v in s.target_slots))
    return out


# ------------------------------------------------------------------------------ what (Sec. 5, supp. B)
@dataclass
class Ranking:
    """The what module's ranking of a bank for one step: lowest NLL l(X_C) first."""

    order: np.ndarray               # bank indices, best first
    nll: np.ndarray                 # l(X_C) of every bank clique (bank order)
    true_index: int                 # the target clique's index in the bank (-1 if absent)
    true_position: int              # its 0-based position in ``order`` (-1 if absent)
    percentile: float               # share of the bank scored worse than the target (Sec. 7 Avg Rank)

    def position_of(self, rank) -> int:
        """0-based position of a Fig. 4 rank: an int k (k-th best) or "p%" (the p-th percentile)."""
        n = len(self.order)
        if isinstance(rank, str) and rank.endswith("%"):
            return min(n - 1, int(round(float(rank[:-1]) / 100.0 * n)))
        return min(n - 1, int(rank) - 1)


def rank_label(rank) -> str:
    """1 -> "1st", 2 -> "2nd", 5 -> "5th", "50%" -> "50%"."""
    if isinstance(rank, str):
        return rank
    k = int(rank)
    suffix = "th" if 10 <= k % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(k % 10, "th")
    return f"{k}{suffix}"


@torch.no_grad()
def bank_embeddings(what, bank, chunk: int = 256) -> torch.Tensor:
    """(len(bank), emb_dim) X_C = f_emb(h_C) of every bank clique."""
    return torch.cat([what.embed(bank[i:i + chunk]) for i in range(0, len(bank), chunk)])


@torch.no_grad()
def rank_bank(what, step, bank, embeddings: torch.Tensor | None = None) -> Ranking:
    """Score every bank clique under the MDN of ``step`` (G', V_target) and sort (Sec. 5, Fig. 4).

    ``percentile`` is the per-step value that ``spsm.metrics.modules.average_rank`` averages (x 100).
    """
    x = bank_embeddings(what, bank) if embeddings is None else embeddings
    mix = what.mixture([step])
    nll = mixture_nll(x, *(t.expand(len(bank), *t.shape[1:]) for t in mix)).numpy().astype(np.float64)
    order = np.argsort(nll, kind="stable")
    name = f"{step.graph.name}[{step.target_part}]"
    true = next((k for k, c in enumerate(bank) if c.name == name), -1)
    if true < 0:
        return Ranking(order, nll, -1, -1, float("nan"))
    position = int(np.flatnonzero(order == true)[0])
    return Ranking(order, nll, true, position, float((nll > nll[true]).mean()))


def pca_2d(x) -> np.ndarray:
    """(N, 2) the first two principal components of the rows of ``x`` (each axis's sign fixed so that
    its largest loading is positive: the same picture on every machine)."""
    x = np.asarray(x, np.float64)
    x = x - x.mean(0)
    _, _, vt = np.linalg.svd(x, full_matrices=False)
    vt = vt[:2] * np.sign(vt[:2][np.arange(min(2, len(vt))), np.abs(vt[:2]).argmax(1)])[:, None]
    return x @ vt.T


# ------------------------------------------------------------------------------ how (Sec. 5)
@dataclass
class PairMatrix:
    """The how module's pair probabilities for one step, with the cells worth marking."""

    rows: np.ndarray                # slot ids of G' (V_target, plus any extra slots), sorted
    cols: np.ndarray                # slot ids of the target part (the clique's slot order)
    probs: np.ndarray               # (len(rows), len(cols)) p(e_ij)
    truth: list                     # (row, col) cells of E_target
    chosen: list                    # (row, col) cells of the one-to-one assignment
    pairs: list                     # the assignment as (slot of G', slot of the target part) ids

    @property
    def correct(self) -> bool:
        """The assignment is exactly E_target (Sec. 7 Edge Acc, when there are no extra rows)."""
        return sorted(self.chosen) == sorted(self.truth)


@torch.no_grad()
def pair_matrix(how, step, extra=()) -> PairMatrix:
    """``HowModule.attach`` on a teacher-forcing step, its rows V_target plus the slots ``extra``
    (training augments V_target with random unattached slots, Sec. 5); the target clique is the
    step's own target part."""
    rows = np.unique(np.concatenate([np.asarray(step.target_slots, np.int64), np.asarray(extra, np.int64)]))
    cols = np.asarray(step.clique_slots, np.int64)
    pairs, _, probs = how.attach(step.graph, step.partial_slots, rows, step.graph.clique(step.target_part))
    where_row = {int(v): i for i, v in enumerate(rows)}
    truth = [(where_row[int(a)], int(np.flatnonzero(cols == b)[0])) for a, b in step.target_edges]
    chosen = [(where_row[int(v)], int(c)) for v, c in pairs]
    return PairMatrix(rows, cols, np.asarray(probs, float), truth, chosen,
                      [(int(v), int(cols[c])) for v, c in pairs])


@torch.no_grad()
def edge_hits(how, steps) -> list[bool]:
    """Per step, whether the how module's assignment is exactly E_target (Sec. 7 Edge Acc)."""
    return [pair_matrix(how, s).correct for s in steps]


# ------------------------------------------------------------------------------ meshes for pictures
def with_meshes(obj, shapes):
    """A copy of a SlotGraph (or a teacher-forcing Step) whose ``part_meshes`` come from ``shapes``.

    Graphs read from ``toy_data/graphs`` carry no meshes; each part's ``part_sources`` entry
    (source shape name, part index) finds its mesh among ``shapes`` (e.g. ``spsm.load_toy(cat, split)``).
    """
    if hasattr(obj, "partial_slots"):                        # a Step: replace its graph
        return dataclasses.replace(obj, graph=with_meshes(obj.graph, shapes))
    by_name = shapes if isinstance(shapes, dict) else {s.name: s for s in shapes}
    meshes = []
    for name, part in obj.part_sources:
        if name not in by_name:
            raise SpsmError(f"no shape named {name!r} to take the meshes of {obj.name!r} from.")
        meshes.append(by_name[name].parts[int(part)].mesh)
    return dataclasses.replace(obj, part_meshes=meshes)


@dataclass
class Candidate:
    """One picture of a retrieval row: a clique with meshes, its title and l(X_C)."""

    title: str
    clique: object
    nll: float
    is_target: bool = False
    position: int = -1              # 0-based rank in the bank


def retrieval_row(ranking: Ranking, bank, shapes, ranks=FIG4_RANKS) -> list[Candidate]:
    """The ground truth clique, then the candidates at ``ranks`` (Fig. 4), with meshes from ``shapes``."""
    out = []
    if ranking.true_index >= 0:
        k = ranking.true_index
        out.append(Candidate(f"GT (rank {ranking.true_position + 1})", with_meshes(bank[k], shapes),
                             float(ranking.nll[k]), True, ranking.true_position))
    for r in ranks:
        pos = ranking.position_of(r)
        k = int(ranking.order[pos])
        out.append(Candidate(rank_label(r), with_meshes(bank[k], shapes), float(ranking.nll[k]),
                             k == ranking.true_index, pos))
    return out


__all__ = ["FIG4_RANKS", "EncoderTrace", "Ranking", "WhereStep", "Candidate", "trace_encoder",
           "permute_slots", "reachable", "rounds_to_reach_all", "receptive_field", "where_distribution", "where_rollout", "where_factors", "rank_bank",
           "rank_label", "slot_label", "bank_embeddings", "attach_hits", "pca_2d", "PairMatrix", "pair_matrix",
           "edge_hits", "with_meshes", "retrieval_row"]
