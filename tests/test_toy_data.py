"""The shipped toy dataset: reproducible from its seed, the promised sizes, sound ground truth."""

import numpy as np
import pytest

import spsm
from spsm.data.locate import packaged_data
from spsm.data.toy import CATEGORIES, SPLIT_SIZES
from spsm.data.toy_io import generate_category, read_category
from spsm.slots.pruning import is_connected


@pytest.mark.parametrize("category", CATEGORIES)
def test_regenerating_from_the_seed_gives_the_shipped_file(category):
    fresh = generate_category(category)
    shipped = read_category(packaged_data() / f"{category}.npz")
    for key, value in fresh.items():
        if key != "meta":
            assert np.array_equal(value, shipped[key]), key
    assert shipped["meta"]["seed"] == 2022


def test_a_different_seed_gives_different_shapes():
    a, b = (
        generate_category("chair", seed=1, sizes={"train": 5, "val": 0, "test": 0}),
        generate_category("chair", seed=2, sizes={"train": 5, "val": 0, "test": 0}),
    )
    assert not np.array_equal(a["part_params"][:10], b["part_params"][:10])


def test_shipped_files_stay_small():
    total = sum(p.stat().st_size for p in packaged_data().glob("*.npz"))
    assert total <= 25_000_000


@pytest.mark.parametrize("category", CATEGORIES)
def test_splits_sizes_families_and_part_counts(category):
    sizes = {split: len(spsm.load_toy(category, split)) for split in SPLIT_SIZES}
    assert sizes == SPLIT_SIZES
    shapes = spsm.load_toy(category, "train")
    families = {s.truth.family.split("/")[0] for s in shapes}
    assert len(families) >= 3 if category == "storage" else len(families) >= 4
    counts = [s.num_parts for s in shapes]
    assert min(counts) >= 3 and max(counts) <= 20
    assert len(set(counts)) >= 4  # structure really varies


@pytest.mark.parametrize("category", CATEGORIES)
def test_ground_truth_is_sound(category):
    for s in spsm.load_toy(category, "val"):
        n = s.num_parts
        t = s.truth
        assert is_connected(n, t.contacts), s.name  # no part floats
        assert all(0 <= i < j < n for i, j in t.contacts)
        members = [p for _, g in t.symmetry_groups for p in g]
        assert len(members) == len(set(members)), s.name  # at most one group per part
        assert {k for k, _ in t.symmetry_groups} <= set(spsm.data.SYMMETRY_KINDS)
        assert {p.parent for p in s.parts} <= {node for node, _ in s.hierarchy}
        low = s.bounds[0][1]
        if t.family in ("hanging", "chandelier"):
            assert low > 0.1  # hangs from the ceiling
        else:
            assert abs(low) < 1e-9  # stands on the ground


@pytest.mark.parametrize("category", CATEGORIES)
def test_true_contacts_really_touch_and_others_keep_clear(category):
    """Touching parts come within tau = 0.05 r (supp. A); others stay clearly beyond it."""
    from spsm.geometry import bounding_sphere_radius

    for s in spsm.load_toy(category, "val")[:8]:
        radius = [bounding_sphere_radius(p.mesh.vertices, p.centre) for p in s.parts]
        pts = [p.sample_points(1500, seed=i) for i, p in enumerate(s.parts)]
        from scipy.spatial import cKDTree

        trees = [cKDTree(p) for p in pts]
        for i in range(s.num_parts):
            for j in range(i + 1, s.num_parts):
                gap = trees[j].query(pts[i])[0].min()
                tau = 0.05 * (radius[i] + radius[j]) / 2
                if (i, j) in s.truth.contacts:
                    assert gap < tau, (s.name, i, j, gap)
                else:
                    assert gap > 1.25 * tau, (s.name, i, j, gap)


def test_toy_shape_builds_shapes_beyond_the_shipped_indices():
    from spsm.data.toy_io import toy_shape

    a, b = toy_shape("lamp", 100_000), toy_shape("lamp", 100_000)
    assert a.num_parts == b.num_parts and np.allclose(a.parts[0].mesh.vertices, b.parts[0].mesh.vertices)
