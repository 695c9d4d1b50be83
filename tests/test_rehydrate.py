"""Slot points rebuilt from a stored graph's cut radii are the ones extraction computes (rehydrate.py)."""

import dataclasses

import numpy as np
import pytest

import spsm
from spsm.data.toy_io import ShapesByName
from spsm.errors import DataFormatError
from spsm.slots.cache import toy_graphs
from spsm.slots.rehydrate import SlotPoints


@pytest.mark.parametrize("category", ["chair", "storage"])
def test_rebuilt_slots_equal_a_fresh_extraction(category):
    stored = toy_graphs(category, "train")[:3]
    shapes = ShapesByName(category, "train")
    for g in stored:
        fresh = spsm.extract_slot_graph(shapes[g.name])
        rebuilt = SlotPoints(shapes[g.name], g)
        for s in range(g.num_slots):
            points, d_o = rebuilt.slot(s)
            assert np.array_equal(points, fresh.slot_points[s]) and np.array_equal(d_o, fresh.slot_dists[s])


def test_a_graph_that_no_longer_matches_its_shape_is_refused():
    g = toy_graphs("lamp", "train")[0]
    moved = {pair: 0.5 * tau for pair, tau in g.taus.items()}  # as if the file had been cut otherwise
    rebuilt = SlotPoints(ShapesByName("lamp", "train")[g.name], dataclasses.replace(g, taus=moved))
    with pytest.raises(DataFormatError, match="differs from the slot-graph file; rewrite it with `spsm graphs`"):
        rebuilt.slot(0)


def test_a_graph_without_cut_radii_is_refused_in_one_sentence():
    g = dataclasses.replace(toy_graphs("lamp", "train")[0], taus={})
    with pytest.raises(DataFormatError, match="has no cut radii"):
        SlotPoints(ShapesByName("lamp", "train")[g.name], g)


def test_shapes_by_name_are_the_split_load_toy_reads():
    lazy = ShapesByName("table", "val")
    for shape in spsm.load_toy("table", "val")[:4]:
        again = lazy[shape.name]
        assert [p.label for p in again.parts] == [p.label for p in shape.parts]
        assert all(np.array_equal(a.mesh.vertices, b.mesh.vertices) for a, b in zip(again.parts, shape.parts))
    assert "table-train-0000" not in lazy
