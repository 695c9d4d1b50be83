"""One generation attempt (Sec. 5 "Generating New Slot Graphs at Test Time", supp. C).

Start from one part clique of the bank; then, until every slot is attached to exactly one slot of
another part, ask

    where  which unattached slots V_target of G' the next part attaches to   p(V_target | G')
    what   which bank clique C_target to attach                              p(C_target | G', V_target)
    how    which slot of C_target each target slot joins                     p(E_target | G', V_target, C_target)

and apply supplement C's rejection rules (``rules.py``) on the way, the symmetry re-ranking
(``symmetry.py``) and, once complete, the OCSVM outlier test (``outliers.py``).

MAP by default.  With ``sample=True`` every module is sampled instead: p_continue as a coin,
p_next as a categorical, the what module's candidates from softmax(-NLL) over the NLL window (by
the Gumbel-top-k trick, so that the rejection rules still walk one ranked list), and the how
module's edges one target slot at a time from the normalised edge probabilities.

The attempt is a Python generator: it yields ``(kind, query)`` for the modules ("where", "what",
"how") and receives the answer, so that ``driver.py`` can answer many attempts' queries in one
batch.  ``run_attempt`` drives a single attempt directly.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..nn.how import one_to_one
from . import rules
from .build import GraphBuilder
from .consistency import consistent_assignment
from .options import GenerationOptions
from .symmetry import TIER_OTHER, TIER_SIBLING_GROUP, ApproxSymmetry, group_tiers, targets_and_siblings
from .trace import TRACE_TOP, TRACE_TRIED, CandidateTrace, StepTrace, Trace, WherePick

if TYPE_CHECKING:
    from ..slots.graph import SlotGraph

HOW_CHUNK = 16
"""Not in the paper: candidates the how module scores in its first query of a step (MAP usually keeps
the first); each further query of the same step scores twice as many, up to ``HOW_CHUNK_MAX``."""
HOW_CHUNK_MAX = 512


@dataclass
class AttemptResult:
    graph: SlotGraph  # partial or complete, point-free
    builder: GraphBuilder  # provenance of every part and slot
    trace: Trace

    @property
    def accepted(self) -> bool:
        return self.trace.accepted


def _softmax(z: np.ndarray) -> np.ndarray:
    z = np.asarray(z, float) - np.max(z)
    e = np.exp(z)
    return e / e.sum()


def assign_edges(p: np.ndarray, rng: np.random.Generator | None):
    """Pairs (row, column) joining each target slot (row) to a distinct clique slot (column).

    MAP: the one-to-one assignment maximising the summed log probability (``HowModule.attach``).
    Sampling: target slots in a random order, each drawing a free clique slot in proportion to p.
    """
    if rng is None:
        if p.shape[0] == 1:  # one target slot: its most probable partner
            return [(0, int(np.argmax(p[0])))]
        return one_to_one(p)
    free = list(range(p.shape[1]))
    pairs = []
    for r in rng.permutation(p.shape[0]):
        w = np.clip(p[r, free], 1e-12, None)
        c = free[int(rng.choice(len(free), p=w / w.sum()))]
        pairs.append((int(r), c))
        free.remove(c)
    return sorted(pairs)


def select_where(graph, free, sample_rng, picks: list, continue_min: float = rules.WHERE_CONTINUE_MIN):
    """Where to attach (Sec. 5), a sub-generator: returns (V_target, last p_continue) or None (rule 1).

    ``picks`` receives a ``WherePick`` per selected slot.
    """
    chosen: list[int] = []
    while True:
        p_cont, logits = yield "where", (graph, list(chosen))
        if not chosen:
            if rules.where_rejects(p_cont, continue_min):  # rule 1: nothing selected and p_continue < 0.5
                return None, p_cont
        elif (sample_rng.random() >= p_cont) if sample_rng is not None else p_cont < rules.WHERE_CONTINUE_MIN:
            return chosen, p_cont
        cand = [int(f) for f in free if f not in chosen]
        probs = _softmax(logits[cand])
        k = int(sample_rng.choice(len(cand), p=probs)) if sample_rng is not None else int(np.argmax(probs))
        chosen.append(cand[k])
        picks.append(WherePick(cand[k], float(probs[k]), float(p_cont)))
        if len(chosen) == len(free):  # nothing left to choose: no need to ask again
            return chosen, None


class Attempt:
    """The state one attempt needs besides its graph: bank, outlier model, geometry, options."""

    def __init__(self, bank, outliers, points_of, options: GenerationOptions, approx: ApproxSymmetry | None = None):
        self.bank, self.outliers, self.options = bank, outliers, options
        self.approx = approx or ApproxSymmetry(bank, points_of)

    # -- the loop --------------------------------------------------------------------------------
    def run(self, rng: np.random.Generator, start: int | None, attempt: int = 0, seed: int = 0, name: str = ""):
        """The generator of one attempt; its return value is an ``AttemptResult``."""
        bank, opts = self.bank, self.options
        sample_rng = rng if opts.sample else None
        start = int(rng.integers(len(bank))) if start is None else int(start)
        builder = GraphBuilder(name or f"generated-{seed}-{attempt}")
        builder.add_part(start, bank.cliques[start])
        trace = Trace(attempt, seed, start, bank.source(start), opts.sample)
        while not builder.complete():
            graph = builder.graph()
            free = builder.unattached()
            picks: list = []
            v_target, p_last = yield from select_where(graph, free, sample_rng, picks, opts.where_continue_min)
            step = StepTrace(
                len(trace.steps),
                builder.num_parts,
                picks,
                None if p_last is None else float(p_last),
                [] if v_target is None else sorted(v_target),
                False,
                [],
                0.0,
                0,
                0,
                None,
            )
            trace.steps.append(step)
            if v_target is None:
                return self._end(builder, trace, rules.WHERE_STOP, step)
            v = np.array(sorted(v_target), np.int64)
            if opts.retrieval == "random":
                # uniform scores in [0, 1): every clique within any margin, in a uniformly random order
                nll = rng.random(len(bank))
            else:
                nll = yield "what", (graph, v)
            found = yield from self._retrieve(builder, graph, v, nll, step, rng)
            if found is None:
                return self._end(builder, trace, step.outcome, step)
            entry, pairs, probs = found
            new = builder.add_part(entry, bank.cliques[entry])
            for (r, c), p in zip(pairs, probs):
                builder.connect(v[r], new[c])
                step.edges.append((int(v[r]), int(new[c]), float(p)))
            step.chosen = int(entry)
            if rules.too_many_parts(builder.num_parts, opts.max_parts):  # rule 4
                step.outcome = rules.TOO_MANY_PARTS
                return self._end(builder, trace, rules.TOO_MANY_PARTS, step)
        graph = builder.graph()
        score = self.outliers.decision(graph)
        trace.outlier_score = score
        if score is None:
            return self._end(builder, trace, rules.UNSEEN_SIZE)
        if score < 0:
            return self._end(builder, trace, rules.OUTLIER)
        trace.accepted = True
        return self._end(builder, trace, "complete")

    def _end(self, builder, trace, end: str, step: StepTrace | None = None) -> AttemptResult:
        if step is not None:
            step.outcome = end
        trace.end = end
        trace.num_parts = builder.num_parts
        return AttemptResult(builder.graph(), builder, trace)

    # -- what (+ how, to apply rules 2 and 3) ----------------------------------------------------
    def _retrieve(self, builder, graph, v, nll, step: StepTrace, rng):
        """A sub-generator: the first candidate in ranked order that rule 2 keeps, within the rule-3
        window, as (entry, edge pairs, their probabilities); None (``step.outcome`` says why) if none."""
        bank, opts = self.bank, self.options
        pool = banned_sources_removed(np.arange(len(bank)), bank, builder, v, opts)
        step.pool = len(pool)
        if not len(pool):
            step.outcome = rules.NO_CANDIDATES
            return None
        use_symmetry = opts.symmetry and opts.retrieval == "what"  # the random baseline re-ranks nothing
        symmetric, siblings = targets_and_siblings(builder, bank, v) if use_symmetry else (False, set())
        step.symmetric, step.siblings = symmetric, sorted(int(s) for s in siblings)
        step.margin = rules.nll_margin(symmetric, opts.nll_margin, opts.nll_margin_symmetry)
        window = pool[rules.within_margin(nll[pool], step.margin)]
        step.best_nll = float(nll[pool].min())
        if symmetric and siblings and opts.sibling_copies:
            # a group as one source made it (legs of one length), wherever the what module ranks its copies
            outside = np.setdiff1d(pool, window)
            tier = group_tiers(outside, bank, siblings, builder.part_bank)
            window = np.concatenate([window, outside[tier == TIER_SIBLING_GROUP]])
        # ranking key: the NLL (MAP), or the NLL minus Gumbel noise (a sample from softmax(-NLL))
        key = nll[window] - (rng.gumbel(size=len(window)) if opts.sample else 0.0)
        window = window[np.argsort(key, kind="stable")]
        tiers = group_tiers(window, bank, siblings, builder.part_bank) if symmetric else np.zeros(len(window), np.int64)
        # the official code's reading of rule 3: beyond the plain margin of 60, symmetric candidates only
        narrow = symmetric and opts.wide_window == "symmetric"
        if narrow:
            other = tiers == TIER_OTHER
            if siblings and other.any():
                tiers[other] = self.approx.tiers(window[other], siblings)
            keep = rules.kept_by_symmetric_window(nll[window], step.best_nll, tiers < TIER_OTHER, opts.nll_margin)
            window, tiers = window[keep], tiers[keep]
        step.window = len(window)
        order = np.argsort(tiers, kind="stable")
        window, tiers = window[order], tiers[order]
        head = tiers < TIER_OTHER
        tier_of = dict(zip(window.tolist(), tiers.tolist()))
        found = yield from self._try(graph, v, nll, window[head], tier_of, step, rng)
        if found is None and (~head).any():
            rest = window[~head]
            if symmetric and siblings and not narrow:  # narrow windows have their tiers already
                t = self.approx.tiers(rest, siblings)
                rest = rest[np.argsort(t, kind="stable")]
                tier_of.update(zip(rest.tolist(), np.sort(t, kind="stable").tolist()))
            found = yield from self._try(graph, v, nll, rest, tier_of, step, rng)
        # the best few of the window that were never evaluated, for the trace
        tried = {c.entry for c in step.candidates if c.evaluated}
        for e in pool[np.argsort(nll[pool], kind="stable")][:TRACE_TOP]:
            if int(e) not in tried:
                step.candidates.append(self._candidate(-1, int(e), nll, tier_of.get(int(e), TIER_OTHER), False))
        if found is None:
            step.outcome = rules.ALL_CANDIDATES_REJECTED
        return found

    def _candidate(self, order, entry, nll, tier, evaluated) -> CandidateTrace:
        bank = self.bank
        return CandidateTrace(
            order,
            entry,
            bank.source(entry),
            bank.cliques[entry].part_labels[0],
            float(nll[entry]),
            int(tier),
            int(bank.num_slots[entry]),
            evaluated,
        )

    def _try(self, graph, v, nll, seq, tier_of, step: StepTrace, rng):
        """Rule 2 on candidates in order, in growing chunks per how query; the first kept one, or None."""
        bank = self.bank
        sample_rng = rng if self.options.sample else None
        s, size = 0, HOW_CHUNK
        while s < len(seq):
            chunk = [int(c) for c in seq[s : s + size]]
            s, size = s + size, min(2 * size, HOW_CHUNK_MAX)
            # the how module is skipped when both sides have one slot: they must connect (Sec. 5)
            ask = [
                c
                for c in chunk
                if not rules.too_few_slots(len(v), bank.num_slots[c]) and not (len(v) == 1 and bank.num_slots[c] == 1)
            ]
            # a decoy count only when there is one: the how query stays (G', V_target, candidates) otherwise
            query = (graph, v, ask, self.options.how_decoys) if self.options.how_decoys else (graph, v, ask)
            matrices = dict(zip(ask, (yield "how", query))) if ask else {}
            for c in chunk:
                n_c = int(bank.num_slots[c])
                pairs, probs = [], []
                if rules.too_few_slots(len(v), n_c):
                    reason = rules.FEWER_SLOTS
                else:
                    p = matrices.get(c, np.ones((1, 1)))
                    pairs = assign_edges(p, sample_rng)
                    probs = [float(p[r, k]) for r, k in pairs]
                    reason = rules.candidate_rejection(len(v), n_c, probs, self.options.edge_threshold_offset)
                    if reason is None and self.options.consistent_edges:
                        pairs = consistent_assignment(
                            graph,
                            v,
                            bank.cliques[c],
                            p,
                            pairs,
                            rules.edge_threshold(len(v), n_c, self.options.edge_threshold_offset),
                        )
                        probs = [float(p[r, k]) for r, k in pairs]
                if reason is None or len(step.candidates) < TRACE_TRIED:
                    cand = self._candidate(step.tried, c, nll, tier_of.get(c, 0), True)
                    cand.reason, cand.edge_probs = reason, probs
                    step.candidates.append(cand)
                step.tried += 1
                if reason is not None:
                    step.rejected[reason] = step.rejected.get(reason, 0) + 1
                    continue
                return c, pairs, probs
        return None


def banned_sources_removed(pool: np.ndarray, bank, builder, v_target, opts: GenerationOptions) -> np.ndarray:
    """The bank entries of ``pool`` that ``--no-duplicate`` allows (all of them when duplicates are on).

    Fig. 8d: "no parts coming from the same source shape can be attached together", so a candidate
    may not come from the source shape of a part that owns a target slot (``duplicate_scope="attached"``);
    ``"anywhere"`` (not in the paper) bans the source shapes of every part already in G'."""
    if opts.duplicates:
        return pool
    entries = builder.part_bank  # the bank entry of every part in G'
    if opts.duplicate_scope == "attached":  # ... or of the parts that own a target slot
        slot_part = np.asarray(builder._slot_part)
        entries = [builder.part_bank[p] for p in np.unique(slot_part[np.asarray(v_target, np.int64)])]
    banned = np.unique(bank.graph_of[np.asarray(entries, np.int64)])
    return pool[~np.isin(bank.graph_of[pool], banned)]


def run_attempt(scorer, attempt: Attempt, rng, start=None, index: int = 0, seed: int = 0, name: str = ""):
    """Drive one attempt with ``scorer`` answering its queries one at a time."""
    gen = attempt.run(rng, start, index, seed, name)
    answer = None
    try:
        while True:
            kind, query = gen.send(answer)
            answer = scorer.answer(kind, [query])[0]
    except StopIteration as stop:
        return stop.value
