"""Rejection rules of test-time generation, as written in supplement C.

Every threshold is a named constant; every rule is a small function of plain numbers, so that a
test can put a case just above and just below each threshold.  The generation loop (``loop.py``)
calls them in this order at each step:

1. where module: p_continue < 0.5 with no slot selected yet -> the partial graph is rejected;
2. each retrieved candidate: |V_target| > |C_target|, or a predicted edge with probability below
   1 / (max(|V_target| + 1, |C_target|) + 0.5) -> the candidate is rejected;
3. every candidate within an NLL margin of 60 (100 where symmetry is involved) of the best one
   rejected -> the partial graph is rejected;
4. more than 20 parts -> the graph is rejected (the OCSVM outlier test is in ``outliers.py``).

Supp. C writes "one of the edge predicted by the **Where** module" in rule 2; edges are predicted by
the how module (Sec. 5), so we read it as the how module's probabilities of the chosen edges.

Each rule takes its threshold as an argument whose default is the paper's number, so that an ablation
sets it through ``GenerationOptions`` (``spsm generate --nll-margin 30``) instead of patching a constant.
"""

from __future__ import annotations

import numpy as np

WHERE_CONTINUE_MIN = 0.5
"""Supp. C: reject if the where module gives p_continue "of less than 0.5 when there are no slots selected"."""

EDGE_THRESHOLD_OFFSET = 0.5
"""Supp. C: a predicted edge is too weak below 1 / (max(|V_target| + 1, |C_target|) + 0.5)."""

NLL_MARGIN = 60.0
"""Supp. C: the partial graph is rejected if "all candidates within a margin of 60 ... from the highest
scoring candidate are rejected" (a margin in the what module's NLL, supp. B's l(X_C))."""

NLL_MARGIN_SYMMETRY = 100.0
"""Supp. C: the margin is "100 for parts involved in symmetry"."""

MAX_PARTS = 20
"""Supp. C: "We also reject the generated slot graph if ... the slot graph contains more than 20 parts"."""

# reasons a whole attempt ends rejected (the keys of ``rejected`` in ``spsm generate --json``)
WHERE_STOP = "where-stop"  # rule 1
ALL_CANDIDATES_REJECTED = "all-candidates-rejected"  # rule 3
NO_CANDIDATES = "no-candidates"  # nothing left to retrieve (--no-duplicate emptied the bank)
TOO_MANY_PARTS = "too-many-parts"  # rule 4
OUTLIER = "outlier"  # the OCSVM of its part count flags it (supp. C)
UNSEEN_SIZE = "outlier-unseen-size"  # no training graph has this many parts: no OCSVM to pass
REASONS = (WHERE_STOP, ALL_CANDIDATES_REJECTED, NO_CANDIDATES, TOO_MANY_PARTS, OUTLIER, UNSEEN_SIZE)

# reasons one candidate is rejected (rule 2), kept in the trace
FEWER_SLOTS = "fewer-slots-than-targets"  # |V_target| > |C_target|
WEAK_EDGE = "weak-edge"  # a chosen edge below the threshold


def where_rejects(p_continue: float, minimum: float = WHERE_CONTINUE_MIN) -> bool:
    """Rule 1 (supp. C): with no slot selected yet, p_continue < 0.5 rejects the partial graph."""
    return p_continue < minimum


def edge_threshold(num_targets: int, num_clique_slots: int, offset: float = EDGE_THRESHOLD_OFFSET) -> float:
    """Rule 2 (supp. C): 1 / (max(|V_target| + 1, |C_target|) + 0.5)."""
    return 1.0 / (max(num_targets + 1, num_clique_slots) + offset)


def too_few_slots(num_targets: int, num_clique_slots: int) -> bool:
    """Rule 2 (supp. C), first half: a candidate with |V_target| > |C_target| cannot take every target slot."""
    return num_targets > num_clique_slots


def candidate_rejection(
    num_targets: int, num_clique_slots: int, edge_probs, offset: float = EDGE_THRESHOLD_OFFSET
) -> str | None:
    """Rule 2 (supp. C): why a candidate is rejected, or None if it is kept."""
    if too_few_slots(num_targets, num_clique_slots):
        return FEWER_SLOTS
    threshold = edge_threshold(num_targets, num_clique_slots, offset)
    if any(float(p) < threshold for p in edge_probs):
        return WEAK_EDGE
    return None


def nll_margin(symmetric: bool, plain: float = NLL_MARGIN, with_symmetry: float = NLL_MARGIN_SYMMETRY) -> float:
    """Rule 3 (supp. C): 60, or 100 when the target slots are involved in symmetry."""
    return with_symmetry if symmetric else plain


def within_margin(nll: np.ndarray, margin: float) -> np.ndarray:
    """Rule 3 (supp. C): candidates whose NLL is at most ``margin`` above the best (lowest) one."""
    nll = np.asarray(nll, float)
    return nll <= nll.min() + margin


def kept_by_symmetric_window(
    nll: np.ndarray, best: float, symmetric: np.ndarray, plain: float = NLL_MARGIN
) -> np.ndarray:
    """Rule 3 as the official code reads "100 for parts involved in symmetry" (``wide_window="symmetric"``):
    of a window of 100, only candidates that rank as ``symmetric`` stay beyond the plain margin of 60."""
    return np.asarray(symmetric, bool) | (np.asarray(nll, float) <= best + plain)


def too_many_parts(num_parts: int, maximum: int = MAX_PARTS) -> bool:
    """Rule 4 (supp. C): more than 20 parts rejects the graph."""
    return num_parts > maximum
