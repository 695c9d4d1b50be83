"""Invariants of extracted slot graphs (Sec. 4.1) and their agreement with the toy ground truth."""

import numpy as np
import pytest
from scipy.spatial import cKDTree

import spsm
from spsm.data.toy import CATEGORIES
from spsm.metrics.extraction import score_extraction


def check_invariants(graph: spsm.SlotGraph, shape: spsm.Shape):
    s = graph.num_slots
    # every slot is in exactly one contact edge, and that edge pairs u_ij with u_ji
    count = np.bincount(graph.contact_edges.ravel(), minlength=s)
    assert (count == 1).all()
    for a, b in graph.contact_edges:
        assert graph.slot_part[a] == graph.slot_other[b] and graph.slot_part[b] == graph.slot_other[a]
        assert graph.slot_part[a] != graph.slot_part[b]
    # part edges join exactly every two slots of one part
    expected = {(a, b) for a in range(s) for b in range(a + 1, s) if graph.slot_part[a] == graph.slot_part[b]}
    assert {tuple(map(int, e)) for e in graph.part_edges} == expected
    # the cliques' union is the graph minus its contact edges
    slots, edges = 0, set()
    for i, c in enumerate(graph.cliques()):
        assert len(c.contact_edges) == 0 and c.num_parts == 1
        ids = graph.slots_of(i)
        assert np.array_equal(c.features, graph.features[ids])
        edges |= {(int(ids[a]), int(ids[b])) for a, b in c.part_edges}
        slots += c.num_slots
    assert slots == s and edges == expected
    # features: finite boxes, lo <= hi, the normalised box inside the unit cube of the part
    f = graph.features
    assert np.isfinite(f).all()
    assert (f[:, 0:3] <= f[:, 3:6] + 1e-7).all() and (f[:, 6:9] <= f[:, 9:12] + 1e-7).all()
    assert (f[:, 6:12] >= -0.5 - 1e-5).all() and (f[:, 6:12] <= 0.5 + 1e-5).all()
    # slot points: within tau of the other part, d_o no larger than tau, features are their box
    for k in range(s):
        i, j = int(graph.slot_part[k]), int(graph.slot_other[k])
        tau = graph.taus[(min(i, j), max(i, j))]
        world = graph.slot_points[k] + graph.part_centres[i]
        other = shape.parts[j].sample_points(20000, seed=99)
        spacing = np.sqrt(shape.parts[j].mesh.area / 20000)
        assert len(world) > 0
        assert (graph.slot_dists[k] < tau + 1e-6).all()
        # the other part's surface is within tau (a denser fresh sample, small slack for sampling)
        assert cKDTree(other).query(world)[0].max() < tau + 2 * spacing
        assert np.allclose(graph.features[k, :3], graph.slot_points[k].min(0), atol=1e-5)


@pytest.mark.parametrize("category", CATEGORIES)
def test_invariants_on_toy_shapes(category, toy_graphs):
    shapes, graphs = toy_graphs(category, 6)
    for shape, graph in zip(shapes, graphs):
        check_invariants(graph, shape)


@pytest.mark.parametrize("category", CATEGORIES)
def test_extraction_recovers_the_ground_truth_on_the_test_split(category):
    """The target: >= 0.95 symmetry and adjacency precision and recall, every category."""
    summary = score_extraction(spsm.load_toy(category, "test"), progress=False).summary()
    for key in ("symmetry_precision", "symmetry_recall", "adjacency_precision", "adjacency_recall"):
        assert summary[key] >= 0.95, (key, summary)
    assert summary["shapes"] == 100 and summary["rejected"] == {}


def test_graph_contacts_and_groups_use_the_documented_names(toy_graphs):
    shapes, graphs = toy_graphs("chair", 4)
    for g in graphs:
        assert g.contacts == sorted(g.contacts) and all(i < j for i, j in g.contacts)
        for kind, members in g.symmetry_groups:
            assert kind in spsm.data.SYMMETRY_KINDS and tuple(sorted(members)) == members


def test_clique_of_a_part_keeps_its_slots_features():
    shape = spsm.load_toy("table", "test")[0]
    g = spsm.extract_slot_graph(shape)
    top = g.part_labels.index("top")
    c = g.clique(top)
    assert c.num_slots == len(g.slots_of(top)) == sum(top in pair for pair in g.contacts)


def test_extraction_keeps_nothing_alive_after_it_returns():
    """Point clouds and KD-trees of one extraction are freed once it returns (a long run must not grow)."""
    import gc

    from spsm.slots.extract import PartCloud, extract_slot_graph

    def live_clouds():
        gc.collect()
        return sum(type(o) is PartCloud for o in gc.get_objects())  # type(), not isinstance: no lazy-module warnings

    shapes = spsm.load_toy("table", "test")[:3]
    before = live_clouds()
    graphs = [extract_slot_graph(s) for s in shapes]
    assert all(g.num_slots > 0 for g in graphs)
    assert live_clouds() == before


def test_the_official_slot_cut_is_one_and_a_half_times_the_first_pass_threshold():
    from helpers import box, shape

    from spsm.config import ExtractionConfig
    from spsm.slots.adjacency import pair_radius
    from spsm.slots.extract import part_clouds

    # a seat on a leg: touching, so adjacent in the first pass (theta = 0.05)
    s = shape(box([0, 1, 0], [1, 1.1, 1]), box([0.4, 0, 0.4], [0.6, 1, 0.6]))
    paper = spsm.extract_slot_graph(s)
    official = spsm.extract_slot_graph(s, ExtractionConfig(slot_cut="official"))
    clouds = part_clouds(s, ExtractionConfig())
    r = pair_radius(clouds[0], clouds[1])
    assert paper.taus[(0, 1)] == pytest.approx(0.05 * r)
    assert official.taus[(0, 1)] == pytest.approx(1.5 * 0.05 * r)
    check_invariants(official, s)  # its slot points lie within its own tau of the other part
    assert all(len(o) > len(p) for o, p in zip(official.slot_points, paper.slot_points))
    with pytest.raises(ValueError, match="slot_cut"):
        ExtractionConfig(slot_cut="wide")
