"""One step of a generation trace with other rule constants: supp. C's rules 2 and 3 applied again.

The loop (``loop.py``) walks the what module's ranked candidates within the NLL margin of the best
(rule 3's window: 60, or 100 with symmetry) and keeps the first one whose how-module edges all pass
rule 2 (an edge probability of at least 1 / (max(|V_target| + 1, |C_target|) + 0.5)); when none
passes, rule 3 rejects the partial graph.  A trace keeps only the first candidates it tried, so

    cands = step_candidates(model, trace, k)       # G' before step k, scored once more
    outcome = reapply_rules(cands, margin=30.0, threshold_factor=0.5)

re-scores step ``k`` once (the what module's NLL of every bank clique, the how module's edges of
every clique within ``reach`` of the best, in the loop's order, symmetry tiers included) and then
re-applies the rules for any margin and any factor on rule 2's threshold without touching the
networks again.  At the step's own margin and factor 1 the outcome is the trace's
(``tests/test_rescore.py``).  The factor is not in the paper: it scales supp. C's threshold
(1 = the paper's).  MAP traces only: a sampled step's order depends on the Gumbel noise it drew.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import torch

from ..errors import SpsmError
from . import rules
from .loop import HOW_CHUNK_MAX, GenerationOptions, assign_edges, banned_sources_removed
from .replay import builder_before
from .symmetry import TIER_OTHER, group_tiers, targets_and_siblings

REACH = 300.0
"""Not in the paper: how far above the best NLL a step's candidates are scored (the largest margin
``reapply_rules`` can be asked for)."""

KEPT, OUTSIDE, NOT_TRIED = "kept", "outside-margin", "not-tried"
"""Verdicts of ``reapply_rules`` besides rule 2's reasons (``rules.FEWER_SLOTS``, ``rules.WEAK_EDGE``)."""


@dataclass
class RankedCandidate:
    """One bank clique as the loop would try it at this step."""

    entry: int  # bank entry
    label: str
    nll: float  # the what module's l(X_C)
    tier: int  # symmetry tier (0 when symmetry plays no part)
    slots: int  # |C_target|
    edge_probs: list  # probabilities of its MAP edges (empty when |V_target| > |C_target|)

    def threshold(self, num_targets: int, factor: float = 1.0) -> float:
        """Rule 2's edge threshold for this candidate, times ``factor``."""
        return float(factor) * rules.edge_threshold(num_targets, self.slots)

    def weakest(self) -> float | None:
        """Its weakest edge probability (None when rule 2 rejects it for too few slots)."""
        return min(self.edge_probs) if self.edge_probs else None


@dataclass
class StepCandidates:
    """Step ``step`` of a trace, scored again: every bank clique within ``reach`` of the best NLL, in the
    order the loop tries them (symmetry tier, then NLL)."""

    step: int
    num_targets: int  # |V_target|
    symmetric: bool
    margin: float  # the margin the loop used (rules.nll_margin)
    best_nll: float
    pool: int  # bank entries that could be retrieved
    reach: float
    candidates: list = field(default_factory=list)  # RankedCandidate, in tried order


@dataclass
class RuleOutcome:
    """Rules 2 and 3 at one margin and one threshold factor, for the candidates of a ``StepCandidates``."""

    margin: float
    threshold_factor: float
    verdicts: list  # per candidate: KEPT, rules.FEWER_SLOTS, rules.WEAK_EDGE, NOT_TRIED or OUTSIDE
    window: int  # candidates within the margin of the best
    tried: int  # candidates rule 2 was applied to
    kept: int | None  # index into the candidates of the one attached, None if none
    rejected: dict = field(default_factory=dict)  # rule 2 reason -> count among the tried

    @property
    def rule3(self) -> bool:
        """Rule 3 fires: every candidate within the margin was rejected by rule 2."""
        return self.kept is None


def candidate_verdict(cand: RankedCandidate, num_targets: int, factor: float = 1.0) -> str | None:
    """Rule 2 (supp. C) with its threshold times ``factor``: the reason it rejects ``cand``, or None.

    With ``factor=1`` this is ``rules.candidate_rejection``."""
    if rules.too_few_slots(num_targets, cand.slots):
        return rules.FEWER_SLOTS
    threshold = cand.threshold(num_targets, factor)
    if any(float(p) < threshold for p in cand.edge_probs):
        return rules.WEAK_EDGE
    return None


def reapply_rules(cands: StepCandidates, margin: float | None = None, threshold_factor: float = 1.0) -> RuleOutcome:
    """Rules 2 and 3 (supp. C) on a scored step: walk the candidates within ``margin`` (default: the
    step's own, 60 or 100) of the best NLL in order, keep the first that rule 2 with its threshold
    times ``threshold_factor`` lets through; the rest of the window is "not tried"."""
    margin = cands.margin if margin is None else float(margin)
    factor = float(threshold_factor)
    if not np.isfinite(margin) or margin < 0:
        raise ValueError(f"the NLL margin must be a number >= 0, got {margin!r}.")
    if margin > cands.reach + 1e-9:
        raise ValueError(
            f"margin {margin:g} is beyond the {cands.reach:g} this step was scored to; "
            f"score it again with step_candidates(..., reach={margin:g})."
        )
    if not np.isfinite(factor) or factor < 0:
        raise ValueError(f"the threshold factor must be a number >= 0, got {threshold_factor!r}.")
    verdicts, kept, tried, window, rejected = [], None, 0, 0, {}
    for k, c in enumerate(cands.candidates):
        if c.nll > cands.best_nll + margin:  # rules.within_margin
            verdicts.append(OUTSIDE)
            continue
        window += 1
        if kept is not None:
            verdicts.append(NOT_TRIED)
            continue
        tried += 1
        reason = candidate_verdict(c, cands.num_targets, factor)
        if reason is None:
            kept = k
            verdicts.append(KEPT)
        else:
            rejected[reason] = rejected.get(reason, 0) + 1
            verdicts.append(reason)
    return RuleOutcome(margin, factor, verdicts, window, tried, kept, rejected)


def step_candidates(
    model, trace, step: int, reach: float = REACH, options: GenerationOptions | None = None
) -> StepCandidates:
    """Score step ``step`` of a MAP ``trace`` of ``model`` again (``model.load_pretrained(...)``): G'
    before the step is rebuilt from the trace (``replay``), the what module scores every bank clique,
    the how module every clique within ``reach`` of the best (as many as that takes), and the order
    is the loop's: symmetry tier first (Sec. 5), then NLL.  ``options``: the generation's options
    (``symmetry``, ``duplicates``, ``duplicate_scope``, ``wide_window``, ``how_decoys``); default
    ``GenerationOptions()``, what ``model.run`` uses."""
    opts = options or GenerationOptions()
    if trace.sample or opts.sample:
        raise SpsmError("step_candidates replays MAP steps only: a sampled step's order depends on its Gumbel noise.")
    if opts.retrieval != "what":
        raise SpsmError("step_candidates scores with the what module; retrieval='random' has no NLL to re-rank.")
    if opts.sibling_copies:
        raise SpsmError(
            "step_candidates re-applies rule 3's margin as the paper does; sibling_copies=True tries candidates "
            "beyond it, which the re-scored window does not model."
        )
    if not 0 <= int(step) < len(trace.steps):
        raise SpsmError(f"the trace has steps 0 to {len(trace.steps) - 1}, not {step}.")
    st = trace.steps[int(step)]
    if not st.v_target:
        raise SpsmError(f"step {step} chose no target slots (rule 1 ended the attempt there): nothing was retrieved.")
    reach = float(reach)
    if not np.isfinite(reach) or reach < 0:
        raise ValueError(f"reach must be a number >= 0, got {reach!r}.")
    bank = model.bank
    entries = [trace.start_entry] + [s.chosen for s in trace.steps[: int(step)] if s.chosen is not None]
    if any(not 0 <= int(e) < len(bank) for e in entries):
        raise SpsmError(
            f"the trace names bank entries up to {max(entries)}, the model's bank has {len(bank)}; "
            "is this the model the trace came from?"
        )
    builder = builder_before(trace, bank, int(step))
    graph, v = builder.graph(), np.asarray(st.v_target, np.int64)
    with torch.inference_mode():
        nll = model.scorer.what_nll([(graph, v)])[0]
    pool = banned_sources_removed(np.arange(len(bank)), bank, builder, v, opts)
    if not len(pool):
        raise SpsmError(f"step {step} had no bank entry to retrieve (no-duplicate emptied the bank).")
    best = float(nll[pool].min())
    for c in st.candidates:  # the trace's own NLLs: is this the model the trace came from?
        if abs(float(nll[c.entry]) - c.nll) > 1e-3 * max(1.0, abs(c.nll)):
            raise SpsmError(
                f"step {step}: bank entry {c.entry} scores l = {float(nll[c.entry]):.3f} now and {c.nll:.3f} in "
                "the trace; is this the model (and bank) the trace came from?"
            )
    symmetric, siblings = targets_and_siblings(builder, bank, v) if opts.symmetry else (False, set())
    within = pool[nll[pool] <= best + reach]
    within = within[np.argsort(nll[within], kind="stable")]
    tiers = group_tiers(within, bank, siblings, builder.part_bank) if symmetric else np.zeros(len(within), np.int64)
    rest = tiers >= TIER_OTHER
    if symmetric and siblings and rest.any():  # tier (b), approximate symmetry by chamfer distance
        tiers[rest] = model.approx.tiers(within[rest], siblings)
    order = np.argsort(tiers, kind="stable")
    within, tiers = within[order], tiers[order]
    if symmetric and opts.wide_window == "symmetric":  # beyond 60, the loop tries symmetric candidates only
        keep = rules.kept_by_symmetric_window(nll[within], best, tiers < TIER_OTHER)
        within, tiers = within[keep], tiers[keep]
    probs = _edge_probs(model, graph, v, within, opts)
    candidates = [
        RankedCandidate(
            int(e), bank.cliques[e].part_labels[0], float(nll[e]), int(t), int(bank.num_slots[e]), probs[int(e)]
        )
        for e, t in zip(within, tiers)
    ]
    margin = rules.nll_margin(symmetric)
    return StepCandidates(int(step), len(v), bool(symmetric), margin, best, len(pool), reach, candidates)


def _edge_probs(model, graph, v, entries, opts: GenerationOptions) -> dict:
    """entry -> probabilities of its MAP edges (``loop.assign_edges``), as the loop computes them."""
    bank, out = model.bank, {}
    ask = []
    for e in map(int, entries):
        if rules.too_few_slots(len(v), bank.num_slots[e]):
            out[e] = []
        elif len(v) == 1 and bank.num_slots[e] == 1:  # the loop skips the how module: they must connect
            out[e] = [1.0]
        else:
            ask.append(e)
    with torch.inference_mode():
        for k in range(0, len(ask), HOW_CHUNK_MAX):
            chunk = ask[k : k + HOW_CHUNK_MAX]
            for e, p in zip(chunk, model.scorer.how_probs([(graph, v, chunk, opts.how_decoys)])[0]):
                out[e] = [float(p[r, c]) for r, c in assign_edges(p, None)]
    return out
