"""Hypothesis: freshly drawn toy shapes (beyond the shipped ones) extract to their ground truth."""

from hypothesis import given, settings
from hypothesis import strategies as st
from test_slot_graph import check_invariants

import spsm
from spsm.data.toy import CATEGORIES
from spsm.data.toy_io import toy_shape


@settings(max_examples=16, deadline=None, derandomize=True)
@given(st.sampled_from(CATEGORIES), st.integers(20_000, 10**6), st.integers(0, 2**16))
def test_random_toy_shapes_extract_to_their_ground_truth(category, index, seed):
    shape = toy_shape(category, index, seed)
    graph = spsm.extract_slot_graph(shape)
    check_invariants(graph, shape)
    assert graph.contacts == shape.truth.contacts
    assert sorted(graph.symmetry_groups) == sorted(shape.truth.symmetry_groups)
