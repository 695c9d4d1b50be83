"""Symmetry detection and pruning (supp. A) on hand-built parts with known answers."""

import math

from helpers import box, shape

from spsm.config import ExtractionConfig
from spsm.data.primitives import BOX, primitive_mesh
from spsm.slots.extract import part_clouds
from spsm.slots.symmetry import detect_symmetry_groups, prune_symmetry_groups

TOL = ExtractionConfig().symmetry_tolerance


def groups_of(*meshes):
    s = shape(*meshes)
    return detect_symmetry_groups(part_clouds(s, ExtractionConfig(points_per_part=1500)), TOL)


def test_translated_copies_form_one_translation_group():
    legs = [box((x, 0, z), (x + 0.04, 0.4, z + 0.04)) for x in (0, 0.5) for z in (0, 0.3)]
    g = dict((k, m) for k, m in groups_of(*legs) if k == "translation")
    assert g == {"translation": (0, 1, 2, 3)}


def test_a_rectangle_of_legs_is_not_four_fold_rotational():
    legs = [box((x, 0, z), (x + 0.04, 0.4, z + 0.04)) for x in (0, 0.5) for z in (0, 0.3)]
    assert not [k for k, _ in groups_of(*legs) if k == "rotation-y4"]


def test_quarter_turned_feet_are_rotational_and_win_pruning():
    feet = [
        primitive_mesh(BOX, [0.15 * math.cos(a), 0.02, -0.15 * math.sin(a), 0.25, 0.04, 0.04, 0, a])
        for a in (math.pi / 4 + k * math.pi / 2 for k in range(4))
    ]
    raw = groups_of(*feet)
    assert ("rotation-y4", (0, 1, 2, 3)) in raw
    assert ("reflection-x", (0, 1)) in raw and ("translation", (0, 2)) in raw
    assert prune_symmetry_groups(raw) == [("rotation-y4", (0, 1, 2, 3))]


def test_splayed_legs_are_mirror_images_not_translates():
    a = primitive_mesh(BOX, [-0.3, 0.2, 0, 0.04, 0.4, 0.04, 0.2, 0])
    b = primitive_mesh(BOX, [0.3, 0.2, 0, 0.04, 0.4, 0.04, -0.2, 0])
    assert groups_of(a, b) == [("reflection-x", (0, 1))]


def test_different_parts_are_not_symmetric():
    a = box((0, 0, 0), (0.04, 0.4, 0.04))
    b = box((0.5, 0, 0), (0.5 + 0.04, 0.44, 0.04))  # 10% longer
    assert groups_of(a, b) == []


def test_pruning_prefers_larger_groups_then_translation_rotation_reflection():
    groups = [
        ("reflection-x", (0, 1)),
        ("translation", (0, 1)),
        ("rotation-y4", (2, 3, 4, 5)),
        ("translation", (2, 3)),
        ("reflection-z", (6, 7)),
        ("rotation-y4", (6, 7, 8, 9)),
        ("translation", (6, 7, 8, 9)),
    ]
    assert prune_symmetry_groups(groups) == [
        ("translation", (0, 1)),
        ("rotation-y4", (2, 3, 4, 5)),
        ("translation", (6, 7, 8, 9)),
    ]
    # rotation beats reflection at equal size
    assert prune_symmetry_groups([("reflection-y", (0, 1)), ("rotation-y4", (0, 1))]) == [("rotation-y4", (0, 1))]
