"""The theta slider of notebook 01 (supp. A's first-pass threshold): what it recomputes and reads out."""

from __future__ import annotations

import functools

import numpy as np
import pytest

import spsm
from spsm.viz.widgets import ThetaView, explore_theta, theta_outcome, theta_report


@functools.cache
def _train(category: str, index: int):
    return spsm.load_toy(category, "train")[index]


@functools.cache
def _outcome(category: str, index: int, theta: float):
    return theta_outcome(_train(category, index), theta)


def test_a_larger_theta_finds_the_extra_contacts_the_ground_truth_does_not_have():
    # table-train-0009 (legs and an apron): at 0.02 the contacts are the ground truth's 8; at 0.1 the top
    # also reaches two apron boards (parts 5 and 6) it does not touch in the ground truth
    low, high = _outcome("table", 9, 0.02), _outcome("table", 9, 0.1)
    assert low.contacts == low.truth and len(low.contacts) == 8
    assert len(high.contacts) == 10 and high.missing == [] and high.extra == [(0, 5), (0, 6)]
    lines = theta_report(high, low)
    assert "extra (0, 5) top-apron, (0, 6) top-apron" in lines[1]
    assert "contacts gained (0, 5) top-apron, (0, 6) top-apron; lost none" in lines[2]


def test_between_002_and_01_the_chair_of_notebook_01_keeps_its_true_contacts_and_its_slots_grow():
    low, paper, high = (_outcome("chair", 21, t) for t in (0.02, 0.05, 0.1))
    for o in (low, paper, high):
        assert o.contacts == o.truth and o.num_slots == 2 * len(o.truth)
    # more pairs come close enough as theta grows, never fewer; the feet-feet pairs it adds are pruned again
    assert set(low.adjacency) < set(paper.adjacency) <= set(high.adjacency)
    assert set(paper.adjacency) - set(low.adjacency) == set(paper.pruned)
    # tau = theta * r cuts the slots: no slot loses points (Sec. 4.2)
    for a, b in ((low, paper), (paper, high)):
        assert all(b.slot_sizes[k] >= a.slot_sizes[k] for k in a.slot_sizes)
    assert high.mean_slot_points > low.mean_slot_points
    assert theta_report(high, low)[1] == "ground truth: 10 contacts, the same"


def test_theta_03_adds_two_contacts_the_ground_truth_does_not_have():
    o = _outcome("chair", 21, 0.3)
    assert o.extra == [(6, 8), (6, 10)] and o.missing == []


def test_a_shape_that_falls_apart_is_a_readout_not_an_exception():
    o = _outcome("chair", 0, 0.005)  # its legs come closer to the seat than 0.005 r nowhere
    assert o.graph is None and "disconnected" in o.rejected and o.num_slots == 0 and o.mean_slot_points == 0
    assert theta_report(o)[0].startswith("theta = 0.005: no slot graph.")
    paper = _outcome("chair", 0, 0.05)
    assert "no slot graph to compare with" in theta_report(paper, o)[-1]


@pytest.mark.parametrize("theta", [0.0, -0.1, float("nan"), 0.31])
def test_theta_outside_the_range_the_adjacency_test_reads_is_refused(theta):
    with pytest.raises(ValueError, match="theta"):
        theta_outcome(_train("chair", 21), theta)


def test_the_widget_redraws_slots_and_contacts_when_theta_moves():
    view = explore_theta(_train("chair", 21))
    assert isinstance(view, ThetaView) and repr(view) == "ThetaView('chair-train-0021': 11 parts, theta 0.050)"
    boxes, contacts = view.objects["slot_boxes"], view.objects["contact_edges"]
    assert len(boxes.geometry.positions) == 20 * 12 and len(contacts.geometry.positions) == 10
    before = view.readout.value
    view.set_theta(0.3)
    assert view.outcome.theta == 0.3 and view.readout.value != before
    assert len(boxes.geometry.positions) == 24 * 12 and len(contacts.geometry.positions) == 12
    assert len(boxes.geometry.colors) == len(boxes.geometry.positions)
    assert "contacts gained (6, 8) back_panel-arm" in view.readout.value
    view.controls["explode"].value = 0.0
    seat = np.asarray(_train("chair", 21).parts[0].bounds).mean(0)
    np.testing.assert_allclose(view.objects["parts"][0].position, seat)


def test_the_widget_shows_a_rejected_shape_with_nothing_drawn():
    view = explore_theta(_train("chair", 0))
    view.set_theta(0.005)
    assert "no slot graph" in view.readout.value
    assert not view.objects["slot_boxes"].visible and not view.objects["contact_edges"].visible
