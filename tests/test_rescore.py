"""Rules 2 and 3 (supp. C) re-applied to one scored generation step (``spsm.generate.rescore``) and the
sliders of notebook 06 over it (``spsm.viz.widgets.explore_rules``)."""

from __future__ import annotations

import functools

import numpy as np
import pytest

import spsm
from spsm.errors import SpsmError
from spsm.generate import rules
from spsm.generate.loop import GenerationOptions
from spsm.generate.rescore import (
    KEPT,
    NOT_TRIED,
    OUTSIDE,
    RankedCandidate,
    StepCandidates,
    candidate_verdict,
    reapply_rules,
    step_candidates,
)


@functools.cache
def _run(**options):
    model = spsm.load_pretrained("table")
    return model, model.run(n=4, seed=0, assemble=False, **options)


@functools.cache
def _rule3_step():
    """The last step of the run's first attempt that rule 3 ended (notebook 06, section 3)."""
    model, report = _run()
    trace = next(t for t in report.rejected_traces if t.end == rules.ALL_CANDIDATES_REJECTED)
    return trace, step_candidates(model, trace, len(trace.steps) - 1)


def _toy(nlls, slots, probs, num_targets=2, margin=60.0) -> StepCandidates:
    cands = [RankedCandidate(k, "part", float(n), 0, s, list(p)) for k, (n, s, p) in enumerate(zip(nlls, slots, probs))]
    return StepCandidates(0, num_targets, False, margin, float(min(nlls)), len(cands), 300.0, cands)


@pytest.mark.parametrize("options", [{}, {"wide_window": "symmetric", "how_decoys": 1}])
def test_at_the_steps_own_constants_every_step_of_a_run_comes_out_as_the_trace_says(options):
    model, report = _run(**options)
    traces = [s.trace for s in report.shapes] + report.rejected_traces
    checked = 0
    for trace in traces:
        for k, st in enumerate(trace.steps):
            if not st.v_target:
                continue
            cands = step_candidates(model, trace, k, options=GenerationOptions(**options))
            o = reapply_rules(cands)
            kept = None if o.kept is None else cands.candidates[o.kept].entry
            assert (kept, o.tried, o.rejected, o.window) == (st.chosen, st.tried, st.rejected, st.window), (trace, k)
            assert cands.margin == st.margin and cands.best_nll == pytest.approx(
                st.best_nll, rel=1e-5
            )  # batched or not: float order
            checked += 1
    assert checked >= 10 and any(t.end == rules.ALL_CANDIDATES_REJECTED for t in report.rejected_traces)


def test_the_candidates_come_in_the_loops_order_and_the_traces_first_ones_match():
    trace, cands = _rule3_step()
    st = trace.steps[-1]
    tried = [c for c in st.candidates if c.evaluated]
    assert [c.entry for c in cands.candidates[: len(tried)]] == [c.entry for c in tried]
    for c, t in zip(cands.candidates, tried):
        assert c.edge_probs == pytest.approx(t.edge_probs, rel=1e-4) and c.tier == t.tier and c.slots == t.slots
    keys = [(c.tier, c.nll) for c in cands.candidates]
    assert keys == sorted(keys)  # tier first (Sec. 5), then NLL
    assert all(c.nll <= cands.best_nll + cands.reach for c in cands.candidates)


def test_a_larger_margin_never_makes_rule_3_fire_where_a_smaller_one_did_not():
    _, cands = _rule3_step()
    for factor in (1.0, 0.1, 0.05, 0.0):
        fired = [reapply_rules(cands, m, factor).rule3 for m in np.arange(0.0, cands.reach + 1, 10.0)]
        assert all(a or not b for a, b in zip(fired, fired[1:])), factor  # once attached, attached for good
        windows = [reapply_rules(cands, m, factor).window for m in np.arange(0.0, cands.reach + 1, 10.0)]
        assert windows == sorted(windows)


def test_raising_the_threshold_never_rejects_fewer_candidates():
    _, cands = _rule3_step()
    for margin in (20.0, 100.0, 300.0):
        prev = None
        for factor in np.arange(0.0, 2.01, 0.05):
            o = reapply_rules(cands, margin, factor)
            in_window = [v for v in o.verdicts if v != OUTSIDE]
            rejected = sum(candidate_verdict(c, cands.num_targets, factor) is not None for c, v in
                           zip(cands.candidates, o.verdicts) if v != OUTSIDE)  # fmt: skip
            assert len(in_window) == o.window
            if prev is not None:
                assert rejected >= prev
            prev = rejected


def test_the_rule_3_step_of_notebook_06():
    _, cands = _rule3_step()
    assert reapply_rules(cands, 300.0).rule3  # no margin rescues it: every edge is weak
    o = reapply_rules(cands, 100.0, 0.1)
    assert not o.rule3 and o.kept == 40 and o.tried == 41
    assert reapply_rules(cands, 20.0, 0.1).rule3  # the one a tenth of the threshold lets through is 26 above the best
    assert reapply_rules(cands, 100.0, 0.05).kept == 0


def test_rule_2_at_factor_1_is_supp_c_and_the_walk_stops_at_the_first_kept():
    cands = _toy(
        [10.0, 11.0, 30.0, 80.0], [1, 2, 3, 2], [[], [0.2, 0.9], [0.5, 0.6], [0.9, 0.9]], num_targets=2, margin=60.0
    )
    for c in cands.candidates:
        assert candidate_verdict(c, 2) == rules.candidate_rejection(2, c.slots, c.edge_probs)
    o = reapply_rules(cands)
    assert o.verdicts == [rules.FEWER_SLOTS, rules.WEAK_EDGE, KEPT, OUTSIDE] and o.kept == 2 and o.tried == 3
    assert o.rejected == {rules.FEWER_SLOTS: 1, rules.WEAK_EDGE: 1} and o.window == 3
    o = reapply_rules(cands, margin=100.0, threshold_factor=0.5)  # 0.2 passes half of 1 / 3.5
    assert o.verdicts == [rules.FEWER_SLOTS, KEPT, NOT_TRIED, NOT_TRIED] and o.window == 4
    o = reapply_rules(cands, margin=0.0)
    assert o.rule3 and o.window == 1 and o.rejected == {rules.FEWER_SLOTS: 1}


@pytest.mark.parametrize(
    "kwargs, match",
    [
        ({"margin": -1.0}, "margin must be"),
        ({"margin": 301.0}, "beyond the 300"),
        ({"threshold_factor": -0.5}, "threshold factor"),
        ({"threshold_factor": float("nan")}, "threshold factor"),
    ],
)
def test_bad_constants_are_refused(kwargs, match):
    with pytest.raises(ValueError, match=match):
        reapply_rules(_toy([1.0], [1], [[1.0]]), **kwargs)


def test_steps_that_cannot_be_scored_again_say_why():
    model, report = _run()
    trace = report.shapes[0].trace
    with pytest.raises(SpsmError, match="steps 0 to"):
        step_candidates(model, trace, len(trace.steps))
    import dataclasses

    with pytest.raises(SpsmError, match="MAP steps only"):
        step_candidates(model, dataclasses.replace(trace, sample=True), 0)
    with pytest.raises(SpsmError, match="sibling_copies"):
        step_candidates(model, trace, 0, options=GenerationOptions(sibling_copies=True))
    other = spsm.load_pretrained("lamp")
    with pytest.raises(SpsmError):
        step_candidates(other, trace, 0)


def test_the_sliders_reapply_the_rules_and_rewrite_the_table():
    from spsm.viz.widgets import RulesView, explore_rules, rules_table

    _, cands = _rule3_step()
    summary, rows = rules_table(cands, reapply_rules(cands))
    assert "all rejected: rule 3 rejects G'" in summary and len(rows) == 8
    assert all(r[-1] == "rejected: weak edge" for r in rows)
    view = explore_rules(cands, plot=False)
    assert isinstance(view, RulesView) and repr(view) == "RulesView(step 5: 275 candidates within 300 of the best)"
    assert view.outcome.rule3 and view.controls["margin"].value == 100.0
    before = view.readout.value
    view.set_rules(factor=0.1)
    assert not view.outcome.rule3 and view.outcome.kept == 40 and view.readout.value != before
    assert "kept: attached" in view.readout.value and "attaches apron (tried 41)" in view.readout.value
    view.set_rules(margin=20.0)
    assert view.outcome.rule3 and "window 32 of 2291" in view.readout.value
    drawn = explore_rules(cands)  # with its figure, an Image redrawn on every move
    picture = bytes(drawn.plot.value)
    assert picture.startswith(b"\x89PNG")
    drawn.set_rules(margin=300.0)
    assert bytes(drawn.plot.value) != picture
