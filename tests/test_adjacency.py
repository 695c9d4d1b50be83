"""Adjacency (supp. A): tau = theta r, and the symmetry-aware second pass."""

import pytest
from helpers import box, shape

import spsm
from spsm.config import ExtractionConfig
from spsm.geometry import bounding_sphere_radius
from spsm.slots.adjacency import second_pass_theta

CFG = ExtractionConfig(points_per_part=2000)


def _r(mesh):
    return bounding_sphere_radius(mesh.vertices, mesh.bounds.mean(0))


@pytest.mark.parametrize("share, adjacent", [(0.8, True), (1.25, False)])
def test_two_blocks_touch_exactly_when_their_gap_is_below_tau(share, adjacent):
    a = box((0, 0, 0), (0.4, 0.2, 0.4))
    probe = box((0, 0, 0), (0.2, 0.2, 0.2))
    tau = 0.05 * (_r(a) + _r(probe)) / 2  # hand computation of supp. A's threshold
    b = box((0.4 + share * tau, 0, 0.1), (0.6 + share * tau, 0.2, 0.3))
    c = box((0.1, 0.2 - 0.004, 0.1), (0.3, 0.5, 0.3))  # keeps the shape connected either way
    s = (
        shape(a, b, c)
        if adjacent
        else shape(a, b, c, box((0.35, 0.2 - 0.004, 0.15), (0.45 + share * tau + 0.05, 0.3, 0.25)))
    )
    g = spsm.extract_slot_graph(s, CFG)
    assert ((0, 1) in g.contacts) == adjacent


def test_second_pass_theta_rules_by_hand():
    first = {(0, 4), (1, 4), (2, 4)}  # three of four group members touch part 4
    groups = [("translation", (0, 1, 2, 3))]
    assert second_pass_theta(3, 4, first, groups, CFG) == 0.3  # > 3 members, >= 3 others touch 4
    assert second_pass_theta(3, 4, {(0, 4)}, groups, CFG) == 0.1
    assert second_pass_theta(3, 5, first, groups, CFG) == 0.05  # 5 touches no member
    small = [("translation", (0, 1, 2))]
    assert second_pass_theta(2, 4, {(0, 4), (1, 4)}, small, CFG) == 0.1  # 3 parts is not "more than 3"


def test_second_pass_recovers_a_symmetric_leg_just_short_of_the_seat():
    seat = box((-0.3, 0.4, -0.25), (0.3, 0.45, 0.25))
    legs = [box((x - 0.02, 0, z - 0.02), (x + 0.02, 0.4 + 0.004, z + 0.02)) for x in (-0.25, 0.25) for z in (-0.2, 0.2)]
    r = (_r(seat) + _r(legs[0])) / 2
    short = 0.07 * r  # between 0.05 r and 0.1 r: only the second pass sees it
    legs[3].apply_translation((0, -(short + 0.004), 0))  # still a translated copy of the others
    s = shape(seat, *legs)
    d = {}
    try:
        g = spsm.extract_slot_graph(s, CFG, details=d)
    except spsm.ShapeRejected:
        pytest.fail("the short leg should be recovered by the second pass")
    assert (0, 4) in g.contacts and d["adjacency"][(0, 4)] >= 0.1
