"""Crafted generation steps whose numbers sit on a rule's boundary (supp. C), for the generation-step check.

The shipped modules' numbers seldom fall near a rule's edge (p_continue is 0.997 or 6e-13), so a step with
``<= 0.5`` for ``< 0.5`` or a margin of 100 for 60 makes the package's choices at every replayed step.  Each case
here is a ``CraftedTools`` whose where / what / how answers are written out, with the outcome supp. C's rules give
(worked out by hand, below each case): p_continue exactly 0.5, an NLL exactly 60 and exactly 100 above the best, an
edge exactly at rule 2's threshold, the highest logit on a slot already chosen or not free.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...generate import rules

FREE = [1, 2, 3]  # the free slots of every crafted step; slot 0 is taken


def _logits(num_slots: int) -> np.ndarray:
    """f_next logits over all slots: slot 0 (not free) highest, then free slots 2, 3, 1."""
    out = np.zeros(num_slots)
    out[[0, 1, 2, 3]] = [9.0, 1.0, 5.0, 4.0]
    return out


@dataclass
class Boundary:
    name: str  # the rule and the boundary, to name in a message
    where: dict  # chosen slots (a tuple, in pick order) -> p_continue; any other prefix: 0.1
    nll: list  # per bank entry
    how: dict  # (sorted V_target tuple, entry) -> edge probability matrix
    want: object  # spsm's outcome: (V_target, entry, edges) or the reason string


BOUNDARIES = (
    # 0.5 is not below 0.5: pick slot 2 (best free logit), then 0.1 stops; entry 0 alone in the window, 0.9 >= 0.4
    Boundary("rule 1: p_continue exactly 0.5 before any pick (the attempt ends only below 0.5)",
             {(): 0.5}, [5.0, 100.0], {((2,), 0): [[0.9, 0.1]]}, ([2], 0, [(2, 0)])),
    # slot 2 stays the best logit after it is chosen and slot 0 is best of all: the second pick is slot 3
    Boundary("picking: the highest logit on a slot already chosen, and on a slot that is not free",
             {(): 0.9, (2,): 0.9}, [5.0, 100.0], {((2, 3), 0): [[0.9, 0.05], [0.05, 0.9]]},
             ([2, 3], 0, [(2, 0), (3, 1)])),
    # 0.5 after the first pick is not below 0.5: pick slot 3 too; threshold 1 / (max(3, 2) + 0.5), both 0.9 kept
    Boundary("picking: p_continue exactly 0.5 after a pick (picking stops only below 0.5)",
             {(): 0.9, (2,): 0.5}, [5.0, 100.0], {((2, 3), 0): [[0.9, 0.05], [0.05, 0.9]]},
             ([2, 3], 0, [(2, 0), (3, 1)])),
    # window nll <= 10 + 60: entry 0 is weak (0.3 < 0.4), entry 1 at exactly 70 is in the window and kept
    Boundary("rule 3: an NLL exactly 60 above the best (inside the window, nll <= best + 60)",
             {(): 0.9}, [10.0, 70.0, 200.0], {((2,), 0): [[0.3, 0.2]], ((2,), 1): [[0.9, 0.1]]},
             ([2], 1, [(2, 0)])),
    # entry 1 at 110 is outside the window of 60; entries 0 and 2 are weak: every candidate is rejected
    Boundary("rule 3: an NLL exactly 100 above the best (outside the window of 60)",
             {(): 0.9}, [10.0, 110.0, 70.5],
             {((2,), 0): [[0.3, 0.2]], ((2,), 1): [[0.9, 0.1]], ((2,), 2): [[0.3, 0.2]]},
             rules.ALL_CANDIDATES_REJECTED),
    # 1 / (max(1 + 1, 2) + 0.5) = 0.4: an edge of exactly 0.4 reaches it and is kept
    Boundary("rule 2: an edge exactly at the threshold 1 / (max(|V_target| + 1, |C|) + 0.5) (kept)",
             {(): 0.9}, [5.0, 100.0], {((2,), 0): [[0.4, 0.1]]}, ([2], 0, [(2, 0)])),
)  # fmt: skip


class CraftedTools:
    """The generation-step tools (``GenerationTools``' interface) answering a ``Boundary``'s numbers."""

    def __init__(self, case: Boundary, num_slots: int):
        self.case, self.num_slots_of_graph, self.calls = case, num_slots, 0

    def where(self, graph, chosen):
        self.calls += 1
        if self.calls > 50:
            raise RuntimeError("your step asked tools.where more than 50 times: does its picking loop end?")
        chosen = tuple(int(c) for c in chosen)
        twice = sorted({c for c in chosen if chosen.count(c) > 1})
        if twice:
            why = "a chosen slot is not picked again"
            raise ValueError(f"tools.where was asked with slot {twice[0]} chosen twice: {why}")
        return float(self.case.where.get(chosen, 0.1)), _logits(self.num_slots_of_graph)

    def what(self, graph, v_target):
        return np.array(self.case.nll, dtype=float)

    def how(self, graph, v_target, entry):
        key = (tuple(sorted(int(v) for v in v_target)), int(entry))
        return np.array(self.case.how.get(key, np.full((len(key[0]), 2), 0.01)), dtype=float)

    def num_slots(self, entry) -> int:
        return 2
