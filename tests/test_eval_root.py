"""Root (Sec. 7): a contact path from the ground to every part, 2 % of the box diagonal tolerance."""

import numpy as np
from helpers import box

import spsm
from spsm.evaluation import RootConfig, contact_pairs, is_rooted, root_check


def test_a_stack_of_boxes_is_rooted():
    parts = [box([0, 0, 0], [1, 0.2, 1]), box([0.2, 0.2, 0.2], [0.8, 0.6, 0.8]), box([0.3, 0.6, 0.3], [0.7, 1.0, 0.7])]
    result = root_check(parts)
    assert result.rooted and result.grounded == [0] and result.contacts == [(0, 1), (1, 2)]


def test_a_floating_part_is_not_rooted():
    parts = [box([0, 0, 0], [1, 0.2, 1]), box([0.2, 0.5, 0.2], [0.8, 0.7, 0.8])]  # a 0.3 gap
    result = root_check(parts)
    assert not result.rooted and result.unreached == [1]


def test_the_tolerance_decides_a_small_gap():
    # diagonal = |(1, 0.5, 1)| = 1.5, so the tolerance is 0.03: a 0.01 gap touches, a 0.06 gap does not
    near = [box([0, 0, 0], [1, 0.2, 1]), box([0.4, 0.21, 0.4], [0.6, 0.5, 0.6])]
    far = [box([0, 0, 0], [1, 0.2, 1]), box([0.4, 0.26, 0.4], [0.6, 0.5, 0.6])]
    assert is_rooted(near) and not is_rooted(far)
    assert not is_rooted(near, RootConfig(tolerance=0.001))


def test_parts_side_by_side_on_the_ground_are_each_rooted():
    parts = [box([0, 0, 0], [0.2, 1, 0.2]), box([2, 0, 0], [2.2, 1, 0.2])]
    result = root_check(parts)
    assert result.rooted and result.grounded == [0, 1] and result.contacts == []


def test_a_part_inside_another_touches_it():
    parts = [
        box([0, 0, 0], [1, 1, 1]),
        box([0.4, 0.4, 0.4], [0.6, 0.6, 0.6]),
        box([0.45, 0.0, 0.45], [0.55, 0.3, 0.55]),
    ]
    assert (0, 1) in contact_pairs(parts)


def test_a_fixed_floor_leaves_a_hanging_lamp_unrooted():
    lamp = next(s for s in spsm.load_toy("lamp", "test") if s.truth.family == "hanging")
    assert is_rooted(lamp.meshes)  # resting on its shade: the lowest point is the ground
    assert not is_rooted(lamp.meshes, ground=0.0)  # the toy floor is far below it


def test_toy_chairs_are_rooted():
    shapes = spsm.load_toy("chair", "test")[:5]
    assert all(is_rooted(s.meshes) for s in shapes)
    # and removing a chair's seat leaves the back floating
    s = shapes[0]
    seat = [p.label for p in s.parts].index("seat")
    assert not is_rooted([m for i, m in enumerate(s.meshes) if i != seat])


def test_sampling_is_deterministic():
    s = spsm.load_toy("storage", "test")[0]
    assert contact_pairs(s.meshes) == contact_pairs(s.meshes)
    assert np.isclose(root_check(s.meshes).tolerance, 0.02 * np.linalg.norm(np.ptp(s.bounds, 0)))
