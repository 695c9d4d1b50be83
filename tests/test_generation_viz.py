"""Replaying generation traces (spsm.generate.replay) and their pictures (spsm.viz.generation, the widget)."""

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest

import spsm
from spsm.generate import GenerationOptions
from spsm.generate.outliers import features_of
from spsm.generate.replay import candidate_entries, candidate_meshes, replay, replay_builder


@pytest.fixture(scope="module")
def model():
    try:
        return spsm.load_pretrained("table")
    except spsm.PretrainedMissing:
        pytest.skip("no shipped table checkpoint")


@pytest.fixture(scope="module")
def results(model):
    return model.attempts(range(8), 0, GenerationOptions())


@pytest.fixture(scope="module")
def accepted(results):
    done = [r for r in results if r.accepted and len(r.trace.steps) >= 2]
    if not done:
        pytest.skip("no accepted attempt with two steps for seed 0")
    return done[0]


def test_replay_reproduces_every_attempt(model, results):
    for r in results:
        frames = replay(r.trace, model.bank)
        assert len(frames) == len(r.trace.steps) + 1
        end = frames[-1].graph
        assert np.array_equal(end.contact_edges, r.graph.contact_edges)
        assert np.array_equal(end.features, r.graph.features)
        assert sorted(end.contacts) == sorted(r.graph.contacts)
        assert frames[-1].part_bank == list(r.builder.part_bank)
        # each step starts from the parts it says it had, and adds the part it chose
        for f, nxt in zip(frames[:-1], frames[1:]):
            assert f.graph.num_parts == f.trace.parts_before
            if f.trace.chosen is not None:
                assert nxt.graph.num_parts == f.graph.num_parts + 1
                assert nxt.part_bank[-1] == f.trace.chosen
                assert len(nxt.graph.contact_edges) == len(f.graph.contact_edges) + len(f.trace.edges)
        g, b = replay_builder(r.trace, model.bank)
        assert b.part_bank == list(r.builder.part_bank)


def test_replay_with_geometry_and_outlier_features(model, accepted):
    g, b = replay_builder(accepted.trace, model.bank)
    full = model.sources.hydrate(g, b)
    frames = replay(accepted.trace, model.bank, geometry=full)
    for f in frames:
        assert all(m is not None for m in f.graph.part_meshes)
    assert np.array_equal(features_of(frames[-1].graph), features_of(accepted.graph))
    meshes = candidate_meshes(frames, model.sources, top=2)
    assert sorted(meshes) == candidate_entries(frames, top=2)


def test_step_still_has_one_panel_per_step(model, accepted):
    from spsm.viz.generation import plot_generation_steps

    full = model.sources.hydrate(*replay_builder(accepted.trace, model.bank))
    frames = replay(accepted.trace, model.bank, geometry=full)
    fig = plot_generation_steps(frames, ncols=3, top=2)
    assert len(fig.axes) == len(accepted.trace.steps)
    gids = [[c.get_gid() for c in ax.collections] for ax in fig.axes]
    assert all("target-slots" in g for g in gids)
    assert all("chosen-edges" in g for g in gids)  # accepted: every step attached a part
    with pytest.raises(ValueError, match="no meshes"):
        plot_generation_steps(replay(accepted.trace, model.bank))


def test_outlier_pictures(model, results):
    from spsm.viz.generation import plot_decisions, plot_outlier_features

    rows = [features_of(g) for g in model.bank.graphs if g.num_parts == model.outliers.sizes[0]][:5]
    fig, ax = plot_outlier_features(rows)
    assert len(ax.images) == 1
    with pytest.raises(ValueError):
        plot_outlier_features(np.zeros((2, 4)))
    fig, ax = plot_decisions({"accepted": [0.1, 0.2], "rejected as outlier": [-0.3]})
    assert len(ax.collections) == 2


def test_widget_slider_runs_over_the_steps(model, accepted):
    pytest.importorskip("pythreejs")
    from spsm.viz.widgets import GenerationView, show_generation

    full = model.sources.hydrate(*replay_builder(accepted.trace, model.bank))
    frames = replay(accepted.trace, model.bank, geometry=full)
    meshes = candidate_meshes(frames, model.sources, top=2)
    view = show_generation(frames, meshes, top=2)
    assert isinstance(view, GenerationView)
    slider = view.controls["step"]
    steps = len(accepted.trace.steps)
    assert slider.min == 0 and slider.max == steps
    assert "0x" not in repr(view)
    first = accepted.trace.steps[0]
    assert sum(d.visible for d in view.objects["slot_dots"]) == len(first.v_target)
    assert sum(p.visible for p in view.objects["parts"]) == first.parts_before + 1
    view.show_step(steps)  # the end: every part, no target slot
    assert all(p.visible for p in view.objects["parts"])
    assert not any(d.visible for d in view.objects["slot_dots"])
    assert not any(g.visible for g in view.objects["candidates"].values())
