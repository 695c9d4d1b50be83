"""The pictures: palette order, what the stills draw, what the widgets hide, show and highlight."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from PIL import Image  # noqa: E402

import spsm  # noqa: E402
from spsm.viz import palette, still  # noqa: E402
from spsm.viz.scene import box_segments, outline_segments, slot_boxes_world  # noqa: E402


@pytest.fixture(scope="module")
def shape():
    return spsm.load_toy("chair", "train")[0]


@pytest.fixture(scope="module")
def graph(shape):
    return spsm.extract_slot_graph(shape)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _by_gid(ax, prefix):
    arts = [a for a in ax.get_children() if (a.get_gid() or "").startswith(prefix)]
    return sorted(arts, key=lambda a: int(a.get_gid().split(":")[1]) if ":" in a.get_gid() else 0)


def _segments3d(line):
    return np.asarray(line._segments3d, float).reshape(-1, 2, 3)


# ------------------------------------------------------------------------------ palette
def test_palette_is_tableau_10_then_the_rest_of_tableau_20():
    tab10, tab20 = matplotlib.colormaps["tab10"], matplotlib.colormaps["tab20"]
    assert [mcolors.to_hex(tab10(i)) for i in range(10)] == list(palette.TABLEAU_10)
    assert [mcolors.to_hex(tab20(2 * i + 1)) for i in range(10)] == list(palette.TABLEAU_20_EXTRA)
    assert palette.part_colour(0, as_hex=True) == "#1f77b4"  # blue first (supp. F)
    assert palette.part_colour(1, as_hex=True) == "#ff7f0e"  # then orange, green, red, purple
    assert palette.part_colour(10, as_hex=True) == "#aec7e8"
    assert palette.part_colour(20) == palette.part_colour(0)  # wraps after 20
    for h, rgb in zip(palette.PALETTE_HEX, palette.PALETTE_RGB):
        assert palette.rgb_to_hex(rgb) == h
        assert np.allclose(mcolors.to_rgb(h), rgb)


# ------------------------------------------------------------------------------ geometry
def test_box_segments_are_the_twelve_edges():
    seg = box_segments([0, 0, 0], [1, 2, 3])
    assert seg.shape == (12, 2, 3)
    lengths = np.sort(np.linalg.norm(seg[:, 1] - seg[:, 0], axis=1))
    assert np.allclose(lengths, [1] * 4 + [2] * 4 + [3] * 4)


def test_outline_of_a_box_skips_triangle_diagonals(shape):
    seat = shape.parts[0].mesh  # a box: 12 triangles
    assert len(outline_segments(seat)) == 12


def test_slot_boxes_are_part_centre_plus_first_aabb_feature(graph):
    lo, hi = slot_boxes_world(graph)
    k = 3
    p = graph.slot_part[k]
    assert np.allclose(lo[k], graph.part_centres[p] + graph.features[k, :3], atol=1e-6)
    assert np.allclose(0.5 * (lo + hi), graph.slot_centres_world(), atol=1e-6)
    # a slot lies on its part: its box is inside the part's box (up to float32 rounding)
    pb = graph.part_meshes[p].bounds
    assert np.all(lo[k] >= pb[0] - 1e-5) and np.all(hi[k] <= pb[1] + 1e-5)


# ------------------------------------------------------------------------------ stills
def test_shape_still_has_one_collection_per_part_in_palette_order(shape):
    fig, ax = still.plot_shape(shape)
    fig.canvas.draw()  # projects the 3D polygons
    polys = _by_gid(ax, "part:")
    assert len(polys) == shape.num_parts
    for i, poly in enumerate(polys):
        assert len(poly.get_paths()) == len(shape.parts[i].mesh.faces)
        face = poly.get_facecolor()[0]
        assert np.allclose(face[:3], palette.part_colour(i), atol=1e-6)
        assert 0 < face[3] < 1  # translucent
    assert ax.get_title() == shape.name


def test_still_uses_y_as_the_vertical_axis_and_equal_aspect(shape):
    fig, ax = still.plot_shape(shape)
    assert ax._vertical_axis == 1
    spans = [np.ptp(lim) for lim in (ax.get_xlim(), ax.get_ylim(), ax.get_zlim())]
    assert np.allclose(spans, spans[0])


def test_slot_graph_still_draws_each_contact_edge_between_its_slot_centres(graph):
    fig, ax = still.plot_slot_graph(graph)
    (contact,) = _by_gid(ax, "contact-edges")
    seg = _segments3d(contact)
    assert len(seg) == len(graph.contact_edges) > 0
    centres = graph.slot_centres_world()
    for (a, b), s in zip(graph.contact_edges, seg):
        assert np.allclose(s, [centres[a], centres[b]], atol=1e-6)
    assert len(_by_gid(ax, "slot:")) == graph.num_slots
    assert not _by_gid(ax, "part-edges")  # off by default
    assert len(_by_gid(ax, "part:")) == graph.num_parts


def test_slot_boxes_are_drawn_in_world_pose(graph):
    fig, ax = still.plot_slot_graph(graph)
    lo, hi = slot_boxes_world(graph)
    for k, line in enumerate(_by_gid(ax, "slot:")):
        seg = _segments3d(line)
        assert seg.shape == (12, 2, 3)
        assert np.allclose(seg.reshape(-1, 3).min(0), lo[k], atol=1e-6)
        assert np.allclose(seg.reshape(-1, 3).max(0), hi[k], atol=1e-6)


def test_part_edges_join_slots_of_one_part(graph):
    fig, ax = still.plot_slot_graph(graph, show_part_edges=True, show_contacts=False)
    (pe,) = _by_gid(ax, "part-edges")
    assert not _by_gid(ax, "contact-edges")
    assert len(_segments3d(pe)) == len(graph.part_edges)
    assert all(graph.slot_part[a] == graph.slot_part[b] for a, b in graph.part_edges)


def test_highlight_makes_exactly_that_parts_slots_prominent(graph):
    part = int(graph.slot_part[np.argmax(np.bincount(graph.slot_part))])  # the part with most slots
    fig, ax = still.plot_slot_graph(graph, highlight_part=part)
    widths = np.array([line.get_linewidth()[0] for line in _by_gid(ax, "slot:")])
    mine = graph.slot_part == part
    assert widths[mine].min() > widths[~mine].max()
    alphas = np.array([p.get_facecolor()[0][3] for p in _by_gid(ax, "part:")])
    assert alphas[part] > np.delete(alphas, part).max()
    (pe,) = _by_gid(ax, "part-edges")  # the clique's part edges
    assert len(_segments3d(pe)) == len(graph.clique(part).part_edges)
    with pytest.raises(IndexError):
        still.plot_slot_graph(graph, highlight_part=graph.num_parts)


def test_explode_moves_parts_apart_but_keeps_edges_on_slot_centres(graph):
    fig, ax = still.plot_slot_graph(graph, explode=0.5)
    (contact,) = _by_gid(ax, "contact-edges")
    seg = _segments3d(contact)
    gap = np.linalg.norm(seg[:, 1] - seg[:, 0], axis=1)
    fig0, ax0 = still.plot_slot_graph(graph)
    gap0 = np.linalg.norm(np.diff(_segments3d(_by_gid(ax0, "contact-edges")[0]), axis=1)[:, 0], axis=1)
    assert gap.mean() > gap0.mean()


def test_gallery_writes_a_png(tmp_path, shape, graph):
    out = tmp_path / "sub" / "gallery.png"
    fig = still.gallery([shape, graph], ncols=2, titles=["shape", "graph"], path=out, dpi=40)
    assert len(fig.axes) == 2
    assert [a.get_title() for a in fig.axes] == ["shape", "graph"]
    with Image.open(out) as im:
        assert im.format == "PNG" and im.size[0] > im.size[1]
    assert [p.name for p in out.parent.iterdir()] == ["gallery.png"]  # no temp file left behind
    with pytest.raises(ValueError):
        still.gallery([])


# ------------------------------------------------------------------------------ widgets
widgets = pytest.importorskip("spsm.viz.widgets")


def _text(view):
    return view._repr_mimebundle_()["text/plain"]


def test_shape_widget_has_its_parts_and_a_clean_repr(shape):
    view = widgets.show_shape(shape)
    parts = view.objects["parts"]
    assert len(parts) == shape.num_parts
    assert [p.material.color for p in parts] == palette.part_colours(shape.num_parts, as_hex=True)
    assert "0x" not in _text(view) and shape.name in _text(view)
    view.controls["explode"].value = 0.5
    assert any(np.linalg.norm(p.position) > 0 for p in parts)


def test_slot_graph_widget_controls_and_toggles(graph):
    view = widgets.show_slot_graph(graph)
    c, o = view.controls, view.objects
    assert {"slots", "contacts", "part_edges", "part", "explode"} <= set(c)
    assert [v for _, v in c["part"].options] == [-1, *range(graph.num_parts)]  # none + one per part
    assert len(o["slot_boxes"]) == len(o["slot_fills"]) == graph.num_slots
    assert all(w.visible for w in o["slot_boxes"]) and o["contact_edges"].visible
    assert not any(line.visible for line in o["part_edges"])
    assert len(o["contact_edges"].geometry.positions) == len(graph.contact_edges)

    c["slots"].value = False
    assert not any(w.visible for w in o["slot_boxes"])
    c["slots"].value = True
    assert all(w.visible for w in o["slot_boxes"])
    c["contacts"].value = False
    assert not o["contact_edges"].visible
    c["part_edges"].value = True
    with_edges = {int(graph.slot_part[a]) for a, _ in graph.part_edges}
    assert [line.visible for line in o["part_edges"]] == [i in with_edges for i in range(graph.num_parts)]
    assert "0x" not in _text(view) and "SlotGraphView" in _text(view)


def test_slot_graph_widget_picker_highlights_one_clique(graph):
    view = widgets.show_slot_graph(graph)
    o = view.objects
    part = int(np.argmax(np.bincount(graph.slot_part)))
    view.highlight(part)
    mine = graph.slot_part == part
    assert [f.visible for f in o["slot_fills"]] == list(mine)
    widths = np.array([w.material.linewidth for w in o["slot_boxes"]])
    assert widths[mine].min() > widths[~mine].max()
    opac = np.array([p.material.opacity for p in o["parts"]])
    assert opac[part] > np.delete(opac, part).max()
    assert [line.visible for line in o["part_edges"]] == [i == part for i in range(graph.num_parts)]
    # contact edges of the clique stay dark, the rest are dimmed
    colours = np.asarray(o["contact_edges"].geometry.colors)[:, 0]
    touching = mine[graph.contact_edges].any(1)
    assert np.allclose(colours[touching], 0) and np.all(colours[~touching] > 0.5)
    view.highlight(None)
    assert not any(f.visible for f in o["slot_fills"])


def test_slot_graph_widget_explode_moves_groups_and_contact_edges(graph):
    view = widgets.show_slot_graph(graph)
    before = np.array(view.objects["contact_edges"].geometry.positions).copy()
    view.controls["explode"].value = 0.6
    after = np.array(view.objects["contact_edges"].geometry.positions)
    assert not np.allclose(before, after)
    pos = np.array([g.position for g in view.objects["groups"]])
    centres = np.asarray(graph.part_centres)
    assert np.allclose(pos, centres + 0.6 * (centres - 0.5 * (centres.min(0) + centres.max(0))), atol=1e-6)


# ------------------------------------------------------------------------------ layering
def test_nothing_upstream_imports_viz_and_pythreejs_stays_in_widgets():
    import re
    from pathlib import Path

    root = Path(spsm.__file__).parent
    consumers = {"__main__.py"}  # the command line (cli/) and the workflows above it (the demo) draw: downstream too
    for path in root.rglob("*.py"):
        text = path.read_text()
        rel = path.relative_to(root).as_posix()
        if not rel.startswith(("viz/", "cli/", "workflows/")) and rel not in consumers:
            assert not re.search(r"^\s*(from|import)\s+(spsm\.viz|\.+viz)\b", text, re.M), rel
        if not rel.startswith("viz/widgets/"):
            assert not re.search(r"^\s*(from|import)\s+pythreejs\b", text, re.M), rel


def test_time_to_accuracy_draws_each_curve_with_its_target_and_budget(tmp_path):
    from spsm.viz.still import plot_time_to_accuracy

    curves = {
        "where": {"metric": "attach_acc", "cpu_s": [10, 20], "val": [50, 70], "test_each_validation": [40, 60]},
        "how": {"metric": "edge_acc", "cpu_s": [5, 9, 12], "val": [30, 60, 80]},
    }
    fig = plot_time_to_accuracy(curves, {"where": 90.0}, {"how": 11.0}, path=tmp_path / "t.png")
    where, how = fig.axes
    lines = {line.get_label(): line for line in where.get_lines()}
    assert list(lines["test (200)"].get_ydata()) == [40, 60] and list(lines["target 90"].get_ydata()) == [90, 90]
    assert [line.get_label() for line in how.get_lines()] == ["validation (100 steps)", "budget"]  # no test curve
    assert list(how.get_lines()[1].get_xdata()) == [11.0, 11.0] and how.get_ylabel() == "Edge Acc"
    assert (tmp_path / "t.png").stat().st_size > 1000
