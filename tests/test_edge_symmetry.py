"""Look-alike teacher-forcing steps and the ceiling they put on exact Edge Acc (spsm/metrics/edge_symmetry.py)."""

import numpy as np
import pytest
from helpers import box

import spsm
from spsm.metrics.edge_symmetry import equivalent_edge_sets, symmetric_edge_scores
from spsm.slots.cache import toy_graphs
from spsm.slots.extract import extract_slot_graph
from spsm.slots.graph import SlotGraph, part_edges_for
from spsm.train.samples import fixed_steps, make_step

LEGS = [(-0.25, -0.25), (-0.25, 0.25), (0.25, -0.25), (0.25, 0.25)]  # parts 1-4: (x, z)


def table(thick_leg: bool = False, aprons: bool = False):
    """A square top (part 0) on four legs at its corners (parts 1-4); with ``thick_leg`` the last leg
    is thicker; with ``aprons`` a back (part 5) and a front (part 6) apron join the legs along x."""
    meshes, labels = [box([-0.3, 0.45, -0.3], [0.3, 0.5, 0.3])], ["top"]
    for k, (x, z) in enumerate(LEGS):
        w = 0.04 if not (thick_leg and k == 3) else 0.07
        meshes.append(box([x - w / 2, 0.0, z - w / 2], [x + w / 2, 0.45, z + w / 2]))
        labels.append("leg")
    if aprons:
        for z in (-0.25, 0.25):
            meshes.append(box([-0.23, 0.38, z - 0.01], [0.23, 0.45, z + 0.01]))
            labels.append("apron")
    return extract_slot_graph(spsm.Shape.from_meshes(meshes, labels=labels, name="table"))


def slot_between(graph, part, other):
    (s,) = [int(s) for s in graph.slots_of(part) if graph.slot_other[s] == other]
    return s


def corner_slots(graph):
    """The top's slots, one per leg (the construction's ground truth)."""
    slots = graph.slots_of(0)
    assert sorted(int(graph.slot_other[s]) for s in slots) == [1, 2, 3, 4]
    return {int(s) for s in slots}


def test_a_lone_leg_fits_any_corner_of_the_top():
    graph = table()
    step = make_step(graph, [1], 0)  # G' = one leg, the top joins it
    sets = equivalent_edge_sets(step)
    assert sets[0] == frozenset(map(tuple, step.target_edges.tolist()))
    (v,) = [int(x) for x in step.target_slots]
    assert len(sets) == 4
    assert {c for s in sets for (w, c) in s} == corner_slots(graph)
    assert all(len(s) == 1 and next(iter(s))[0] == v for s in sets)


def test_a_leg_that_looks_different_has_fewer_twins():
    graph = table(thick_leg=True)
    assert len(equivalent_edge_sets(make_step(graph, [1], 0))) == 3  # the three thin legs
    assert len(equivalent_edge_sets(make_step(graph, [4], 0))) == 1  # the thick one is unique


def test_a_placed_neighbour_decides_the_corner():
    graph = table()
    # G' = the top and leg 1; the next leg meets a known corner: no twin keeps the top-leg contact
    # and sends V_target elsewhere (the top's corner slots differ in their features)
    assert len(equivalent_edge_sets(make_step(graph, [0, 1], 2))) == 1


def test_twins_keep_the_contacts_inside_the_partial_graph():
    graph = table(aprons=True)
    assert (5, 6) not in graph.contacts and {(0, 6), (2, 6), (4, 6)} <= set(graph.contacts)
    step = make_step(graph, [2, 6], 0)  # G' = the front-left leg and the front apron
    leg, apron = slot_between(graph, 2, 0), slot_between(graph, 6, 0)
    # its only twin is the back-left leg with the back apron; a leg at another corner would break the
    # leg-apron contact, and the apron's two ends differ in their features (x = -0.23 or +0.23)
    assert set(equivalent_edge_sets(step)) == {
        frozenset({(leg, slot_between(graph, 0, 2)), (apron, slot_between(graph, 0, 6))}),
        frozenset({(leg, slot_between(graph, 0, 1)), (apron, slot_between(graph, 0, 5))}),
    }


def test_scores_count_twins_and_the_ceiling():
    graph = table()
    step = make_step(graph, [1], 0)
    sets = equivalent_edge_sets(step)
    truth, twin = sets[0], sets[1]
    assert symmetric_edge_scores([step], [truth]) == {
        "steps": 1,
        "edge_acc": 100.0,
        "edge_acc_up_to_twins": 100.0,
        "exact_ceiling": 25.0,
        "ambiguous_steps": 1,
    }
    got = symmetric_edge_scores([step, step], [twin, [(0, 0)]])
    assert (got["edge_acc"], got["edge_acc_up_to_twins"], got["exact_ceiling"]) == (0.0, 50.0, 25.0)


@pytest.mark.parametrize("category", ["chair", "storage"])
def test_twin_edge_sets_are_well_formed_on_toy_steps(category):
    steps = fixed_steps(toy_graphs(category, "test"), 150, 7)
    ambiguous = 0
    for s in steps:
        sets = equivalent_edge_sets(s)
        assert sets[0] == frozenset((int(a), int(b)) for a, b in s.target_edges)
        assert len(set(sets)) == len(sets)
        v = {int(x) for x in s.target_slots}
        target = {int(x) for x in s.clique_slots}
        for e in sets:  # one-to-one from V_target onto the target's slots
            assert {a for a, _ in e} == v and {b for _, b in e} <= target and len({b for _, b in e}) == len(e)
        ambiguous += len(sets) > 1
    assert 0 < ambiguous < len(steps)


def abstract_graph(contacts, slot_part, labels, features):
    """A slot graph from its structure alone (no geometry): enough for the twin search."""
    slot_part = np.asarray(slot_part, np.int64)
    n = len(labels)
    partner = {a: b for a, b in contacts} | {b: a for a, b in contacts}
    return SlotGraph(
        part_centres=np.zeros((n, 3)),
        part_extents=np.ones((n, 3)),
        part_labels=list(labels),
        part_meshes=[None] * n,
        part_sources=[("abstract", i) for i in range(n)],
        slot_part=slot_part,
        slot_other=np.array([slot_part[partner[s]] for s in range(len(slot_part))], np.int64),
        features=np.asarray(features, np.float32),
        slot_points=[],
        slot_dists=[],
        contact_edges=np.asarray(contacts, np.int64),
        part_edges=part_edges_for(slot_part),
        name="abstract",
    )


@pytest.mark.parametrize("extra_contact, twins", [(True, 1), (False, 2)])
def test_a_twin_adds_no_contact_inside_the_partial_graph(extra_contact, twins):
    # parts: 0 target T, 1 A and 2 B alike ("x"), 3 C and 4 D alike ("y"), 5 E (and 6 F).  G' = {A, C}
    # meets T at A.  B touches T and D as A touches T and C.  A's third slot touches E, outside G'.  B's
    # third slot touches D too when ``extra_contact`` (then {B, D} is another graph), else F, outside.
    slot_part = [0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 4, 4, 5, 5] + ([] if extra_contact else [6, 6])
    labels = ["t", "x", "x", "y", "y", "z"] + ([] if extra_contact else ["w"])
    contacts = [(0, 2), (1, 5), (3, 8), (4, 12), (6, 10), (9, 13)]
    contacts += [(7, 11)] if extra_contact else [(7, 14), (11, 15)]
    looks = {2: 1, 5: 1, 3: 2, 6: 2, 4: 3, 7: 3, 8: 4, 10: 4, 9: 5, 11: 5}
    features = np.zeros((len(slot_part), 12))
    for s in range(len(slot_part)):
        features[s, 0] = looks.get(s, 10 + s)  # slots not in ``looks`` look like no other
    graph = abstract_graph(contacts, slot_part, labels, features)
    step = make_step(graph, [1, 3], 0)
    assert step.target_edges.tolist() == [[2, 0]]
    sets = equivalent_edge_sets(step)
    assert len(sets) == twins
    if twins == 2:
        assert sets[1] == frozenset({(2, 1)})  # B's contact with T, pulled back to A's slot
