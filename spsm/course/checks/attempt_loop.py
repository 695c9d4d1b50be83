"""Step exercise of notebook 06: the attempt loop (Sec. 5 "Generating New Slot Graphs at Test Time", supp. C).

One attempt starts from a random part of the bank, repeats the generation step until every slot is attached or a
step ends it, rejects a graph of more than ``max_parts`` parts (rule 4), and asks the OCSVM of its part count about
the complete graph.  The check replays MAP attempts of the shipped chair model (``model.run``'s attempts, the
symmetry re-ranking off as in the generation step's check) with the answer key's generation step inside the
student's loop, and compares the parts, their contacts and how the attempt ends.  Crafted cases put the loop on
each boundary: a graph of exactly ``max_parts`` parts, an OCSVM score of exactly 0, no OCSVM for the part count,
a where module that stops at the start of a step (rule 1).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from types import SimpleNamespace

import numpy as np

from .generation_tools import GenerationTools, chair_model, package_attempts
from .kinds import StepExercise
from .values import kind_of


@dataclass(frozen=True)
class AttemptCase:
    seed: int
    index: int
    why: str  # what the case separates, for the sentence
    options: dict = field(default_factory=dict)  # GenerationOptions changes (rule 4's limit)
    outlier: object = "model"  # "model": the OCSVM; a number or None: every complete graph gets that score
    stop_at_parts: int | None = None  # the where module answers p_continue 0.3 before a pick at this many parts


ATTEMPT_CASES = (
    AttemptCase(0, 0, "an 8-part chair the OCSVM accepts"),
    AttemptCase(0, 1, "an attempt that rule 3 ends at its last step"),
    AttemptCase(0, 11, "a complete chair the OCSVM rejects"),
    AttemptCase(1, 3, "a 7-part chair from another start"),
    AttemptCase(0, 4, "13 parts with max_parts = 13: not more than the limit, kept", {"max_parts": 13}),
    AttemptCase(0, 4, "13 parts with max_parts = 12: rule 4 rejects it at its last step", {"max_parts": 12}),
    AttemptCase(0, 0, "an OCSVM score of exactly 0: not an outlier", outlier=0.0),
    AttemptCase(0, 0, "a part count no training graph has: no OCSVM", outlier=None),
    AttemptCase(0, 14, "a where module that says stop before the first pick (rule 1)", stop_at_parts=3),
)
"""Attempts of the shipped chair model, (seed offset, attempt index) as ``model.run`` numbers them."""


class _FixedScore:
    """An OCSVM stand-in giving every graph the same decision value (a number, or None for no model)."""

    def __init__(self, value):
        self.value = value

    def decision(self, graph):
        return self.value


class _StopAt:
    """The model's scorer, but p_continue is 0.3 for a where query with nothing chosen on a graph of ``parts``."""

    def __init__(self, scorer, parts: int):
        self.scorer, self.parts = scorer, parts

    def answer(self, kind, queries):
        out = self.scorer.answer(kind, queries)
        if kind == "where":
            out = [
                (0.3, logits) if not q[1] and q[0].num_parts == self.parts else (p, logits)
                for q, (p, logits) in zip(queries, out)
            ]
        return out

    def where_scores(self, queries):
        return self.answer("where", queries)

    def __getattr__(self, name):
        return getattr(self.scorer, name)


def _case_model(model, case: AttemptCase):
    """The chair model with this case's OCSVM and where module (the bank and the other modules unchanged)."""
    if case.outlier == "model" and case.stop_at_parts is None:
        return model
    scorer = model.scorer if case.stop_at_parts is None else _StopAt(model.scorer, case.stop_at_parts)
    outliers = model.outliers if case.outlier == "model" else _FixedScore(case.outlier)
    return SimpleNamespace(
        bank=model.bank, outliers=outliers, sources=model.sources, approx=model.approx, scorer=scorer
    )


def _structure(builder) -> tuple[list[int], list[tuple[int, int]]]:
    """(the bank entry of every part in order, the sorted contacts between parts)."""
    graph = builder.graph()
    return [int(e) for e in builder.part_bank], sorted((int(a), int(b)) for a, b in graph.contacts)


def _difference(got, want, end_got, end_want) -> str | None:
    """The first way the student's attempt differs from spsm's, to end a sentence; None when it does not."""
    (parts, contacts), (want_parts, want_contacts) = got, want
    if not parts:
        return f"your graph has no part, spsm's starts from bank entry {want_parts[0]} (the rng's first draw)"
    if parts[0] != want_parts[0]:
        return f"your attempt starts from bank entry {parts[0]}, spsm's from {want_parts[0]} (the rng's first draw)"
    for k, (mine, theirs) in enumerate(zip(parts, want_parts)):
        if mine != theirs:
            return f"part {k} of your graph is bank entry {mine}, spsm's {theirs}"
    if len(parts) != len(want_parts):
        return f"your graph has {len(parts)} parts, spsm's {len(want_parts)} ({want_parts})"
    if contacts != want_contacts:
        return f"your graph's contacts are {contacts}, spsm's {want_contacts} (pairs of parts)"
    if end_got != end_want:
        return f"your attempt ends with {end_got!r} at {len(parts)} parts, spsm's with {end_want!r}"
    return None


def _replay_attempt_loop(answer, seed: int, say, step=None) -> bool:
    """Each case of ``ATTEMPT_CASES``: spsm's attempt and the student's ``attempt(tools, rng, step)`` from the same
    rng, the tools answering with the numbers spsm's attempt got; ``step``: the generation step inside (default:
    the answer key's)."""
    from ...generate.build import GraphBuilder
    from ...generate.loop import GenerationOptions
    from .answers import generation_step
    from .generation_step import GENERATION_OPTIONS

    ex_id = "attempt-loop"
    step = generation_step if step is None else step
    for case in ATTEMPT_CASES:
        model = _case_model(chair_model(), case)
        options = replace(GenerationOptions(**GENERATION_OPTIONS), **case.options)
        (result,), seen = package_attempts(model, seed + case.seed, [case.index], options)
        tools = GenerationTools(model, options, seen)
        where = f"attempt {case.index} of seed {seed + case.seed} ({case.why})"
        try:
            got = answer(tools, np.random.default_rng([seed + case.seed, case.index]), step)
        except Exception as exc:  # the student's code: report it, never raise
            say(f"{ex_id} — your loop raised {type(exc).__name__} on {where}: {exc}")
            return False
        if not (isinstance(got, tuple) and len(got) == 2 and isinstance(got[0], GraphBuilder)):
            say(
                f"{ex_id} — on {where} your loop returned {kind_of(got)}: return (graph, end), the graph that "
                "tools.new_graph() gave and the reason the attempt ended."
            )
            return False
        why = _difference(_structure(got[0]), _structure(result.builder), got[1], result.trace.end)
        if why is not None:
            say(f"{ex_id} — {where}: {why}.")
            return False
    say(f"{ex_id} — your loop grows and ends spsm's {len(ATTEMPT_CASES)} attempts as spsm's does.")
    return True


ATTEMPT_LOOP = StepExercise(
    "attempt-loop",
    "06",
    "attempt(tools, rng, step) -> (graph, end): one generation attempt (Sec. 5, supp. C) from a random bank part, "
    "step(tools, graph, free) until every slot is attached or a step ends it, rule 4 (tools.max_parts), then the "
    "OCSVM (tools.outlier_score); end is 'complete' for an accepted graph, else the reason (spsm.generate.rules)",
    "the start is the rng's first draw, rng.integers(tools.bank_size); a step's edges pair a target slot of G' with "
    "a slot index of the new clique; rule 4 rejects more than tools.max_parts parts, checked after each part is "
    "added; a complete graph is an outlier when its score is below 0, and unseen when there is no score.",
    _replay_attempt_loop,
)
