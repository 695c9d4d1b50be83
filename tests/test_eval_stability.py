"""Stab (Sec. 7): pybullet, one rigid compound on a plane, gravity and a push of 10 % of the weight."""

import numpy as np
import pytest
import trimesh
from helpers import box

import spsm
from spsm.evaluation import EvalShape, StabilityConfig, is_stable, stability_checks

pytest.importorskip("pybullet")


def test_a_box_on_the_plane_is_stable():
    result = stability_checks([EvalShape([box([0, 0, 0], [1, 0.5, 1])], ["box"])])[0]
    assert result.stable and result.reason == "stable"
    assert result.tilt_degrees < 1 and result.drift < 0.01


def test_a_tall_thin_pole_on_a_tiny_base_tips_when_pushed():
    pole = box([-0.02, 0, -0.02], [0.02, 1.0, 0.02])
    result = stability_checks([EvalShape([pole], ["pole"])])[0]
    assert not result.stable and result.reason in ("tipped", "drifted")
    # with no push it balances: it is the push that fails it
    assert is_stable([pole], StabilityConfig(push=0.0))


def test_a_t_on_one_leg_tips():
    leg = box([-0.03, 0, -0.03], [0.03, 0.8, 0.03])
    bar = box([-0.5, 0.8, -0.05], [0.5, 0.88, 0.05])
    assert not is_stable([leg, bar])
    # the same T with a wide foot stands
    foot = box([-0.5, -0.05, -0.3], [0.5, 0.0, 0.3])
    assert is_stable([leg, bar, foot])


def test_an_overhanging_l_falls_under_gravity_alone():
    post = box([0, 0, 0], [0.1, 1, 0.1])
    arm = box([0.1, 0.9, 0], [1.5, 1.0, 0.1])
    result = stability_checks([EvalShape([post, arm], ["post", "arm"])], StabilityConfig(push=0.0))[0]
    assert not result.stable and result.direction == ""  # failed while settling


def test_an_unrooted_shape_is_unstable():
    floating = [box([0, 0, 0], [1, 0.2, 1]), box([0, 0.6, 0], [1, 0.8, 1])]
    assert stability_checks([EvalShape(floating, ["a", "b"])])[0].reason == "not-rooted"


def test_a_tilted_shape_in_y_up_is_read_as_y_up():
    # a wide flat box lying flat is stable; the same box stood on its thin edge is not
    slab = box([0, 0, 0], [1.0, 0.05, 1.0])
    edge = box([0, 0, 0], [1.0, 1.0, 0.03])
    assert is_stable([slab]) and not is_stable([edge])


def test_toy_furniture_is_stable_and_deterministic():
    shapes = [spsm.load_toy(c, "test")[0] for c in ("chair", "table", "storage")]
    items = [EvalShape(s.meshes, [p.label for p in s.parts]) for s in shapes]
    first = stability_checks(items)
    assert all(r.stable for r in first)
    again = stability_checks(items[::-1])[::-1]
    assert [(r.tilt_degrees, r.drift) for r in first] == [(r.tilt_degrees, r.drift) for r in again]


def test_a_non_convex_part_stands_on_its_hull():
    # a U made as one mesh: its hull is a solid block, which stands
    u = trimesh.util.concatenate(
        [box([0, 0, 0], [0.1, 0.6, 0.5]), box([0.9, 0, 0], [1.0, 0.6, 0.5]), box([0, 0.5, 0], [1.0, 0.6, 0.5])]
    )
    assert is_stable([u])
    assert np.isfinite(u.convex_hull.volume)


def test_an_unknown_push_direction_is_refused():
    from spsm.errors import SpsmError

    with pytest.raises(SpsmError, match="push direction"):
        StabilityConfig(directions=("up",))
