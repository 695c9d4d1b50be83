"""The shipped slot graphs (toy_data/graphs) are what extraction gives today."""

import numpy as np
import pytest

import spsm
from spsm.data.toy import CATEGORIES
from spsm.slots.cache import load_graphs, save_graphs, toy_graphs


@pytest.mark.parametrize("category", CATEGORIES)
def test_shipped_graphs_match_a_fresh_extraction(category):
    cached = toy_graphs(category, "test")
    shapes = spsm.load_toy(category, "test")
    assert [g.name for g in cached] == [s.name for s in shapes]
    for k in (0, 37, 99):
        fresh = spsm.extract_slot_graph(shapes[k])
        g = cached[k]
        assert g.contacts == fresh.contacts and g.symmetry_groups == fresh.symmetry_groups
        assert np.allclose(g.features, fresh.features, atol=1e-6)
        assert np.array_equal(g.contact_edges, fresh.contact_edges) and np.array_equal(g.part_edges, fresh.part_edges)
        assert g.taus == fresh.taus  # the cut radii, kept to rebuild slot points (rehydrate.py)


def test_save_and_load_round_trip(tmp_path):
    graphs = toy_graphs("lamp", "val")[:5]
    path = save_graphs(graphs, ["val"] * 5, tmp_path / "g.npz")
    back = load_graphs(path)
    for a, b in zip(graphs, back):
        assert a.name == b.name and a.contacts == b.contacts and np.array_equal(a.features, b.features)
        assert a.part_labels == b.part_labels and a.symmetry_groups == b.symmetry_groups
        assert a.taus == b.taus and len(b.taus) == len(b.contact_edges)


def test_a_file_without_cut_radii_loads_graphs_without_them(tmp_path):
    graphs = toy_graphs("lamp", "val")[:2]
    path = save_graphs(graphs, ["val"] * 2, tmp_path / "g.npz")
    with np.load(path) as z:
        arrays = {k: z[k] for k in z.files if k != "contact_tau"}
    np.savez(tmp_path / "old.npz", **arrays)
    assert [g.taus for g in load_graphs(tmp_path / "old.npz")] == [{}, {}]


def test_cliques_of_shipped_graphs_keep_features_without_points():
    g = toy_graphs("chair", "val")[0]
    for i, c in enumerate(g.cliques()):
        assert c.num_slots == len(g.slots_of(i)) and c.slot_points == [] and c.name == f"{g.name}[{i}]"
