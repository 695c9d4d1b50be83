"""Structural outliers: one one-class SVM per part count N over 3(N-1) graph statistics (supp. C).

"We fit one OCSVM for all graphs in the training set with the same number of parts.  For each OCSVM
that fits graphs with N nodes, we use a feature size of 3(N-1)" (supp. C), on the part adjacency
graph (parts joined by contact edges):

    f[0:N-1]      number of parts with (adjacency) degree 1 ... N-1
    f[N-1:2N-2]   number of parts with 1 ... N-1 other parts within distance 2
    f[2N-2:3N-3]  number of parts whose furthest part is at distance 1 ... N-1

The SVM settings are not in the paper; the official code fits ``pyod.models.ocsvm.OCSVM(
contamination=0.01)``, i.e. scikit-learn's ``OneClassSVM`` (RBF kernel, nu = 0.5, gamma = 1 /
n_features) whose decision values are cut at the 1st percentile of the training graphs' values.
We do the same with scikit-learn directly.  The official code computes the score and never uses
it; here a flagged graph is rejected.

Persistence: none.  The models are refitted at load time from the same training graphs the
retrieval bank is built from (libsvm is deterministic and all sizes fit in well under a second),
so the outlier model can never disagree with the bank, and there is no file to unpickle.
"""

from __future__ import annotations

from collections import deque

import numpy as np
from sklearn.svm import OneClassSVM

from ..errors import GraphError

OCSVM_NU = 0.5
"""Not in the paper: the official code's pyod OCSVM default nu = 0.5 (supp. C names only the OCSVM)."""

OCSVM_CONTAMINATION = 0.01
"""Not in the paper: the official code's pyod ``contamination=0.01``: training graphs below the 1st
percentile of decision values would be outliers; that percentile is the threshold (supp. C OCSVM)."""


def adjacency(num_parts: int, contacts) -> list[set[int]]:
    """Neighbours of each part in the part adjacency graph (one edge per touching pair)."""
    nbr = [set() for _ in range(num_parts)]
    for i, j in contacts:
        if i != j:
            nbr[int(i)].add(int(j))
            nbr[int(j)].add(int(i))
    return nbr


def distances_from(nbr: list[set[int]], start: int) -> np.ndarray:
    """Graph distance (in contact edges) from ``start`` to every part, -1 if unreachable."""
    d = -np.ones(len(nbr), np.int64)
    d[start] = 0
    queue = deque([start])
    while queue:
        v = queue.popleft()
        for w in nbr[v]:
            if d[w] < 0:
                d[w] = d[v] + 1
                queue.append(w)
    return d


def graph_features(num_parts: int, contacts, name: str = "") -> np.ndarray:
    """The 3(N-1) features of supp. C for a connected graph of ``num_parts`` parts."""
    n = int(num_parts)
    if n < 2:
        raise GraphError(f"slot graph {name or 'unnamed'!r} has {n} part(s); the outlier features need at least 2.")
    nbr = adjacency(n, contacts)
    f = np.zeros(3 * (n - 1))
    for v in range(n):
        d = distances_from(nbr, v)
        if (d < 0).any():
            raise GraphError(
                f"slot graph {name or 'unnamed'!r} is not connected (part {int(np.flatnonzero(d < 0)[0])} "
                f"cannot be reached from part {v}); the outlier features need a connected graph."
            )
        degree = len(nbr[v])
        within_two = int(((d >= 1) & (d <= 2)).sum())
        furthest = int(d.max())
        f[degree - 1] += 1
        f[(n - 1) + within_two - 1] += 1
        f[2 * (n - 1) + furthest - 1] += 1
    return f


def features_of(graph) -> np.ndarray:
    """``graph_features`` of a SlotGraph (its part adjacency: ``graph.contacts``)."""
    return graph_features(graph.num_parts, graph.contacts, graph.name)


class OutlierModel:
    """One fitted OCSVM per part count seen in the training graphs, with its decision threshold."""

    def __init__(self, graphs):
        by_size: dict[int, list[np.ndarray]] = {}
        for g in graphs:
            if g.num_parts >= 2:
                by_size.setdefault(g.num_parts, []).append(features_of(g))
        self.svms: dict[int, OneClassSVM] = {}
        self.thresholds: dict[int, float] = {}
        self.counts: dict[int, int] = {}
        for n, rows in sorted(by_size.items()):
            x = np.stack(rows)
            svm = OneClassSVM(kernel="rbf", nu=OCSVM_NU, gamma=1.0 / x.shape[1]).fit(x)
            self.svms[n] = svm
            self.thresholds[n] = float(np.percentile(svm.decision_function(x), 100 * OCSVM_CONTAMINATION))
            self.counts[n] = len(rows)

    @property
    def sizes(self) -> list[int]:
        return sorted(self.svms)

    def decision(self, graph) -> float | None:
        """The OCSVM decision value minus its threshold (< 0: outlier); None if no OCSVM has this size."""
        svm = self.svms.get(graph.num_parts)
        if svm is None:
            return None
        return float(svm.decision_function(features_of(graph)[None])[0]) - self.thresholds[graph.num_parts]

    def is_outlier(self, graph) -> bool:
        score = self.decision(graph)
        return score is None or score < 0
