"""Whole runs of the assembly optimizer: schedule, reference agreement, batching, ground truth, export."""

from __future__ import annotations

import numpy as np
import pytest
import torch
import trimesh

import spsm
from spsm.assembly.matching import NearestMatcher, TreeMatcher
from spsm.assembly.mixed import swap_part
from spsm.assembly.objective import pose_points
from spsm.assembly.optimize import optimize
from spsm.assembly.problem import pack
from spsm.assembly.reference import reference_optimize
from spsm.assembly.schedule import SCALE, TRANSLATION, phase, total_iterations, translating
from spsm.assembly.starts import slot_centroid_start, start
from spsm.assembly.truth import centre_errors, in_place, worst_error

SHORT = spsm.AssemblyConfig(
    translation_iterations=30, alternating_iterations=40, alternate_every=10, rematch_every=1, restarts=0
)


def thin(graph, step: int):
    """The same graph with every ``step``-th slot point (still a valid graph; keeps slow loops short)."""
    import copy

    out = copy.copy(graph)
    out.slot_points = [p[::step] for p in graph.slot_points]
    out.slot_dists = [d[::step] for d in graph.slot_dists]
    return out


@pytest.fixture(scope="module")
def graphs():
    """A few real toy shapes of every category (kept small: the whole file runs in well under a minute)."""
    picks = {"lamp": [0, 1], "table": [0, 1], "chair": [0, 1], "storage": [0, 2]}
    return {f"{c}-{i}": spsm.extract_slot_graph(spsm.load_toy(c, "test")[i]) for c, ids in picks.items() for i in ids}


def test_schedule_is_the_papers():
    config = spsm.AssemblyConfig()
    assert total_iterations(config) == 1500
    assert {phase(i, config) for i in range(1000)} == {TRANSLATION}
    assert phase(1000, config) == SCALE and phase(1049, config) == SCALE
    assert phase(1050, config) == TRANSLATION and phase(1100, config) == SCALE and phase(1499, config) == TRANSLATION
    its = np.arange(1500)
    np.testing.assert_array_equal(translating(its, config), [phase(i, config) == TRANSLATION for i in its])


def test_vectorised_run_follows_the_reference_loop(graphs):
    g = thin(graphs["lamp-0"], 8)  # the reference loop is slow: fewer points, same structure
    t0 = start(g, "random", 0, seed=1, config=SHORT)
    run = optimize([g], [t0], SHORT, dtype=torch.float64)[0]
    t_ref, s_ref, curve = reference_optimize(g, t0, SHORT)
    np.testing.assert_allclose(run.curve, curve, rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose(run.translations, t_ref, atol=1e-7)
    np.testing.assert_allclose(run.scales, s_ref, atol=1e-7)


def test_reference_loop_follows_the_search_rule(graphs):
    """With the default rule (search again once a part has moved) both implementations search at
    the same iterations, so the runs agree as closely as with a search at every iteration."""
    g = thin(graphs["table-0"], 8)
    config = SHORT.replace(rematch_every=50, rematch_shift=0.002, rematch_gap=3, learning_rate=0.002)
    t0 = start(g, "slots", 0, seed=0, config=config) + 0.02
    run = optimize([g], [t0], config, dtype=torch.float64)[0]
    t_ref, s_ref, curve = reference_optimize(g, t0, config)
    np.testing.assert_allclose(run.curve, curve, rtol=1e-6, atol=1e-12)
    np.testing.assert_allclose(run.translations, t_ref, atol=1e-7)


def test_the_lowest_loss_pose_is_kept(graphs):
    g = thin(graphs["lamp-0"], 4)
    t0 = start(g, "random", 0, seed=1, config=SHORT)
    best, last = (optimize([g], [t0], SHORT.replace(keep_best=k), dtype=torch.float64)[0] for k in (True, False))
    np.testing.assert_array_equal(best.curve, last.curve)  # the same run ...
    assert best.objective <= last.objective  # ... returning its best pose
    g2 = graphs["chair-1"]  # converges, then wanders about the truth
    t0 = start(g2, "slots", 0, seed=0, config=SHORT)
    config = SHORT.replace(translation_iterations=300, rematch_every=50, learning_rate=0.005)
    best, last = (optimize([g2], [t0], config.replace(keep_best=k), dtype=torch.float64)[0] for k in (True, False))
    assert best.objective < 0.1 * last.objective
    assert best.objective + 100 * ((1 - best.scales) ** 4).sum() <= 1.01 * best.curve.min() + 1e-12


@pytest.mark.parametrize("scaled", [False, True])
def test_tree_and_block_searches_agree(graphs, scaled):
    p = pack(list(graphs.values()), torch.float64)
    rng = np.random.default_rng(0)
    t = torch.as_tensor(np.concatenate([g.part_centres for g in graphs.values()]))
    t = t + torch.as_tensor(rng.normal(0, 0.01, t.shape))
    s = torch.as_tensor(rng.uniform(0.8, 1.25, t.shape)) if scaled else torch.ones_like(t)
    world = pose_points(p, t, s)
    tree = TreeMatcher(p)
    a, b = NearestMatcher(p).at(t, s), tree.at(t, s)
    da = (world - world[a]).norm(dim=1)
    db = (world - world[b]).norm(dim=1)
    np.testing.assert_allclose(da.numpy(), db.numpy(), atol=1e-6)  # ties may pick different points
    # the cached trees serve a new pose: moved parts (same scales) and, once rebuilt, new scales
    t2, s2 = t + 0.02, s * torch.as_tensor(rng.uniform(0.9, 1.1, t.shape))
    world2 = pose_points(p, t2, s2)
    c, d = NearestMatcher(p).at(t2, s2), tree.at(t2, s2)
    dc, dd = ((world2 - world2[m]).norm(dim=1).numpy() for m in (c, d))
    np.testing.assert_allclose(dc, dd, atol=1e-6)


def test_batch_and_seed_determinism(graphs):
    config = SHORT.replace(rematch_every=50)
    a, b = graphs["lamp-1"], graphs["table-0"]
    alone = spsm.assemble(b, seed=3, config=config)
    together = spsm.assemble_many([a, b], seed=3, config=config)[1]
    again = spsm.assemble(b, seed=3, config=config)
    np.testing.assert_array_equal(alone.translations, again.translations)
    np.testing.assert_allclose(alone.translations, together.translations, atol=1e-5)


@pytest.mark.parametrize("early_stop", [None, 0.01])
def test_a_shapes_run_does_not_depend_on_its_batch(graphs, early_stop):
    """Each shape searches again by its own parts' motion, and a re-pack (shapes finishing early) keeps the
    matches: batched, a run is the run it makes alone, up to rounding (vectorised kernels treat an array's
    tail apart, and 500 iterations grow a last bit to ~1e-7; a batch-wide search rule moved poses by 1e-3)."""
    config = spsm.AssemblyConfig(
        translation_iterations=300, alternating_iterations=200, alternate_every=10, early_stop_tol=early_stop
    )
    names = ["lamp-0", "chair-0", "table-1", "storage-0"]
    gs = [graphs[n] for n in names]
    starts = [start(g, "random", 0, seed=0, config=config) for g in gs]
    together = optimize(gs, starts, config, dtype=torch.float64)
    for g, t0, run in zip(gs, starts, together):
        alone = optimize([g], [t0], config, dtype=torch.float64)[0]
        np.testing.assert_allclose(run.translations, alone.translations, rtol=0, atol=1e-6)
        np.testing.assert_allclose(run.scales, alone.scales, rtol=0, atol=1e-6)
        np.testing.assert_allclose(run.curve, alone.curve, rtol=1e-5, atol=1e-12)
    if early_stop:  # the shapes finished at different iterations, so the batch was re-packed on the way
        assert len({len(r.curve) for r in together}) > 1


def test_slot_start_is_close_without_the_world_pose(graphs):
    for name, g in graphs.items():
        t = slot_centroid_start(g)
        off = t - g.part_centres
        off -= off.mean(0)
        diag = np.linalg.norm(g.part_meshes[0].bounds[1] - g.part_meshes[0].bounds[0])
        assert np.isfinite(t).all() and np.linalg.norm(off, axis=1).max() < 0.2 * max(diag, 1), name


def test_ground_truth_reassembly(graphs):
    results = spsm.assemble_many(list(graphs.values()), seed=0)  # the paper's full schedule
    for name, a in zip(graphs, results):
        assert in_place(a), f"{name}: worst part-centre error {worst_error(a):.2%} of the diagonal"
        assert np.abs(a.scales - 1).max() < 0.05, name  # the scale prior keeps true parts true
        assert a.loss < 1e-2 and np.isfinite(a.loss_curve).all()
        assert a.mesh.bounds[0][1] == pytest.approx(0.0, abs=1e-9)  # placed on the ground


def test_fast_solver_puts_toy_shapes_in_place(graphs):
    results = spsm.assemble_many(list(graphs.values()), seed=0, config=spsm.FAST_ASSEMBLY)
    for name, a in zip(graphs, results):
        assert in_place(a), f"{name}: worst part-centre error {worst_error(a):.2%} of the diagonal"
        assert np.abs(a.scales - 1).max() < 0.05 and a.loss < 1e-6, name
        assert np.isfinite(a.loss_curve).all() and len(a.loss_curve) < 100, name  # steps, not 1500 iterations
        assert a.mesh.bounds[0][1] == pytest.approx(0.0, abs=1e-9)


def test_fast_solver_trajectory_and_errors(graphs):
    a = spsm.assemble(graphs["lamp-1"], config=spsm.FAST_ASSEMBLY, trajectory=True)
    assert a.trajectory[0][0] == 0 and len(a.trajectory) == len(a.loss_curve)  # one frame per step
    np.testing.assert_allclose(a.trajectory[-1][1], a.translations)
    with pytest.raises(ValueError, match="solver must be one of adam, gauss-newton, got 'sgd'"):
        spsm.AssemblyConfig(solver="sgd")  # refused when made, before any assembly


def test_random_start_is_the_papers_and_worse(graphs):
    g = thin(graphs["chair-0"], 3)
    config = spsm.AssemblyConfig(restarts=0, translation_iterations=300, alternating_iterations=0)
    slots = spsm.assemble(g, config=config)
    rand = spsm.assemble(g, config=config, init="random")
    assert rand.init == "random" and slots.init == "slots"
    assert worst_error(slots) < worst_error(rand)


def test_mixed_source_graph_needs_scale():
    g, s, _ = spsm.slots.extract_split("storage", "test", limit=2, progress=False)
    mixed = thin(swap_part(g[0], 5, g[1], 5), 3)  # a narrower shelf from another cabinet
    assert mixed.part_sources[5] == ("storage-test-0001", 5)
    config = spsm.AssemblyConfig(restarts=0, translation_iterations=300, alternating_iterations=200)
    moved = spsm.assemble(mixed, config=config.replace(alternating_iterations=0))
    scaled = spsm.assemble(mixed, config=config)
    assert np.all(moved.scales == 1)
    assert scaled.loss < 0.5 * moved.loss
    assert scaled.scales[5, 0] > 1.03  # the shelf is stretched along its width
    fast = spsm.assemble(mixed, config=spsm.FAST_ASSEMBLY.replace(restarts=0))
    assert fast.loss < 0.5 * moved.loss and fast.scales[5, 0] > 1.03


def test_trajectory_for_animation(graphs):
    a = spsm.assemble(graphs["lamp-1"], config=SHORT, trajectory=True, record_every=10)
    iterations = [f[0] for f in a.trajectory]
    assert iterations[0] == 0 and iterations[-1] == total_iterations(SHORT)
    np.testing.assert_allclose(a.trajectory[-1][1], a.translations)
    assert len(a.loss_curve) == total_iterations(SHORT)


def test_early_stopping_option(graphs):
    g = graphs["table-1"]
    a = spsm.assemble(g, config=spsm.AssemblyConfig(early_stop_tol=0.01))
    assert in_place(a) and np.count_nonzero(~np.isnan(a.loss_curve)) < 1500  # iterations actually run


def test_early_stopping_without_turns(graphs):
    # translation converging early with no alternating iterations left ends the run (it used to step past the curve)
    config = SHORT.replace(alternating_iterations=0, early_stop_tol=0.5, translation_iterations=100)
    a = spsm.assemble(graphs["table-1"], config=config)
    assert np.count_nonzero(~np.isnan(a.loss_curve)) < 100 and np.all(a.scales == 1)


@pytest.mark.parametrize("suffix", [".glb", ".obj", ".ply"])
def test_export_round_trip(graphs, tmp_path, suffix):
    a = spsm.assemble(graphs["lamp-1"], config=SHORT)
    path = a.export(tmp_path / f"lamp{suffix}")
    back = trimesh.load(path, force="mesh")
    assert len(back.vertices) == len(a.mesh.vertices)
    np.testing.assert_allclose(back.bounds, a.mesh.bounds, atol=1e-5)
    colours = {tuple(c) for c in np.asarray(back.visual.face_colors)[:, :3]}
    assert (31, 119, 180) in colours and (255, 127, 14) in colours  # part 0 blue, part 1 orange
    with pytest.raises(spsm.SpsmError, match="format must be one of"):
        a.export(tmp_path / "lamp.stl")


def test_centre_errors_remove_one_global_translation(graphs):
    g = graphs["table-0"]
    shifted = spsm.AssembledShape(g, g.part_centres + [0.3, -0.2, 1.0], np.ones((g.num_parts, 3)), 0.0, np.zeros(0))
    assert centre_errors(shifted).max() < 1e-12


def test_export_colours_are_the_viz_palette():
    from spsm.export import part_colour
    from spsm.viz.palette import PALETTE_RGB

    for i in range(25):
        np.testing.assert_allclose(part_colour(i), PALETTE_RGB[i % 20], atol=1e-6)
