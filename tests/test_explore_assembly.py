"""The scale prior / learning rate sliders of notebook 07 (Sec. 6's optimizer run again per setting)."""

from __future__ import annotations

import functools

import numpy as np
import pytest

import spsm
from spsm.viz.widgets import AssemblyExploreView, assembly_outcome, assembly_report, explore_assembly
from spsm.viz.widgets.explore_assembly import EXPLORE_SCHEDULE

# a short schedule keeps these tests quick: 120 translation-only iterations, then 4 turns of 20
SHORT = EXPLORE_SCHEDULE.replace(translation_iterations=120, alternating_iterations=80, alternate_every=20)


@functools.cache
def _table():
    return spsm.extract_slot_graph(spsm.load_toy("table", "test")[0])


@functools.cache
def _outcome(weight: float, rate: float = 0.005, init: str = "random"):
    return assembly_outcome(_table(), weight, rate, SHORT, init)


def test_the_explore_schedule_is_the_papers_shape_shortened_and_says_so():
    paper = spsm.AssemblyConfig()
    assert EXPLORE_SCHEDULE.translation_iterations < paper.translation_iterations
    assert EXPLORE_SCHEDULE.alternating_iterations < paper.alternating_iterations
    assert EXPLORE_SCHEDULE.alternate_every == paper.alternate_every and EXPLORE_SCHEDULE.restarts == 0
    o = _outcome(100.0)
    assert o.config.scale_prior_weight == 100.0 and o.config.learning_rate == 0.005
    assert assembly_report(o)[0] == "scale prior weight 100, learning rate 0.005 (120 + 80 iterations, random start)"


def test_the_outcome_is_the_optimizer_run_with_those_settings():
    o = _outcome(10.0, 0.01)
    same = spsm.assemble(
        _table(), seed=0, config=SHORT.replace(scale_prior_weight=10.0, learning_rate=0.01), init="random"
    )
    np.testing.assert_allclose(o.assembled.translations, same.translations)
    np.testing.assert_allclose(o.assembled.scales, same.scales)
    assert o.loss == pytest.approx(same.loss)
    assert o.prior == pytest.approx(10.0 * float(((1 - same.scales) ** 4).sum()))
    part, s = o.stretch
    assert np.abs(s - 1).max() == pytest.approx(np.abs(same.scales - 1).max())
    assert o.worst_error is not None  # every part comes from one shape: its source pose is the truth


def test_without_the_prior_the_prior_term_is_zero_and_a_heavy_prior_keeps_scales_near_1():
    free, heavy = _outcome(0.0), _outcome(1000.0)
    assert free.prior == 0.0
    assert np.abs(heavy.assembled.scales - 1).max() <= np.abs(free.assembled.scales - 1).max() + 1e-9
    assert "scale prior 0 " in assembly_report(free)[1] + " "


def test_a_graph_mixing_two_shapes_has_no_truth_to_measure():
    from spsm.assembly.mixed import swap_part

    graphs, _, _ = spsm.slots.extract_split("storage", "test", limit=2, progress=False)
    mixed = swap_part(graphs[0], 5, graphs[1], 5)
    tiny = SHORT.replace(translation_iterations=20, alternating_iterations=0)
    o = assembly_outcome(mixed, 100.0, 0.005, tiny, init="slots")
    assert o.worst_error is None and not any("part-centre error" in line for line in assembly_report(o))


@pytest.mark.parametrize("weight, rate, match", [(-1.0, 0.005, "weight"), (100.0, 0.0, "above 0"), (1.0, -1, "rate")])
def test_bad_settings_are_refused(weight, rate, match):
    with pytest.raises(ValueError, match=match):
        assembly_outcome(_table(), weight, rate, SHORT)


def test_the_sliders_rerun_the_optimizer_and_pose_the_parts():
    g = _table()
    view = explore_assembly(g, config=SHORT, known=(_outcome(100.0),))
    assert isinstance(view, AssemblyExploreView) and view.outcome is _outcome(100.0)
    assert repr(view) == "AssemblyExploreView('table-test-0000': 5 parts, random start, weight 100, rate 0.005)"
    parts = view.objects["parts"]
    np.testing.assert_allclose([p.position for p in parts], _outcome(100.0).assembled.translations)
    curve = view.children[2].children[1]  # the loss curve, an Image
    assert bytes(curve.value).startswith(b"\x89PNG")
    before, picture = view.readout.value, bytes(curve.value)
    view.set(rate=0.02)  # not known: one run
    o = view.outcome
    assert o.rate == 0.02 and o.weight == 100.0 and view.readout.value != before
    np.testing.assert_allclose([p.position for p in parts], o.assembled.translations)
    np.testing.assert_allclose([p.scale for p in parts], o.assembled.scales)
    assert "learning rate 0.02" in view.readout.value and bytes(curve.value) != picture
    view.set(rate=0.005)
    assert view.outcome is _outcome(100.0)  # seen before: not run again


def test_the_widget_refuses_settings_off_its_sliders_and_outcomes_of_another_run():
    with pytest.raises(ValueError, match="weight must be one of"):
        explore_assembly(_table(), config=SHORT, weight=50.0)
    with pytest.raises(ValueError, match="another graph, start, seed or schedule"):
        explore_assembly(_table(), config=SHORT, init="slots", known=(_outcome(100.0),))
