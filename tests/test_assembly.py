"""The Sec. 6 objective: hand-computed values, gradients, reference vs vectorised, degenerate graphs."""

from __future__ import annotations

import numpy as np
import pytest
import torch

import spsm
from spsm.assembly import gauss_newton as gn
from spsm.assembly.matching import NearestMatcher
from spsm.assembly.objective import loss_and_grad, objective, pose_points, reference_matches, reference_objective
from spsm.assembly.problem import pack
from spsm.slots.graph import SlotGraph, part_edges_for

F64 = torch.float64


def make_graph(points_a, dists_a, points_b, dists_b, name="pair") -> SlotGraph:
    """Two unit boxes, one contact: slot 0 on part 0 touches slot 1 on part 1."""
    import trimesh

    box = trimesh.creation.box()
    slot_part = np.array([0, 1])
    return SlotGraph(
        part_centres=np.zeros((2, 3)),
        part_extents=np.ones((2, 3)),
        part_labels=["a", "b"],
        part_meshes=[box, box],
        part_sources=[(name, 0), (name, 1)],
        slot_part=slot_part,
        slot_other=np.array([1, 0]),
        features=np.zeros((2, 12), np.float32),
        slot_points=[np.asarray(points_a, np.float32).reshape(-1, 3), np.asarray(points_b, np.float32).reshape(-1, 3)],
        slot_dists=[np.asarray(dists_a, np.float32).ravel(), np.asarray(dists_b, np.float32).ravel()],
        contact_edges=np.array([[0, 1]]),
        part_edges=part_edges_for(slot_part),
        name=name,
    )


@pytest.fixture(scope="module")
def lamp_graph():
    return spsm.extract_slot_graph(spsm.load_toy("lamp", "test")[0])


@pytest.fixture(scope="module")
def table_graph():
    return spsm.extract_slot_graph(spsm.load_toy("table", "test")[0])


def test_hand_computed_pair():
    # p = 0 on part 0 and q = (0.25, 0, 0) on part 1; part 1 at x = 1 scaled by 2 along x:
    # T_1 q = (1.5, 0, 0), so |T_0 p - T_1 q| = 1.5, and the other way round too.
    g = make_graph([[0, 0, 0]], [0.5], [[0.25, 0, 0]], [1.0])
    t = torch.tensor([[0.0, 0, 0], [1.0, 0, 0]], dtype=F64)
    s = torch.tensor([[1.0, 1, 1], [2.0, 1, 1]], dtype=F64)
    expected = (1.5 - 0.5) ** 2 + (1.5 - 1.0) ** 2
    assert float(objective(pack([g], F64), t, s)[0]) == pytest.approx(expected)
    assert float(reference_objective(g, t, s)) == pytest.approx(expected)


def test_min_picks_the_nearest_partner_point():
    # p = 0 against q in {(3,0,0), (0,2,0)}: the min is 2, residual 2 - 0 = 2; q's own terms: 3 and 2.
    g = make_graph([[0, 0, 0]], [0.0], [[3, 0, 0], [0, 2, 0]], [0.0, 0.0])
    t, s = torch.zeros(2, 3, dtype=F64), torch.ones(2, 3, dtype=F64)
    assert float(objective(pack([g], F64), t, s)[0]) == pytest.approx(4 + 9 + 4)


@pytest.mark.parametrize("fixture", ["lamp_graph", "table_graph"])
def test_loss_is_zero_at_the_ground_truth(fixture, request):
    g = request.getfixturevalue(fixture)
    t = torch.as_tensor(g.part_centres, dtype=F64)
    s = torch.ones_like(t)
    points = sum(len(p) for p in g.slot_points)
    assert float(objective(pack([g], F64), t, s)[0]) / points < 1e-12
    assert float(reference_objective(g, t, s)) / points < 1e-12


def random_pose(g, seed, spread=0.02, scale_spread=0.05):
    rng = np.random.default_rng(seed)
    t = torch.as_tensor(g.part_centres + rng.normal(0, spread, g.part_centres.shape), dtype=F64)
    s = torch.as_tensor(1 + rng.normal(0, scale_spread, g.part_centres.shape), dtype=F64)
    return t, s


def test_reference_and_vectorised_losses_are_equal(lamp_graph, table_graph):
    graphs = [lamp_graph, table_graph]
    poses = [random_pose(g, k) for k, g in enumerate(graphs)]
    t = torch.cat([p[0] for p in poses])
    s = torch.cat([p[1] for p in poses])
    batched = objective(pack(graphs, F64), t, s)
    for k, (g, (tk, sk)) in enumerate(zip(graphs, poses)):
        assert float(batched[k]) == pytest.approx(float(reference_objective(g, tk, sk)), rel=1e-10)
    # float32 search and float32 sums agree to float32 precision
    single = objective(pack(graphs, torch.float32), t.float(), s.float())
    np.testing.assert_allclose(single.numpy(), batched.numpy(), rtol=1e-4)


def test_gradients_match_autograd_and_finite_differences(table_graph):
    g = table_graph
    t, s = random_pose(g, 3)
    p = pack([g], F64)
    match = NearestMatcher(p)(pose_points(p, t, s))
    weight = 100.0
    _, g_t, g_s = loss_and_grad(p, t, s, match, weight)
    # autograd of the per-contact reference (plus the same prior)
    tt, ss = t.clone().requires_grad_(), s.clone().requires_grad_()
    (reference_objective(g, tt, ss) + weight * ((1 - ss) ** 4).sum()).backward()
    np.testing.assert_allclose(g_t.numpy(), tt.grad.numpy(), rtol=1e-7, atol=1e-9)
    np.testing.assert_allclose(g_s.numpy(), ss.grad.numpy(), rtol=1e-7, atol=1e-9)

    # central finite differences of the exact objective (nearest neighbours searched again)
    def f(t_, s_):
        return float(objective(p, t_, s_)[0]) + weight * float(((1 - s_) ** 4).sum())

    h = 1e-6
    for i, axis in [(0, 0), (1, 1), (2, 2), (len(t) - 1, 0)]:
        for param, grad in ((t, g_t), (s, g_s)):
            plus, minus = param.clone(), param.clone()
            plus[i, axis] += h
            minus[i, axis] -= h
            args_p = (plus, s) if param is t else (t, plus)
            args_m = (minus, s) if param is t else (t, minus)
            fd = (f(*args_p) - f(*args_m)) / (2 * h)
            assert fd == pytest.approx(float(grad[i, axis]), rel=1e-4, abs=1e-7)


def test_gauss_newton_system_is_the_objectives_gradient(table_graph):
    """The solver's gradient is half the autograd gradient of the per-contact loop (same matches),
    and its curvature is symmetric positive semi-definite."""
    g, weight = table_graph, 100.0
    t, s = random_pose(g, 5)
    prob = gn._Problem(g)
    sub = prob.rows(None)
    st = gn._State(prob, sub, t.numpy().copy(), s.numpy().copy(), weight)
    H, grad = gn._system(prob, sub, st, weight)
    tt, ss = t.clone().requires_grad_(), s.clone().requires_grad_()
    loss = reference_objective(g, tt, ss, reference_matches(g, t, s)) + weight * ((1 - ss) ** 4).sum()
    loss.backward()
    assert st.loss == pytest.approx(float(loss.detach()), rel=1e-10)
    np.testing.assert_allclose(
        grad, 0.5 * np.concatenate([tt.grad.numpy().ravel(), ss.grad.numpy().ravel()]), rtol=1e-7, atol=1e-10
    )
    np.testing.assert_allclose(H, H.T, atol=1e-12)
    assert np.linalg.eigvalsh(H).min() > -1e-9 * np.abs(H).max()


def test_coarse_rows_are_an_even_spread_of_each_slot(table_graph):
    prob = gn._Problem(table_graph)
    sub = prob.rows(16)
    np.testing.assert_array_equal(sub.count, np.minimum(prob.count, 16))
    for k, sl in enumerate(sub.slices):
        rows = sub.rows[sl]
        assert np.all(np.diff(rows) > 0) and rows[0] == prob.start[k] and rows[-1] == prob.start[k] + prob.count[k] - 1
    assert sub.share == pytest.approx(len(prob.points) / len(sub.rows))
    assert len(prob.rows(None).rows) == len(prob.points)


def test_gauss_newton_step_lowers_the_objective_on_a_hand_case():
    """Two 5 x 5 grids that touch (d_o = 0), the second part moved off: one damped step lands
    next to the truth, and every accepted step lowers the exact Sec. 6 objective."""
    grid = np.stack(np.meshgrid(np.linspace(-0.5, 0.5, 5), [0.0], np.linspace(-0.5, 0.5, 5)), -1).reshape(-1, 3)
    g = make_graph(grid, np.zeros(25), grid, np.zeros(25), name="grids")
    prob = gn._Problem(g)
    sub = prob.rows(None)
    t0 = np.array([[0.0, 0, 0], [0.04, 0.1, -0.03]])
    st = gn._State(prob, sub, t0, np.ones((2, 3)), 100.0)
    one = gn._phase(prob, sub, st, np.arange(6), spsm.FAST_ASSEMBLY.replace(gn_iterations=1), lambda *_: None)

    def exact(state):
        return float(objective(pack([g], F64), torch.as_tensor(state.t), torch.as_tensor(state.s))[0])

    assert exact(one) == pytest.approx(one.objective, rel=1e-12)
    assert exact(one) < 0.05 * exact(st)
    offset = (one.t[1] - one.t[0]) - (t0[1] - t0[0])
    assert abs(offset[1] + 0.1) < 1e-3  # the normal gap closed in one step
    curve = [st.loss]
    full = gn._phase(prob, sub, st, np.arange(6), spsm.FAST_ASSEMBLY, lambda state, rows: curve.append(state.loss))
    assert np.all(np.diff(curve) < 0) and full.loss < 1e-10


def test_degenerate_graphs_give_no_nan():
    cases = {
        "one point each": make_graph([[0, 0, 0]], [0.0], [[0, 0, 0]], [0.0]),  # coincident points
        "tiny slot": make_graph([[0.1, 0, 0]], [0.0], np.random.default_rng(0).normal(0, 0.1, (50, 3)), np.zeros(50)),
        "coincident points": make_graph(np.zeros((5, 3)), np.zeros(5), np.zeros((5, 3)), np.zeros(5)),
    }
    config = spsm.AssemblyConfig(translation_iterations=40, alternating_iterations=20, alternate_every=10)
    for name, g in cases.items():
        t, s = torch.zeros(2, 3, dtype=F64), torch.ones(2, 3, dtype=F64)
        p = pack([g], F64)
        match = NearestMatcher(p)(pose_points(p, t, s))
        loss, g_t, g_s = loss_and_grad(p, t, s, match, 100.0)
        assert torch.isfinite(loss).all() and torch.isfinite(g_t).all() and torch.isfinite(g_s).all(), name
        tt, ss = t.clone().requires_grad_(), s.clone().requires_grad_()
        reference_objective(g, tt, ss).backward()
        assert torch.isfinite(tt.grad).all() and torch.isfinite(ss.grad).all(), name
        for init in ("slots", "random"):
            for cfg in (config, spsm.FAST_ASSEMBLY):
                a = spsm.assemble(g, config=cfg, init=init)
                assert np.isfinite(a.translations).all() and np.isfinite(a.scales).all() and np.isfinite(a.loss), name


def test_unattached_slot_is_refused(lamp_graph):
    g = make_graph([[0, 0, 0]], [0.0], [[0, 0, 0]], [0.0], name="loose")
    g.contact_edges = np.zeros((0, 2), np.int64)
    with pytest.raises(spsm.GraphError, match="slot 0 on part 0 is not attached"):
        spsm.assemble(g)
    clique = lamp_graph.clique(1)  # a part clique: slots without their partners
    with pytest.raises(spsm.GraphError, match="not attached"):
        spsm.assemble(clique)
    assert issubclass(spsm.GraphError, ValueError)


def test_empty_slot_is_refused():
    g = make_graph(np.zeros((0, 3)), np.zeros(0), [[0, 0, 0]], [0.0], name="empty")
    with pytest.raises(spsm.GraphError, match="slot 0 has no points"):
        spsm.assemble(g)
