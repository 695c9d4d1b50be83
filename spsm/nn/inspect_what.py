"""The what module's ranking of the bank (Sec. 5, supp. B; Sec. 7 Avg Rank, Fig. 4), for notebook 04.

``rank_bank`` scores every bank clique for one step; ``retrieval_row`` picks the Fig. 4 candidates
(ranks 1 / 2 / 5 / 25 / 50 %) with meshes; ``pca_2d`` lays the embeddings out in the plane.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from .inspect_graph import with_meshes
from .what import mixture_nll

FIG4_RANKS = (1, 2, 5, 25, "50%")
"""The candidates of the paper's Fig. 4: ranked 1st, 2nd, 5th, 25th and at the 50th percentile."""


@dataclass
class Ranking:
    """The what module's ranking of a bank for one step: lowest NLL l(X_C) first."""

    order: np.ndarray  # bank indices, best first
    nll: np.ndarray  # l(X_C) of every bank clique (bank order)
    true_index: int  # the target clique's index in the bank (-1 if absent)
    true_position: int  # its 0-based position in ``order`` (-1 if absent)
    percentile: float  # share of the bank scored worse than the target (Sec. 7 Avg Rank)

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
    return torch.cat([what.embed(bank[i : i + chunk]) for i in range(0, len(bank), chunk)])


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


@dataclass
class Candidate:
    """One picture of a retrieval row: a clique with meshes, its title and l(X_C)."""

    title: str
    clique: object
    nll: float
    is_target: bool = False
    position: int = -1  # 0-based rank in the bank


def retrieval_row(ranking: Ranking, bank, shapes, ranks=FIG4_RANKS) -> list[Candidate]:
    """The ground truth clique, then the candidates at ``ranks`` (Fig. 4), with meshes from ``shapes``."""
    out = []
    if ranking.true_index >= 0:
        k = ranking.true_index
        out.append(
            Candidate(
                f"GT (rank {ranking.true_position + 1})",
                with_meshes(bank[k], shapes),
                float(ranking.nll[k]),
                True,
                ranking.true_position,
            )
        )
    for r in ranks:
        pos = ranking.position_of(r)
        k = int(ranking.order[pos])
        out.append(
            Candidate(rank_label(r), with_meshes(bank[k], shapes), float(ranking.nll[k]), k == ranking.true_index, pos)
        )
    return out
