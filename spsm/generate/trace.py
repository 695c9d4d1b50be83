"""What one generation attempt did, step by step, as plain data.

A ``Trace`` holds the start part, one ``StepTrace`` per where -> what -> how step, and how the
attempt ended.  Each step keeps the selected slots with their probabilities, the ranked candidates
that were looked at (with their NLL, symmetry tier and, when rejected, why), counts of rejections
by reason among all tried candidates, the chosen edges with their probabilities and the step's
outcome.  ``to_dict`` gives JSON-ready dictionaries (written beside each generated graph).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

TRACE_TRIED = 50
"""Candidates the how module scored that a step's trace keeps in full: the first 50 tried, and the
kept one (the rest are only counted in ``rejected``)."""

TRACE_TOP = 10
"""Never-scored candidates a step's trace also keeps: the best ``TRACE_TOP`` of the pool by NLL."""


@dataclass
class WherePick:
    slot: int  # slot id in G'
    p_next: float  # its p_next when chosen
    p_continue: float  # p_continue just before it was chosen


@dataclass
class CandidateTrace:
    order: int  # position in the (re-ranked) order the loop tried, 0 = first
    entry: int  # bank entry
    source: tuple  # (source shape, part index)
    label: str
    nll: float  # what module's l(X_C)
    tier: int  # symmetry tier (0 when symmetry plays no part)
    slots: int  # |C_target|
    evaluated: bool  # did the how module score it
    reason: str | None = None  # why it was rejected (rules.py), None if kept or not evaluated
    edge_probs: list = field(default_factory=list)  # probabilities of its chosen edges


@dataclass
class StepTrace:
    step: int
    parts_before: int
    where: list  # WherePick per selected slot
    p_continue_last: float | None  # p_continue after the last pick (None: no free slot was left)
    v_target: list  # selected slots, sorted
    symmetric: bool  # target slots involved in symmetry
    siblings: list  # bank entries of symmetric siblings already in G'
    margin: float  # rule 3 margin used
    pool: int  # bank entries that could be retrieved (after --no-duplicate)
    window: int  # of those, within the margin of the best (with sibling_copies, also the group copies beyond it)
    best_nll: float | None  # lowest NLL in the pool (None before retrieval)
    candidates: list = field(default_factory=list)  # CandidateTrace, in tried order, then the untried best
    tried: int = 0  # candidates rule 2 was applied to
    rejected: dict = field(default_factory=dict)  # reason -> count among tried candidates
    chosen: int | None = None  # bank entry attached
    edges: list = field(default_factory=list)  # (slot in G', new slot, probability)
    outcome: str = "attached"  # "attached" or an attempt rejection reason


@dataclass
class Trace:
    attempt: int
    seed: int
    start_entry: int
    start_source: tuple
    sample: bool
    steps: list = field(default_factory=list)
    end: str = ""  # "complete" or the reason the attempt was rejected
    accepted: bool = False
    num_parts: int = 0
    outlier_score: float | None = None  # OCSVM decision minus threshold (< 0: outlier)

    def to_dict(self) -> dict:
        return asdict(self)

    @property
    def reason(self) -> str | None:
        """Why the attempt was rejected, None if accepted."""
        return None if self.accepted else self.end
