"""The three modules answering generation queries in batches, with the bank encoded once.

At load time every bank clique goes through the what module's clique encoder and f_emb (its
embedding X_C, Sec. 5) and through the how module's clique encoder (its slots' features h').
A step then costs one encoder pass over G' per module; the what module scores the whole bank in
one vectorised NLL call, and the how module scores every pair of V_target x candidate slots with
one f_edge call.  Queries of several generation attempts are answered together (``driver.py``).

The maths is the modules' own (``spsm.nn``); this file only re-groups the calls:
- ``where``: ``WhereModule.score`` -> p_continue and f_next logits;
- ``what``:  ``WhatModule.mixture``, then the NLL of supp. B against all bank embeddings (``bank_nll``,
  equal to ``mixture_nll`` up to rounding; a test compares them);
- ``how``:   ``HowModule``'s encoder over G' (V_target highlighted) and f_edge on the pairs, the
  same numbers as ``HowModule.pair_logits`` (a test compares them).  The encoder's features of the
  target slots are kept for the next chunk of candidates of the same step.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import torch

from ..device import module_device
from ..nn.batch import batch_graphs
from ..nn.how_decoys import decoys
from .bank import RetrievalBank

if TYPE_CHECKING:
    from ..slots.graph import SlotGraph

BANK_CHUNK = 512  # cliques per encoder pass while the bank is encoded (memory only)
TARGET_CACHE = 256  # how-encoder features of recent (G', V_target) kept for the next candidate chunk


def bank_nll(
    x: torch.Tensor, log_pi: torch.Tensor, mu: torch.Tensor, log_sigma: torch.Tensor, x_squared=None
) -> torch.Tensor:
    """l(X_C) = -log sum_k pi_k N(X_C | mu_k, diag sigma_k^2) (supp. B) of every row of ``x`` (M, D)
    under one mixture ((K,), (K, D), (K, D)), in float64.

    The same value as ``spsm.nn.what.mixture_nll``, with the square expanded so that the (M, K, D)
    differences are never formed: sum_d (x_d - mu_kd)^2 / s_kd^2 = x^2 . (1/s^2) - 2 x . (mu/s^2) + c_k.
    ``x_squared``: ``x * x`` in float64 when the caller keeps it (the bank's is computed once).
    """
    x = x.double()
    xx = x * x if x_squared is None else x_squared
    inv = torch.exp(-2 * log_sigma.double())  # (K, D) 1 / sigma^2
    mu = mu.double()
    sq = xx @ inv.T - 2 * x @ (mu * inv).T + (mu * mu * inv).sum(1)  # (M, K)
    log_n = -0.5 * sq - log_sigma.double().sum(1) - 0.5 * x.shape[1] * math.log(2 * math.pi)
    return -torch.logsumexp(log_pi.double() + log_n, dim=1)


@dataclass
class View:
    """What ``WhatModule.mixture`` reads of a step: G', its slots, V_target."""

    graph: SlotGraph
    partial_slots: np.ndarray
    target_slots: np.ndarray


def highlighted(graph, v_target, decoy_count: int) -> np.ndarray:
    """V_target and, when ``decoy_count`` > 0, that many of G''s other unattached slots (``how_decoys``)."""
    v = np.asarray(v_target, np.int64)
    if not decoy_count:
        return v
    attached = np.asarray(graph.contact_edges, np.int64).ravel()
    free = np.setdiff1d(np.arange(graph.num_slots), attached)
    return np.union1d(v, decoys(free, v, decoy_count, graph.features.tobytes()))


class BankScorer:
    def __init__(self, modules: dict, bank: RetrievalBank):
        self.where, self.what, self.how = modules["where"], modules["what"], modules["how"]
        self.bank = bank
        self.device = module_device(self.how)  # every module's inputs go where its weights are
        emb, hq = [], []
        with torch.inference_mode():
            for k in range(0, len(bank), BANK_CHUNK):
                chunk = bank.cliques[k : k + BANK_CHUNK]
                emb.append(self.what.embed(chunk))
                hq.append(self.how.clique_encoder(batch_graphs(chunk, use_contacts=False).to(self.device))[0])
        self.embeddings = torch.cat(emb).double()  # (M, D): X_C of every bank entry
        self.embeddings_squared = self.embeddings * self.embeddings
        self.clique_slots = torch.cat(hq)  # (sum of slots, node_dim): h' of every bank slot
        self._targets: dict = {}  # (G', V_target) -> h of the target slots (how encoder)

    @staticmethod
    def _key(graph, v) -> tuple:
        """Everything the how encoder reads of (G', V_target): slot features, parts, contacts, targets."""
        return (
            graph.features.tobytes(),
            np.asarray(graph.slot_part, np.int64).tobytes(),
            np.asarray(graph.contact_edges, np.int64).tobytes(),
            np.asarray(v, np.int64).tobytes(),
        )

    # -- where: p_continue and f_next ------------------------------------------------------------
    @torch.inference_mode()
    def where_scores(self, queries):
        """``queries``: (graph, chosen slots).  Returns (p_continue, f_next logits of every slot) each."""
        graphs = [g for g, _ in queries]
        nodes = [np.arange(g.num_slots) for g in graphs]
        cont, nxt, off = self.where.score(graphs, nodes, [list(c) for _, c in queries])
        p = torch.sigmoid(cont).double().cpu().numpy()
        nxt = nxt.double().cpu().numpy()
        return [(float(p[k]), nxt[int(off[k]) : int(off[k + 1])]) for k in range(len(queries))]

    # -- what: NLL of every bank clique ----------------------------------------------------------
    @torch.inference_mode()
    def what_nll(self, queries):
        """``queries``: (graph, V_target).  Returns the (M,) NLL l(X_C) of every bank entry, each."""
        views = [View(g, np.arange(g.num_slots), np.asarray(v, np.int64)) for g, v in queries]
        log_pi, mu, log_sigma = self.what.mixture(views)
        return [
            bank_nll(self.embeddings, log_pi[k], mu[k], log_sigma[k], self.embeddings_squared).cpu().numpy()
            for k in range(len(queries))
        ]

    # -- how: edge probabilities for candidate cliques -------------------------------------------
    @torch.inference_mode()
    def how_probs(self, queries):
        """``queries``: (graph, sorted V_target, candidate entries[, test-time decoys]).  Returns, per query,
        one (|V_target|, |C|) matrix of p(e_ij) per candidate.  With a decoy count k > 0 (not in the paper,
        ``spsm.nn.how_decoys``) k random unattached slots are highlighted beside V_target."""
        keys = [self._key(g, v) + (rest[1] if len(rest) > 1 else 0,) for g, v, *rest in queries]
        todo = [k for k, key in enumerate(keys) if key not in self._targets]
        # this call's features are held here: evicting the cache's oldest entries below may drop a key that a
        # query of this very batch found cached (a long run filled the cache and then crashed on that)
        held = {key: self._targets[key] for key in keys if key in self._targets}
        if todo:
            graphs = [queries[k][0] for k in todo]
            hl = [
                np.isin(np.arange(g.num_slots), highlighted(g, queries[k][1], keys[k][-1])).astype(np.float32)[:, None]
                for g, k in zip(graphs, todo)
            ]
            b = batch_graphs(graphs, highlights=hl, nodes=[np.arange(g.num_slots) for g in graphs]).to(self.device)
            h, _, _ = self.how.encoder(b)
            off = b.offsets().tolist()
            for j, k in enumerate(todo):
                held[keys[k]] = self._targets[keys[k]] = h.index_select(
                    0, torch.from_numpy(np.asarray(queries[k][1], np.int64) + off[j]).to(self.device)
                )
            while len(self._targets) > TARGET_CACHE:
                self._targets.pop(next(iter(self._targets)))
        out = []
        for k, (_, _v, cands, *_) in enumerate(queries):
            hv = held[keys[k]]
            counts = self.bank.num_slots[cands]
            rows = np.concatenate([np.arange(self.bank.slot_start[c], self.bank.slot_start[c + 1]) for c in cands])
            hq = self.clique_slots.index_select(0, torch.from_numpy(rows).to(self.device))
            pairs = torch.cat([hv.unsqueeze(1).expand(-1, len(hq), -1), hq.unsqueeze(0).expand(len(hv), -1, -1)], 2)
            p = torch.sigmoid(self.how.f_edge(pairs).squeeze(2)).double().cpu().numpy()
            out.append(np.split(p, np.cumsum(counts)[:-1], axis=1))
        return out

    def answer(self, kind: str, queries):
        return {"where": self.where_scores, "what": self.what_nll, "how": self.how_probs}[kind](queries)
