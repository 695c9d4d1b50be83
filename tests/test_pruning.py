"""Adjacency pruning (supp. A) on constructed graphs with hand-chosen part facts."""

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from spsm.config import ExtractionConfig
from spsm.slots.pruning import PartFacts, is_connected, most_frequent_neighbours, prune_adjacency, triplet_candidate

CFG = ExtractionConfig()


def facts(ys, areas, parents=None):
    n = len(ys)
    cen = np.zeros((n, 3))
    cen[:, 1] = ys
    cen[:, 0] = np.arange(n) * 0.01  # distinct, nearly equal distances
    return PartFacts(parent=parents or [f"p{i}" for i in range(n)], centroid=cen, area=np.asarray(areas, float))


def prune(n, edges, f, raw=(), groups=(), overlap=True):
    return prune_adjacency(n, set(edges), list(raw), list(groups), f, lambda a, b, c: overlap, CFG)[0]


def test_same_group_edges_go_unless_they_hold_the_graph_together():
    f = facts([0, 0, 0, 0], [1, 1, 1, 1])
    assert prune(4, {(0, 1), (0, 2), (1, 2), (2, 3)}, f, raw=[("translation", (0, 1))]) == {(0, 2), (1, 2), (2, 3)}
    assert prune(3, {(0, 1), (1, 2)}, f, raw=[("translation", (0, 1))]) == {(0, 1), (1, 2)}


def test_heuristic_2_deletes_the_edge_that_skips_the_middle_part():
    f = facts([1.0, 0.5, 0.0], [1, 1.3, 1.7])  # 1 lies between 0 and 2 in height
    assert triplet_candidate((0, 1, 2), {(0, 1), (0, 2), (1, 2)}, f, CFG) == (2, (0, 2))
    assert prune(3, {(0, 1), (0, 2), (1, 2)}, f) == {(0, 1), (1, 2)}


def test_heuristic_2_needs_the_gap_of_005():
    f = facts([1.0, 0.97, 0.0], [1, 1.3, 1.7])  # the middle part is only 0.03 below the top
    assert triplet_candidate((0, 1, 2), {(0, 1), (0, 2), (1, 2)}, f, CFG) is None


def test_heuristic_3_deletes_the_edge_between_two_small_parts():
    f = facts([0.5, 0.5, 0.5], [10.0, 1.0, 1.3])
    assert triplet_candidate((0, 1, 2), {(0, 1), (0, 2), (1, 2)}, f, CFG) == (3, (1, 2))
    same = facts([0.5, 0.5, 0.5], [3.0, 1.0, 1.05])  # 1 and 2 alike in area, 0 is not
    assert triplet_candidate((0, 1, 2), {(0, 1), (0, 2), (1, 2)}, same, CFG) == (3, (1, 2))


def test_heuristic_1_uses_the_hierarchy_and_breaks_ties_by_distance():
    f = facts([0.5, 0.5, 0.5], [1, 1.05, 1.1], parents=["back", "base", "base"])
    f.centroid[1] = [0.1, 0.5, 0]  # B near A
    f.centroid[2] = [0.6, 0.5, 0]  # C much farther from A
    assert triplet_candidate((0, 1, 2), {(0, 1), (0, 2), (1, 2)}, f, CFG) == (1, (0, 2))


def test_heuristic_1_stores_nothing_when_no_tie_breaks():
    f = facts([0.5, 0.5, 0.5], [1, 1, 1], parents=["back", "base", "base"])
    f.centroid[1] = [0.1, 0.5, 0]
    f.centroid[2] = [-0.1, 0.5, 0]
    # H1 cannot decide, H2 (equal heights) and H3 (equal areas) do not fire either
    assert triplet_candidate((0, 1, 2), {(0, 1), (0, 2), (1, 2)}, f, CFG) is None


def test_deletion_takes_the_symmetric_edges_along():
    # 0 sits between group {1, 2} above and part 3 below; H2 deletes 1-3 and with it 2-3
    f = facts([0.5, 1.0, 1.0, 0.0], [1, 1, 1, 1])
    edges = {(0, 1), (0, 2), (0, 3), (1, 3), (2, 3)}
    out = prune(4, edges, f, groups=[("translation", (1, 2))])
    assert out == {(0, 1), (0, 2), (0, 3)}


def test_a_group_keeps_its_most_frequent_neighbour():
    # group {1, 2, 4} touches 3 three times and 0 twice: 3 is its most frequent neighbour
    f = facts([0.5, 1.0, 1.0, 0.0, 1.0], [1, 1, 1, 1, 1])
    edges = {(0, 1), (0, 2), (0, 3), (1, 3), (2, 3), (3, 4)}
    assert most_frequent_neighbours((1, 2, 4), edges, {1, 2, 4}) == {3}
    assert prune(5, edges, f, groups=[("translation", (1, 2, 4))]) == edges


def test_most_frequent_neighbour_special_case_every_wheel_counts():
    # legs 0..3 each touch one wheel 4..7 and a seat 8: every neighbour touches one leg only
    edges = {(i, i + 4) for i in range(4)}
    assert most_frequent_neighbours((0, 1, 2, 3), edges, {0, 1, 2, 3, 4, 5, 6, 7}) == {4, 5, 6, 7}


@settings(max_examples=60, deadline=None, derandomize=True)
@given(
    st.integers(4, 9).flatmap(
        lambda n: st.tuples(
            st.just(n),
            st.sets(st.tuples(st.integers(0, n - 1), st.integers(0, n - 1)), min_size=n, max_size=3 * n),
            st.lists(st.floats(0, 1), min_size=n, max_size=n),
            st.lists(st.floats(0.1, 5), min_size=n, max_size=n),
        )
    )
)
def test_pruning_never_disconnects_and_only_deletes(case):
    n, raw_edges, ys, areas = case
    edges = {(min(a, b), max(a, b)) for a, b in raw_edges if a != b} | {(i, i + 1) for i in range(n - 1)}
    groups = [("translation", (0, 1))]
    out = prune(n, edges, facts(ys, areas), raw=groups, groups=groups)
    assert out <= edges and is_connected(n, out)
