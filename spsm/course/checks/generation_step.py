"""Step exercise of notebook 06: one MAP generation step (where -> what -> how with rules 1-3 of supp. C),
replayed against the package's attempts: before each of their steps, the student's step is asked what to
attach and compared with what the package's step did; then crafted steps whose numbers sit on each rule's
boundary (``generation_boundaries.py``).
"""

from __future__ import annotations

import functools

import numpy as np

from .generation_boundaries import BOUNDARIES, FREE, CraftedTools
from .generation_tools import GenerationTools, chair_model, package_attempts
from .kinds import StepExercise
from .values import Refused, kind_of

# ------------------------------------------------------------------------------ 06: one generation step
GENERATION_ATTEMPTS = ((0, 7), (0, 1), (2, 7), (71, 0), (11, 2))
"""Seeded MAP attempts of the shipped chair model the check replays, as (seed offset, attempt index): with the
check's default seed they include a join of five slots whose best edges are not the row-wise best ones
(attempt 7 of seed 0), steps that rule 3 ends (attempts 1 of seed 0, 7 of seed 2: a candidate beyond the margin
would pass rule 2; 2 of seed 11: a candidate with fewer slots than targets would), and a kept two-slot join whose
weaker edge lies between 1 / (2 + 1.5) and 1 / (2 + 0.5) (attempt 0 of seed 71)."""

GENERATION_OPTIONS = {"symmetry": False}
"""The check's ``GenerationOptions``: no symmetry re-ranking (Sec. 5), so rule 3's window is the plain margin of 60
and one ranked list (no tiers); ``how_decoys`` keeps its default (the tools highlight the same decoys)."""


def _step_outcome(step, num_slots: int):
    """What the package's step did: (V_target, entry, sorted (target slot, clique slot) edges), or why it ended."""
    from ...generate import rules

    if step.chosen is None:
        return step.outcome if step.outcome != "attached" else rules.ALL_CANDIDATES_REJECTED
    edges = sorted((int(a), int(b) - num_slots) for a, b, _ in step.edges)
    return [int(v) for v in step.v_target], int(step.chosen), edges


def _as_step(got):
    """The student's answer as (V_target sorted, entry, sorted edges) or a reason string; raises Refused."""
    if isinstance(got, str):
        return got
    try:
        v, entry, edges = got
        v = sorted(int(x) for x in np.asarray(v).reshape(-1))
        entry = int(np.asarray(entry).reshape(()))
        edges = sorted((int(a), int(b)) for a, b in (np.asarray(edges).reshape(-1, 2) if len(edges) else []))
    except (TypeError, ValueError) as exc:
        raise Refused(
            f"{kind_of(got)}: return (V_target, chosen bank entry, [(target slot, clique slot), ...]) or the reason "
            f"string ({type(exc).__name__}: {exc})"
        ) from None
    return v, entry, edges


def _step_difference(got, want, nll) -> str | None:
    """None when the student's step did what the package's did, else the first difference, to end a sentence.
    ``nll``: a function giving the NLL of a bank entry at this step (for the sentence)."""
    if got == want:
        return None
    if isinstance(want, str):
        theirs = f"spsm's ends the attempt: {want!r}"
        return (
            f"your step ends with {got!r}, {theirs}"
            if isinstance(got, str)
            else f"yours attaches entry {got[1]}, {theirs}"
        )
    if isinstance(got, str):
        return f"your step ends with {got!r}, spsm's attaches entry {want[1]} at V_target {want[0]}"
    if got[0] != want[0]:
        return f"your V_target is {got[0]}, spsm's {want[0]}"
    if got[1] != want[1]:
        mine, theirs = nll(got[1]), nll(want[1])
        tie = " (the same NLL: ties are tried in bank order, a stable sort)" if mine == theirs else ""
        return (
            f"at V_target {want[0]} your step attaches entry {got[1]} (NLL {mine:.1f}), "
            f"spsm's entry {want[1]} (NLL {theirs:.1f}){tie}"
        )
    return f"entry {want[1]} joins with your edges {got[2]}, spsm's {want[2]} (target slot, clique slot)"


def _entry_nll(tools, graph, v_target, entry) -> float:
    """The what module's NLL l(X_C) of one bank entry at a step (supp. B), NaN for an entry not in the bank."""
    nll = tools.what(graph, v_target)
    return float(nll[entry]) if 0 <= entry < len(nll) else float("nan")


def _replay_generation_step(answer, seed: int, say) -> bool:
    """Replay the attempts of ``GENERATION_ATTEMPTS``: before each of their steps, G' rebuilt from the trace, the
    student's MAP step (Sec. 5, rules 1-3 of supp. C) compared with what the package's step did."""
    from ...generate.loop import GenerationOptions
    from ...generate.replay import builder_before

    ex_id = "generation-step"
    model = chair_model()
    options = GenerationOptions(**GENERATION_OPTIONS)
    steps, widest = 0, None
    for offset, index in GENERATION_ATTEMPTS:
        (result,), seen = package_attempts(model, seed + offset, [index], options)
        tools = GenerationTools(model, options, seen)
        where = f"attempt {index} of seed {seed + offset}"
        for k, step in enumerate(result.trace.steps):
            builder = builder_before(result.trace, model.bank, k)
            graph, free = builder.graph(), [int(f) for f in builder.unattached()]
            widest = graph if widest is None or graph.num_slots > widest.num_slots else widest
            want = _step_outcome(step, graph.num_slots)
            try:
                got = answer(tools, graph, list(free))
            except Exception as exc:  # the student's code: report it, never raise
                say(f"{ex_id} — your step raised {type(exc).__name__} at {where}, step {k}: {exc}")
                return False
            try:
                got = _as_step(got)
            except Refused as refused:
                say(f"{ex_id} — at {where}, step {k}, your step returned {refused}.")
                return False
            why = _step_difference(got, want, functools.partial(_entry_nll, tools, graph, step.v_target))
            if why is not None:
                say(f"{ex_id} — {where}, step {k}: {why}.")
                return False
            steps += 1
    if not _boundaries_hold(answer, widest, say):
        return False
    say(
        f"{ex_id} — your step makes spsm's choices at all {steps} steps of {len(GENERATION_ATTEMPTS)} attempts and "
        f"on the {len(BOUNDARIES)} crafted steps at the rules' boundaries."
    )
    return True


def _boundaries_hold(answer, graph, say) -> bool:
    """The student's step on each crafted step of ``BOUNDARIES`` (a real G' of the replay, crafted numbers)."""
    for case in BOUNDARIES:
        where = f"the crafted step of {case.name}"
        tools = CraftedTools(case, graph.num_slots)
        try:
            got = _as_step(answer(tools, graph, list(FREE)))
        except Refused as refused:
            say(f"generation-step — on {where}, your step returned {refused}.")
            return False
        except Exception as exc:  # the student's code: report it, never raise
            say(f"generation-step — your step raised {type(exc).__name__} on {where}: {exc}")
            return False
        nll = np.asarray(case.nll, dtype=float)
        why = _step_difference(got, case.want, lambda e, nll=nll: float(nll[e]) if 0 <= e < len(nll) else np.nan)
        if why is not None:
            say(f"generation-step — on {where}: {why}.")
            return False
    return True


GENERATION_STEP = StepExercise(
    "generation-step",
    "06",
    "generation_step(tools, graph, free) -> (V_target, chosen bank entry, [(target slot, clique slot), ...]) "
    "or the reason the attempt ends: one MAP where -> what -> how step with rules 1-3 (Sec. 5, supp. C). graph is "
    "G', a SlotGraph; free the list of its unattached slot ids (ints). tools.where(graph, chosen) returns "
    "(p_continue, a float; the f_next logits, a numpy array over all slots of graph) with the slot ids chosen so far "
    "highlighted; tools.what(graph, v_target) the NLL of every bank entry (a numpy array); tools.how(graph, "
    "v_target, entry) the (|V_target|, |C|) numpy array of edge probabilities; tools.num_slots(entry) |C|, an int. "
    "V_target is sorted slot ids, the edges pair a slot id of V_target with a slot index 0 .. |C| - 1 of the "
    "entry's clique; the reasons are spsm.generate.rules.WHERE_STOP and ALL_CANDIDATES_REJECTED",
    "Where: call tools.where(graph, chosen) and pick the free slot with the largest logit until p_continue "
    "< 0.5 (rule 1, rules.WHERE_STOP, only while nothing is chosen) or no free slot is left. What: "
    "nll = tools.what(graph, v) for sorted v; try the entries with nll <= nll.min() + 60 in NLL order "
    "(ties in bank order). How: skip an entry with fewer slots than targets; a 1x1 join needs no how query "
    "(p = [[1]]); else p = tools.how(graph, v, entry) and pairs = one_to_one(p); keep the first entry whose "
    "chosen edges all reach 1 / (max(|v| + 1, |C|) + 0.5); none: rules.ALL_CANDIDATES_REJECTED (rule 3).",
    _replay_generation_step,
)
