"""spsm.nn.inspect_* (what notebooks 02-05 show) and the pictures drawn from it."""

from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
import torch  # noqa: E402

import spsm  # noqa: E402
from spsm.errors import SpsmError  # noqa: E402
from spsm.metrics.modules import attach_accuracy, average_rank, edge_accuracy  # noqa: E402
from spsm.nn import (  # noqa: E402
    SlotGraphEncoder,
    batch_graphs,
    inspect_encoder,  # noqa: E402
    inspect_graph,  # noqa: E402
    inspect_how,  # noqa: E402
    inspect_what,  # noqa: E402
    inspect_where,  # noqa: E402
)
from spsm.nn.checkpoint_path import checkpoint_path  # noqa: E402
from spsm.nn.how import HowModule  # noqa: E402
from spsm.nn.what import WhatModule  # noqa: E402
from spsm.nn.where import WhereModule  # noqa: E402
from spsm.slots.cache import toy_graphs as cached_graphs  # noqa: E402
from spsm.train.loop import bank_of  # noqa: E402
from spsm.train.samples import fixed_steps, make_step  # noqa: E402
from spsm.viz import still  # noqa: E402

SMALL = dict(node_dim=16, graph_dim=16)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def table():
    """A 3-part pedestal table: top - column - foot, 4 slots in a chain."""
    return spsm.extract_slot_graph(spsm.load_toy("table", "test")[16])


@pytest.fixture(scope="module")
def chairs():
    graphs = cached_graphs("chair", "test")[:6]
    return graphs, fixed_steps(graphs, 8, 2), bank_of(graphs)


@pytest.fixture(scope="module")
def modules():
    torch.manual_seed(0)
    return {
        "where": WhereModule(rounds=2, **SMALL).eval(),
        "what": WhatModule(rounds=2, clique_rounds=2, emb_dim=4, components=3, **SMALL).eval(),
        "how": HowModule(rounds=2, clique_rounds=2, **SMALL).eval(),
    }


# ------------------------------------------------------------------------------ encoder
def test_trace_equals_the_encoders_forward(table, chairs):
    torch.manual_seed(0)
    enc = SlotGraphEncoder(4, highlight=1).eval()
    graphs = [table, chairs[0][0]]
    hl = [np.eye(g.num_slots, 1, dtype=np.float32) for g in graphs]
    subset = np.concatenate([h[:, 0] > 0 for h in hl])
    b = batch_graphs(graphs, highlights=hl)
    nodes, graph, sub = enc(b, subset=torch.from_numpy(subset))
    tr = inspect_encoder.trace_encoder(enc, b, subset=subset)
    assert torch.allclose(tr.nodes, nodes, atol=1e-6) and torch.allclose(tr.graph, graph, atol=1e-6)
    assert torch.allclose(tr.subset, sub, atol=1e-6)
    assert tr.kinds == ["part", "contact", "part", "contact"] and len(tr.h) == 5 and len(tr.readouts) == 3
    # each round's messages: one per directed edge of that round's kind
    n_pe = sum(len(g.part_edges) for g in graphs)
    n_ce = sum(len(g.contact_edges) for g in graphs)
    assert [m.shape[0] for m in tr.messages] == [2 * n_pe, 2 * n_ce, 2 * n_pe, 2 * n_ce]
    names = [n for n, _ in tr.shapes()]
    assert names[0] == "x" and names[-1] == "h_G = f_graph(readouts)"
    assert dict(tr.shapes())["x"] == (table.num_slots + chairs[0][0].num_slots, 13)


def test_trace_of_the_tiny_table_has_readable_shapes(table):
    torch.manual_seed(0)
    tr = inspect_encoder.trace_encoder(SlotGraphEncoder(4).eval(), table)
    shapes = dict(tr.shapes())
    assert shapes["x"] == (4, 12) and shapes["h^0 = f_init(x)"] == (4, 64)
    assert shapes["round 1 (part edges) messages"] == (2, 64)  # one part edge, both ways
    assert shapes["round 2 (contact edges) messages"] == (4, 64)  # two contact edges, both ways
    assert shapes["h_u = f_node(h^0, h^2, h^4)"] == (4, 64) and shapes["h_G = f_graph(readouts)"] == (1, 128)


def test_receptive_field_is_what_the_alternating_edges_predict(table, chairs):
    torch.manual_seed(0)
    enc = SlotGraphEncoder(6).eval()
    # the chain 0 -c- 1 -p- 2 -c- 3: slot 0's news reaches slot k after round k
    want = inspect_encoder.reachable(table, 0, 4)
    assert want.astype(int).tolist() == [[1, 0, 0, 0], [1, 0, 0, 0], [1, 1, 0, 0], [1, 1, 1, 0], [1, 1, 1, 1]]
    assert np.array_equal(inspect_encoder.receptive_field(SlotGraphEncoder(4).eval(), table, 0), want)
    chair = chairs[0][0]
    for slot in (0, chair.num_slots - 1):
        assert np.array_equal(
            inspect_encoder.receptive_field(enc, chair, slot), inspect_encoder.reachable(chair, slot, 6)
        )


def test_rounds_to_reach_all(table, chairs):
    assert inspect_encoder.rounds_to_reach_all(table).tolist() == [4, 2, 2, 4]
    g = chairs[0][0]
    need = inspect_encoder.rounds_to_reach_all(g)
    for s in (0, 5):
        r = inspect_encoder.reachable(g, s, int(need[s]))
        assert r[-1].all() and not r[-2].all()
    lonely = inspect_encoder.permute_slots(table, [0, 1, 2, 3])
    lonely.contact_edges = lonely.contact_edges[:1]  # the foot falls off
    assert inspect_encoder.rounds_to_reach_all(lonely, max_rounds=8).tolist() == [-1, -1, -1, -1]


def test_permute_slots_keeps_the_graph_and_its_feature(table):
    perm = [2, 0, 3, 1]
    g = inspect_encoder.permute_slots(table, perm)
    assert np.array_equal(g.features, table.features[perm]) and g.num_slots == table.num_slots
    old = {tuple(sorted(perm[v] for v in e)) for e in g.contact_edges.tolist()}
    assert old == {tuple(sorted(e)) for e in table.contact_edges.tolist()}
    assert all(a < b for a, b in g.part_edges)
    assert np.array_equal(inspect_encoder.permute_slots(g, np.argsort(perm)).features, table.features)
    torch.manual_seed(0)
    enc = SlotGraphEncoder(4).eval()
    n1, f1, _ = enc(batch_graphs([table]))
    n2, f2, _ = enc(batch_graphs([g]))
    assert torch.allclose(f1, f2, atol=1e-5) and torch.allclose(n1[perm], n2, atol=1e-5)
    with pytest.raises(SpsmError):
        inspect_encoder.permute_slots(table, [0, 0, 1, 2])


# ------------------------------------------------------------------------------ where
def test_rollout_chooses_what_select_chooses(modules, chairs):
    where = modules["where"]
    for s in chairs[1]:
        for first in (None, int(s.target_slots[0])):
            chosen, conts, nexts = where.select(s.graph, s.partial_slots, s.unattached(), first=first)
            ro = inspect_where.where_rollout(where, s.graph, s.partial_slots, s.unattached(), first=first)
            assert [r.pick for r in ro[:-1]] == chosen[(first is not None) :] and ro[-1].pick is None
            assert ro[-1].chosen == chosen
            assert np.allclose([r.p_continue for r in ro], conts, atol=1e-6)
            assert np.allclose([r.p_next[r.pick] for r in ro[:-1]], nexts, atol=1e-6)
            for r in ro:
                assert math.isclose(sum(r.p_next.values()), 1.0, rel_tol=1e-5) or not r.p_next
                assert not set(r.p_next) & set(r.chosen)
                assert set(r.p_next) <= set(map(int, s.unattached()))


def test_rollout_agrees_with_attach_accuracy(modules, chairs):
    where, steps = modules["where"], chairs[1]
    hits = [
        set(
            inspect_where.where_rollout(where, s.graph, s.partial_slots, s.unattached(), first=s.target_slots[0])[
                -1
            ].chosen
        )
        == set(map(int, s.target_slots))
        for s in steps
    ]
    assert 100.0 * np.mean(hits) == pytest.approx(attach_accuracy(where, steps))
    assert inspect_where.attach_hits(where, steps) == hits


def test_where_factors_multiply_to_the_training_likelihood(modules, chairs):
    where = modules["where"]
    for s in chairs[1]:
        order = np.random.default_rng(5).permutation(s.target_slots)  # the order WhereModule.loss draws
        factors = inspect_where.where_factors(where, s, order)
        assert len(factors) == 2 * len(s.target_slots) + 1
        assert factors[-1][0].startswith("1 - p_cont")
        nll = -sum(math.log(v) for _, v in factors)
        assert nll == pytest.approx(float(where.loss([s], np.random.default_rng(5)).detach()), rel=1e-4)


# ------------------------------------------------------------------------------ what
def test_rank_bank_agrees_with_average_rank(modules, chairs):
    what, (_, steps, bank) = modules["what"], chairs
    x = inspect_what.bank_embeddings(what, bank)
    for s in steps:
        r = inspect_what.rank_bank(what, s, bank, embeddings=x)
        assert 100.0 * r.percentile == pytest.approx(average_rank(what, [s], bank), abs=1e-4)  # float32 mean
        assert bank[r.true_index].name == f"{s.graph.name}[{s.target_part}]"
        assert r.order[r.true_position] == r.true_index
        assert np.all(np.diff(r.nll[r.order]) >= 0)  # best (lowest NLL) first
        assert sorted(r.order.tolist()) == list(range(len(bank)))
    per_step = [inspect_what.rank_bank(what, s, bank).percentile for s in steps]
    assert 100.0 * np.mean(per_step) == pytest.approx(average_rank(what, steps, bank), abs=1e-4)


def test_rank_bank_without_the_target_in_the_bank(modules, chairs):
    _, steps, bank = chairs
    s = steps[0]
    name = f"{s.graph.name}[{s.target_part}]"
    r = inspect_what.rank_bank(modules["what"], s, [c for c in bank if c.name != name])
    assert r.true_index == -1 and r.true_position == -1 and math.isnan(r.percentile)


def test_fig4_positions_and_labels():
    r = inspect_what.Ranking(np.arange(200), np.zeros(200), 0, 0, 1.0)
    assert [r.position_of(k) for k in inspect_what.FIG4_RANKS] == [0, 1, 4, 24, 100]
    assert [inspect_what.rank_label(k) for k in inspect_what.FIG4_RANKS] == ["1st", "2nd", "5th", "25th", "50%"]
    assert [inspect_what.rank_label(k) for k in (3, 11, 12, 21, 22, 101)] == [
        "3rd",
        "11th",
        "12th",
        "21st",
        "22nd",
        "101st",
    ]
    assert inspect_what.Ranking(np.arange(3), np.zeros(3), 0, 0, 1.0).position_of(25) == 2  # clipped to the bank


def test_with_meshes_fills_point_free_graphs_from_the_toy_shapes(chairs):
    graphs, steps, bank = chairs
    shapes = spsm.load_toy("chair", "test")
    g = inspect_graph.with_meshes(graphs[0], shapes)
    assert all(m is not None for m in g.part_meshes) and graphs[0].part_meshes[0] is None
    assert g.part_meshes[3] is shapes[0].parts[3].mesh
    c = inspect_graph.with_meshes(bank[5], shapes)
    name, part = bank[5].part_sources[0]
    assert c.part_meshes[0] is {s.name: s for s in shapes}[name].parts[part].mesh
    s = inspect_graph.with_meshes(steps[0], shapes)
    assert s.graph.part_meshes[0] is not None and np.array_equal(s.target_slots, steps[0].target_slots)
    with pytest.raises(SpsmError):
        inspect_graph.with_meshes(graphs[0], spsm.load_toy("chair", "train")[:2])


def test_retrieval_row_is_gt_then_the_fig4_ranks(modules, chairs):
    _, steps, bank = chairs
    shapes = spsm.load_toy("chair", "test")
    r = inspect_what.rank_bank(modules["what"], steps[0], bank)
    row = inspect_what.retrieval_row(r, bank, shapes)
    assert [c.title for c in row][1:] == ["1st", "2nd", "5th", "25th", "50%"]
    assert row[0].is_target and row[0].position == r.true_position
    assert row[0].clique.name == bank[r.true_index].name
    assert [c.position for c in row[1:]] == [r.position_of(k) for k in inspect_what.FIG4_RANKS]
    assert row[1].nll <= row[2].nll <= row[3].nll <= row[4].nll <= row[5].nll
    assert all(c.clique.part_meshes[0] is not None for c in row)


def test_checkpoint_path_finds_either_layout_and_prefers_what_spsm_train_writes(tmp_path):
    (tmp_path / "chair").mkdir(parents=True)
    (tmp_path / "chair" / "modules.pt").write_bytes(b"x")
    (tmp_path / "chair.pt").write_bytes(b"x")
    (tmp_path / "lamp.pt").write_bytes(b"x")
    assert checkpoint_path("chair", tmp_path) == tmp_path / "chair" / "modules.pt"
    assert checkpoint_path("lamp", tmp_path) == tmp_path / "lamp.pt"
    with pytest.raises(SpsmError, match="spsm train"):
        checkpoint_path("table", tmp_path)


def test_slot_label(table):
    assert (
        inspect_graph.slot_label(table, 0) == "0 top>column" and inspect_graph.slot_label(table, 3) == "3 foot>column"
    )


# ------------------------------------------------------------------------------ pictures
def _gid(ax, gid):
    return [a for a in ax.get_children() if a.get_gid() == gid]


def test_message_rounds_picture_highlights_each_rounds_edges(table):
    known = inspect_encoder.reachable(table, 0, 4)
    fig, axes = still.plot_message_rounds(table, 4, source=0, known=known)
    panels = [ax for row in axes for ax in row][:5]
    assert not [a for a in panels[0].get_children() if (a.get_gid() or "").startswith("active")]
    for t in range(1, 5):
        (line,) = _gid(panels[t], f"active:{t}")
        want = table.part_edges if t % 2 else table.contact_edges
        assert len(line.get_segments()) == len(want)
        assert ("part" if t % 2 else "contact") in panels[t].get_title()
        (dots,) = _gid(panels[t], f"slots:{t}")
        filled = np.array([not np.allclose(c[:3], 1.0) for c in dots.get_facecolors()])
        assert np.array_equal(filled, known[t])


def test_schematic_layout_puts_slots_inside_their_part(table):
    pos, centres, r = still.schematic_layout(table)
    assert pos.shape == (4, 2) and centres.shape == (3, 2)
    assert np.all(np.linalg.norm(pos - centres[table.slot_part], axis=1) < r)
    assert np.ptp(centres[:, 0]) > 0  # a chain is laid out left to right


def test_pair_matrix_plot_has_the_matrix_shape_and_marks():
    m = np.array([[0.9, 0.1, 0.2], [0.05, 0.3, 0.8]])
    fig, ax = still.plot_pair_matrix(m, ["a", "b"], ["x", "y", "z"], truth=[(0, 0), (1, 2)], chosen=[(0, 0), (1, 1)])
    (im,) = _gid(ax, "pairs")
    assert im.get_array().shape == (2, 3) and np.allclose(im.get_array(), m)
    assert sorted(t.get_text() for t in ax.texts) == sorted(f"{v:.2f}" for v in m.ravel())
    assert len(_gid(ax, "truth")) == 2 and len(_gid(ax, "chosen")[0].get_offsets()) == 2
    assert [t.get_text() for t in ax.get_yticklabels()] == ["a", "b"]
    with pytest.raises(ValueError):
        still.plot_pair_matrix(np.zeros(3))


def test_where_rollout_picture(modules, chairs):
    shapes = spsm.load_toy("chair", "test")
    s = inspect_graph.with_meshes(chairs[1][2], shapes)
    ro = inspect_where.where_rollout(
        modules["where"], s.graph, s.partial_slots, s.unattached(), first=s.target_slots[0]
    )
    fig, axes = still.plot_where_rollout(s, ro)
    assert len(axes) == len(ro)
    for k, (ax, st) in enumerate(zip(axes, ro)):
        assert f"p_continue = {st.p_continue:.2f}" in ax.get_title()
        if not st.p_next:  # nothing left to choose
            assert not _gid(ax, f"p-next:{k}")
            continue
        (dots,) = _gid(ax, f"p-next:{k}")
        assert len(dots.get_offsets()) == len(st.p_next)
        assert np.allclose(np.sort(dots.get_array()), np.sort(list(st.p_next.values())))
    with pytest.raises(ValueError, match="with_meshes"):
        still.plot_where_rollout(chairs[1][2], ro)


def test_retrieval_still_and_widget(modules, chairs):
    _, steps, bank = chairs
    shapes = spsm.load_toy("chair", "test")
    rows = []
    for s in steps[:2]:
        r = inspect_what.rank_bank(modules["what"], s, bank)
        rows.append((inspect_graph.with_meshes(s, shapes), inspect_what.retrieval_row(r, bank, shapes)))
    fig = still.plot_retrieval(rows)
    assert len(fig.axes) == 2 * 8
    assert [a.get_title() for a in fig.axes[:3]][:2] == ["Input", "Input + GT"]
    assert fig.axes[3].get_title().startswith("1st")
    assert len(_gid(fig.axes[0], "target-slots")[0].get_offsets()) == len(steps[0].target_slots)
    n_in = len(steps[0].partial_parts)
    assert len([a for a in fig.axes[1].get_children() if (a.get_gid() or "").startswith("part:")]) == n_in + 1
    with pytest.raises(ValueError):
        still.plot_retrieval([])

    widgets = pytest.importorskip("spsm.viz.widgets")
    view = widgets.show_retrieval(*rows[0])
    assert len(view.objects["columns"]) == 1 + len(rows[0][1])
    assert [len(d) for d in view.objects["slots"]] == [len(steps[0].target_slots)] + [
        c.clique.num_slots for c in rows[0][1]
    ]
    view.show_target(False)
    assert not view.objects["target"].visible
    view.show_target(True)
    assert view.objects["target"].visible
    text = view._repr_mimebundle_()["text/plain"]
    assert "0x" not in text and "RetrievalView" in text and f"{len(rows[0][1])} candidates" in text
    xs = [g.position[0] for g in view.objects["columns"]]
    assert xs == sorted(xs)  # a row, left to right


def test_attachment_picture_splits_right_and_wrong_pairs(chairs):
    shapes = spsm.load_toy("chair", "test")
    s = inspect_graph.with_meshes(next(t for t in chairs[1] if len(t.target_slots) >= 2), shapes)
    truth = [(int(a), int(b)) for a, b in s.target_edges]
    wrong = [(truth[0][0], truth[1][1]), (truth[1][0], truth[0][1])]
    fig, ax = still.plot_attachment(s, truth[:1] + wrong)
    (right,) = _gid(ax, "right-pairs")
    (bad,) = _gid(ax, "wrong-pairs")
    assert len(right._segments3d) == 1 and len(bad._segments3d) == 2


def test_how_attach_matrix_matches_the_plot(modules, chairs):
    s = make_step(chairs[0][0], [0], int(chairs[0][0].slot_other[chairs[0][0].slots_of(0)[0]]))
    clique = s.graph.clique(s.target_part)
    pairs, probs, matrix = modules["how"].attach(s.graph, s.partial_slots, s.target_slots, clique)
    fig, ax = still.plot_pair_matrix(matrix)
    assert _gid(ax, "pairs")[0].get_array().shape == (len(s.target_slots), clique.num_slots)


def test_pair_matrix_is_attach_with_marked_cells(modules, chairs):
    how, steps = modules["how"], chairs[1]
    for s in steps:
        pm = inspect_how.pair_matrix(how, s)
        pairs, probs, m = how.attach(s.graph, s.partial_slots, s.target_slots, s.graph.clique(s.target_part))
        assert np.allclose(pm.probs, m) and pm.probs.shape == (len(s.target_slots), len(s.clique_slots))
        assert np.array_equal(pm.rows, np.sort(s.target_slots)) and np.array_equal(pm.cols, s.clique_slots)
        assert len(pm.truth) == len(s.target_edges)
        for (r, c), (a, b) in zip(pm.chosen, pm.pairs):
            assert pm.rows[r] == a and pm.cols[c] == b
        assert {(int(pm.rows[r]), int(pm.cols[c])) for r, c in pm.truth} == {
            (int(a), int(b)) for a, b in s.target_edges
        }
    hits = inspect_how.edge_hits(how, steps)
    assert 100.0 * np.mean(hits) == pytest.approx(edge_accuracy(how, steps))
    s = next(t for t in steps if len(np.setdiff1d(t.unattached(), t.target_slots)))
    extra = np.setdiff1d(s.unattached(), s.target_slots)[:2]
    pm = inspect_how.pair_matrix(how, s, extra=extra)
    assert len(pm.rows) == len(s.target_slots) + len(extra) and set(extra) <= set(pm.rows.tolist())


def test_pca_2d_is_the_top_two_components():
    rng = np.random.default_rng(0)
    x = rng.normal(size=(200, 5)) * [5.0, 2.0, 0.1, 0.1, 0.1]
    p = inspect_what.pca_2d(x)
    assert p.shape == (200, 2)
    assert np.var(p[:, 0]) > np.var(p[:, 1]) > 10 * np.var(x[:, 2])
    assert np.allclose(inspect_what.pca_2d(-x), -p)  # the axes keep their sign
    assert np.allclose(inspect_what.pca_2d(x[::-1]), p[::-1])  # rows in another order: same points


def test_embedding_picture_colours_by_label_and_marks_the_ranking():
    rng = np.random.default_rng(1)
    pts = rng.normal(size=(30, 2))
    labels = ["leg"] * 10 + ["seat"] * 10 + ["back"] * 10
    order = np.argsort(pts[:, 0])
    fig, ax = still.plot_embedding(pts, labels, ranked=order, target=3, top=5)
    (dots,) = _gid(ax, "cliques")
    assert len(dots.get_offsets()) == 30
    colours = dots.get_facecolors()[:, :3]
    assert np.allclose(colours[0], colours[9]) and not np.allclose(colours[0], colours[10])
    assert np.allclose(colours[10], spsm.viz.part_colour(2))  # sorted: back, leg, seat
    (ring,) = _gid(ax, "top")
    assert np.allclose(ring.get_offsets(), pts[order[:5]])
    (star,) = _gid(ax, "target")
    assert np.allclose(star.get_offsets(), pts[[3]])
