"""What to attach? (Sec. 5, supp. B): an embedding of part cliques and a mixture density over it.

X_C = f_emb(h_C)                                  h_C: graph feature of the clique alone
P(X | G', V_target) = MDN(h_G', h_G'_target)      V_target highlighted; h_G'_target = readout over V_target
l(X_C) = -log sum_k pi_k N(X_C | mu_k, sigma_k^2) (supp. B)
L = max(m + l(X_target) - l(X_negative), 0),  m = 20, semi-hard negatives among every clique of 32 random
slot graphs (supp. D)
"""

from __future__ import annotations

import math

import numpy as np
import torch
from torch import nn

from .batch import batch_graphs
from .encoder import SlotGraphEncoder
from .mlp import mlp


def mixture_nll(x: torch.Tensor, log_pi: torch.Tensor, mu: torch.Tensor, log_sigma: torch.Tensor) -> torch.Tensor:
    """l(X) = -log sum_k pi_k N(X | mu_k, diag sigma_k^2) (supp. B), for x (B, D) against (B, K, ...)."""
    d = x.shape[-1]
    z = (x.unsqueeze(1) - mu) / log_sigma.exp()
    log_n = -0.5 * (z**2).sum(-1) - log_sigma.sum(-1) - 0.5 * d * math.log(2 * math.pi)
    return -torch.logsumexp(log_pi + log_n, dim=1)


def triplet_loss(nll_pos: torch.Tensor, nll_neg: torch.Tensor, margin: float = 20.0) -> torch.Tensor:
    """max(m + l(X_target) - l(X_negative), 0) (supp. B)."""
    return torch.clamp(margin + nll_pos - nll_neg, min=0.0)


class WhatModule(nn.Module):
    encoder_class = SlotGraphEncoder  # the slot-graph encoder (Sec. 4.3); a lesson swaps in a student's own

    def __init__(
        self,
        rounds: int = 10,
        clique_rounds: int = 4,
        emb_dim: int = 32,
        components: int = 10,
        margin: float = 20.0,
        node_dim: int = 64,
        graph_dim: int = 128,
    ):
        super().__init__()
        self.k, self.d, self.margin = components, emb_dim, margin
        self.encoder = self.encoder_class(rounds, highlight=1, node_dim=node_dim, graph_dim=graph_dim)
        self.clique_encoder = self.encoder_class(clique_rounds, node_dim=node_dim, graph_dim=graph_dim)
        self.f_emb = mlp(graph_dim, emb_dim)
        # Ours, not the paper's: the MDN reads layer-normalised graph features (sum readouts grow with
        # the graph's size) and its output layer starts at zero, so training starts from mu = 0,
        # sigma = 1, pi uniform.  With the default start, |mu| was ~20 against embeddings of size ~1:
        # every NLL was ~1e4 and the triplet loss collapsed to the margin (measured on toy chairs).
        # Its hidden width (graph_dim, not the output's 650) is ours too: it keeps a checkpoint under 10 MB.
        self.mdn = nn.Sequential(
            nn.LayerNorm(2 * graph_dim, elementwise_affine=False),
            *mlp(2 * graph_dim, components * (1 + 2 * emb_dim), hidden=graph_dim),
        )
        nn.init.zeros_(self.mdn[-1].weight)
        nn.init.zeros_(self.mdn[-1].bias)

    @property
    def device(self) -> torch.device:
        """The device of the module's weights; every input tensor is moved there."""
        return self.f_emb[0].weight.device

    def embed(self, cliques) -> torch.Tensor:
        """X_C for a list of part cliques (one-part slot graphs)."""
        _, g, _ = self.clique_encoder(batch_graphs(cliques, use_contacts=False).to(self.device))
        return self.f_emb(g)

    def mixture(self, steps):
        """(log pi, mu, log sigma) of the MDN for each step's (G', V_target)."""
        graphs, nodes, hl = [], [], []
        for s in steps:
            graphs.append(s.graph)
            nodes.append(s.partial_slots)
            hl.append(np.isin(s.partial_slots, s.target_slots).astype(np.float32)[:, None])
        b = batch_graphs(graphs, highlights=hl, nodes=nodes).to(self.device)
        _, g, g_target = self.encoder(b, subset=torch.from_numpy(np.concatenate(hl)[:, 0] > 0).to(self.device))
        return self.mixture_head(g, g_target)

    def mixture_head(self, g, g_target):
        """The MDN (supp. B): (log pi (B, K), mu (B, K, D), log sigma (B, K, D)) from h_G' and h_G'_target.

        One MLP output per step, split into K mixture logits, K means and K log standard deviations;
        log sigma is clamped to [-3, 3] (ours: it keeps a sharp component from dominating every NLL)."""
        out = self.mdn(torch.cat([g, g_target], 1))
        log_pi = torch.log_softmax(out[:, : self.k], 1)
        mu = out[:, self.k : self.k * (1 + self.d)].reshape(-1, self.k, self.d)
        log_sigma = out[:, self.k * (1 + self.d) :].reshape(-1, self.k, self.d).clamp(-3.0, 3.0)
        return log_pi, mu, log_sigma

    def nll(self, mixture, x: torch.Tensor) -> torch.Tensor:
        """l(X) of each row of ``x`` (B, D) under the mixture of the same row (supp. B); the bank's NLLs
        under one step's mixture are the same call with that mixture repeated for every clique."""
        return mixture_nll(x, *mixture)

    def negatives_loss(self, nll_pos, nll_neg, same, rng: np.random.Generator, use: str = "one"):
        """The triplet loss over semi-hard negatives (supp. B): ``nll_pos`` (B,), ``nll_neg`` (B, n), ``same``
        (B, n) bool, True where a negative is the step's own target clique (never counted).

        ``use="one"``: one random negative with a non-zero loss per step, mean over steps (supp. B); ``"all"``
        (ours): the mean over every such negative of the batch; ``"mean"`` (ours, for scoring): the mean over
        every negative, zero losses included."""
        losses = triplet_loss(nll_pos.unsqueeze(1), nll_neg, self.margin)  # (B, negatives)
        own = torch.as_tensor(same, device=losses.device)
        if use == "mean":
            return losses[~own].mean()
        usable = (losses.detach() > 0) & ~own
        if use == "all":
            w = usable.float()
            return (losses * w).sum() / w.sum().clamp_min(1.0)
        # semi-hard: a random negative with non-zero loss when there is one (supp. B)
        noise = torch.from_numpy(rng.random(losses.shape)).float().to(losses.device)
        choice = torch.where(usable, noise + 1.0, noise * 0).argmax(1)
        return losses.gather(1, choice[:, None]).mean()

    def _graph_groups(self, bank) -> list[np.ndarray]:
        """Bank indices grouped by the slot graph each clique comes from (clique names are ``graph[part]``)."""
        key = (id(bank), len(bank))
        if getattr(self, "_graph_index", (None,))[0] != key:  # built once per bank
            by: dict[str, list[int]] = {}
            for i, c in enumerate(bank):
                by.setdefault(c.name.rsplit("[", 1)[0], []).append(i)
            self._graph_index = (key, [np.asarray(v, np.int64) for v in by.values()])
        return self._graph_index[1]

    def _same_label_negatives(self, targets, bank, rng, k: int):
        """``k`` random bank cliques per target with its part label (any clique when none share it)."""
        key = (id(bank), len(bank))
        if getattr(self, "_label_index", (None,))[0] != key:  # the bank's cliques by label, built once
            by = {}
            for i, c in enumerate(bank):
                by.setdefault(c.part_labels[0], []).append(i)
            self._label_index = (key, {lab: np.asarray(v) for lab, v in by.items()})
        index = self._label_index[1]
        out, names = [], []
        for t in targets:
            pool = index.get(t.part_labels[0], np.arange(len(bank)))
            row = [bank[int(i)] for i in pool[rng.integers(len(pool), size=k)]]
            out += row
            names.append([c.name for c in row])
        return out, names

    def loss(
        self,
        steps,
        bank,
        rng: np.random.Generator,
        negatives: int = 32,
        use: str = "one",
        in_batch: bool = False,
        same_label: int = 0,
        negatives_from: str = "graphs",
    ) -> torch.Tensor:
        """Triplet loss against semi-hard negatives drawn among ``negatives`` random bank cliques.

        ``negatives_from="graphs"`` reads supp. D's "negative examples ... from 32 randomly selected slot
        graphs" as the official code's loader does: every part clique of ``negatives`` random slot graphs of
        the bank (about 8 cliques each on toy chairs; the default).  ``"cliques"`` (not in the paper) draws
        ``negatives`` cliques.

        ``use="one"`` is supp. B: one random negative with a non-zero loss per step.  ``use="all"``
        (ours) averages over every such negative of the draw: the same triplets, 30x the signal per
        step, which a CPU budget of a few hundred steps needs (measured: Avg Rank 81 vs 59 after
        300 steps on toy chairs).  ``in_batch=True`` (not in the paper) also counts the other steps'
        target cliques as negatives: they are encoded anyway, so a step gets about twice the
        negatives for no extra encoder pass.  ``same_label`` > 0 (not in the paper) adds, per step, that
        many negatives drawn among the bank cliques with the target's part label: most cliques that a
        trained module ranks above the true one share its label, and random draws hold few of them.
        A negative that is the step's own target clique never counts.  ``use="mean"`` (ours, for scoring,
        not training) averages over every negative, zero losses included: it keeps falling as the module
        learns, where the semi-hard average stays near the margin by construction.
        """
        if use not in ("one", "all", "mean"):
            raise ValueError(f"use must be 'one', 'all' or 'mean', got {use!r}.")
        mix = self.mixture(steps)
        targets = [s.graph.clique(s.target_part) for s in steps]
        if negatives_from not in ("cliques", "graphs"):
            raise ValueError(f"negatives_from must be 'cliques' or 'graphs', got {negatives_from!r}.")
        if negatives_from == "graphs":
            groups = self._graph_groups(bank)
            chosen = rng.choice(len(groups), size=min(negatives, len(groups)), replace=False)  # all, in a small bank
            pick = np.concatenate([groups[int(g)] for g in chosen])
        else:
            pick = rng.integers(len(bank), size=negatives)
        drawn = [bank[int(i)] for i in pick]
        x = self.embed(targets + drawn)  # one clique-encoder pass for positives and negatives
        pos, neg = x[: len(steps)], x[len(steps) :]
        names = [c.name for c in drawn]
        if in_batch:
            neg, names = x, [c.name for c in targets] + names
        n = len(names)
        nll_pos = self.nll(mix, pos)  # (B,)
        nll_neg = self.nll(
            tuple(t.repeat_interleave(n, 0) for t in mix),
            neg.unsqueeze(0).expand(len(steps), -1, -1).reshape(-1, self.d),
        ).reshape(len(steps), n)
        same = np.array([[name == t.name for name in names] for t in targets])
        if same_label > 0:
            own, own_names = self._same_label_negatives(targets, bank, rng, same_label)
            own_x = self.embed(own)
            nll_own = self.nll(tuple(t.repeat_interleave(same_label, 0) for t in mix), own_x).reshape(
                len(steps), same_label
            )
            nll_neg = torch.cat([nll_neg, nll_own], 1)
            same = np.concatenate(
                [same, np.array([[o == t.name for o in row] for t, row in zip(targets, own_names)])], 1
            )
        return self.negatives_loss(nll_pos, nll_neg, same, rng, use)
