"""The options of test-time generation (Sec. 5, supp. C): the rules and numbers one attempt follows.

Each field states its domain beside it (``spsm.domains``), so that a value outside it is refused in one
sentence when the options are made, before any model loads.  Light on purpose (no torch): the command line
checks its generation flags with this class before the heavy libraries load.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..domains import FLAG, check_domains, choice, number, whole, within
from ..nn.how_decoys import TEST_DECOYS
from . import rules

DUPLICATE_SCOPES = ("attached", "anywhere")
WIDE_WINDOWS = ("all", "symmetric")


@dataclass(frozen=True)
class GenerationOptions:
    sample: bool = within(False, FLAG)  # sample the modules instead of MAP (Sec. 5: "support random sampling")
    symmetry: bool = within(True, FLAG)  # re-rank by symmetry (Sec. 5); --no-symmetry switches it off
    duplicates: bool = within(True, FLAG)  # False (--no-duplicate): no two parts of one source shape ... (scope)
    duplicate_scope: str = within("attached", choice(*DUPLICATE_SCOPES))  # ... attached to each other (Fig. 8d,
    # the paper's); "anywhere" in the shape: not in the paper, stricter (--no-duplicate-anywhere)
    how_decoys: int = within(TEST_DECOYS, whole(0))  # not in the paper: unattached slots the how module sees
    # highlighted beside V_target at test time, as in its training (spsm/nn/how_decoys.py, the official code's 1);
    # 0: V_target alone
    wide_window: str = within("all", choice(*WIDE_WINDOWS))  # rule 3's margin of 100 "for parts involved in
    # symmetry" (supp. C): "all" widens it for every candidate once the target slots are involved in symmetry;
    # "symmetric" (the official code's reading) only for candidates that rank as symmetric (tiers 0-2 of symmetry.py)
    retrieval: str = within("what", choice("what", "random"))  # "random": Table 1's baseline, the what module
    # replaced by a uniform order over the bank (rule 2 then keeps the first with enough slots)
    consistent_edges: bool = within(False, FLAG)  # not in the paper: a multi-slot join takes the admissible
    # assignment that lays out best (consistency.py); --consistent-edges
    sibling_copies: bool = within(False, FLAG)  # not in the paper: the copies of a sibling's source symmetry
    # group (tier 0 of symmetry.py) are tried first even when their NLL lies beyond rule 3's margin; --sibling-copies
    # supp. C's thresholds (rules.py), the paper's numbers by default, settable for ablations
    where_continue_min: float = within(rules.WHERE_CONTINUE_MIN, number(0, 1))  # rule 1: p_continue below it,
    # nothing chosen: reject (a probability: above 1 every attempt stops)
    # rule 2: an edge below 1 / (max(|V|+1, |C|) + offset) rejects its candidate
    edge_threshold_offset: float = within(rules.EDGE_THRESHOLD_OFFSET, number(0))
    nll_margin: float = within(rules.NLL_MARGIN, number(0))  # rule 3: the NLL window above the best candidate ...
    nll_margin_symmetry: float = within(rules.NLL_MARGIN_SYMMETRY, number(0))  # ... where symmetry is involved
    max_parts: int = within(rules.MAX_PARTS, whole(1))  # rule 4: more parts than this rejects the graph

    def __post_init__(self):
        check_domains(self)
