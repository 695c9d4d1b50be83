"""Novelty: structures (labels + contacts, part order forgotten) no training shape has; mixed sources."""

from helpers import box

import spsm
from spsm.evaluation import EvalShape, multi_source, novelty, structure_key


def _shape(labels, contacts, sources=None):
    return EvalShape([box([0, 0, 0], [1, 1, 1])] * len(labels), list(labels), list(contacts), sources)


def test_relabelling_part_order_keeps_the_key():
    a = structure_key(["seat", "leg", "leg", "back"], [(0, 1), (0, 2), (0, 3)])
    b = structure_key(["leg", "back", "seat", "leg"], [(2, 0), (1, 2), (3, 2)])
    assert a == b


def test_labels_and_contacts_both_matter():
    base = structure_key(["seat", "leg", "back"], [(0, 1), (0, 2)])
    assert structure_key(["seat", "leg", "arm"], [(0, 1), (0, 2)]) != base  # another label
    assert structure_key(["seat", "leg", "back"], [(0, 1), (1, 2)]) != base  # another contact
    assert structure_key(["seat", "leg", "back", "leg"], [(0, 1), (0, 2), (0, 3)]) != base  # another part


def test_same_label_multiset_and_label_pairs_but_different_graph():
    # two paths a-b-a-b-a vs ... : a chain of 4 legs vs two chains of 2 share the label multiset
    chain = structure_key(["a", "a", "a", "a"], [(0, 1), (1, 2), (2, 3)])
    pairs = structure_key(["a", "a", "a", "a"], [(0, 1), (2, 3)])
    assert chain != pairs


def test_novelty_and_mixed_sources_on_hand_cases():
    training = [_shape(["seat", "leg"], [(0, 1)]), _shape(["top", "leg", "leg"], [(0, 1), (0, 2)])]
    generated = [
        _shape(["leg", "seat"], [(0, 1)], [("a", 0), ("a", 1)]),  # seen, one source
        _shape(["leg", "top", "leg"], [(1, 0), (1, 2)], [("a", 1), ("b", 0), ("a", 2)]),  # seen, two sources
        _shape(["seat", "leg", "leg"], [(0, 1), (0, 2)], [("a", 0), ("b", 1), ("c", 1)]),  # new, three
        _shape(["top", "leg"], [(0, 1)], [("b", 0), ("b", 1)]),  # new, one
    ]
    assert novelty(generated, training) == 50.0
    assert multi_source(generated) == 50.0


def test_graphs_and_shapes_give_the_same_key():
    shape = spsm.load_toy("table", "test")[0]
    graph = spsm.extract_slot_graph(shape)
    item = spsm.evaluation.as_eval_shape(shape, graph)
    assert novelty([item], [graph]) == 0.0
    assert multi_source([item]) == 0.0
