"""The how module's pair probabilities for one step (Sec. 5; Sec. 7 Edge Acc), for notebook 05."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch


@dataclass
class PairMatrix:
    """The how module's pair probabilities for one step, with the cells worth marking."""

    rows: np.ndarray  # slot ids of G' (V_target, plus any extra slots), sorted
    cols: np.ndarray  # slot ids of the target part (the clique's slot order)
    probs: np.ndarray  # (len(rows), len(cols)) p(e_ij)
    truth: list  # (row, col) cells of E_target
    chosen: list  # (row, col) cells of the one-to-one assignment
    pairs: list  # the assignment as (slot of G', slot of the target part) ids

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
    return PairMatrix(rows, cols, np.asarray(probs, float), truth, chosen, [(int(v), int(cols[c])) for v, c in pairs])


@torch.no_grad()
def edge_hits(how, steps) -> list[bool]:
    """Per step, whether the how module's assignment is exactly E_target (Sec. 7 Edge Acc)."""
    return [pair_matrix(how, s).correct for s in steps]
