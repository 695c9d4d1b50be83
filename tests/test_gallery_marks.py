"""The gallery's verdict marks: each shape's mark (``spsm.viz.marks``) drawn as the symbol and colour it names,
with its counts; and the sources picture's rows (read from the figure's artists, not pixels)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.colors as mcolors  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

import spsm  # noqa: E402
from spsm.viz import still  # noqa: E402
from spsm.viz.marks import VERDICT_MARKS, graph_mark, mark_caption, shape_mark  # noqa: E402
from spsm.viz.still.sources import plot_sources  # noqa: E402


@pytest.fixture(scope="module")
def shapes():
    return spsm.load_toy("table", "train")[:3]


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


def _gid(fig, gid):
    found = [a for a in fig.findobj() if a.get_gid() == gid]
    assert len(found) == 1, gid
    return found[0]


def test_every_verdict_has_its_own_symbol_and_colour():
    symbols = {s for s, _ in VERDICT_MARKS.values()}
    colours = {c for _, c in VERDICT_MARKS.values()}
    assert len(symbols) == len(colours) == len(VERDICT_MARKS) == 4
    assert shape_mark("not rooted", 5, 2)["symbol"] == "✗" and shape_mark("stands", 5, 2)["symbol"] == "✓"
    assert mark_caption(shape_mark("tips", 8, 1)) == "tips · 8 parts from 1 shape"
    assert mark_caption(shape_mark(None, 3, 2)) == "not tested · 3 parts from 2 shapes"
    with pytest.raises(ValueError, match="unknown verdict 'wobbles'"):
        shape_mark("wobbles", 1, 1)


def test_graph_mark_counts_distinct_source_shapes(shapes):
    g = spsm.extract_slot_graph(shapes[0])
    mark = graph_mark(g, "tips")
    assert mark["parts"] == shapes[0].num_parts and mark["sources"] == 1  # every part from the shape itself


def test_gallery_draws_each_mark_in_its_tile(shapes):
    marks = [shape_mark("stands", 4, 3), None, shape_mark("not rooted", 7, 2)]
    fig = still.gallery(shapes, ncols=3, titles=["a", "b", "c"], marks=marks)
    for k in (0, 2):
        symbol, frame, caption = _gid(fig, f"verdict:{k}"), _gid(fig, f"frame:{k}"), _gid(fig, f"caption:{k}")
        assert symbol.get_text() == marks[k]["symbol"]
        assert mcolors.to_hex(symbol.get_color()) == marks[k]["colour"]
        assert mcolors.to_hex(frame.get_edgecolor()) == marks[k]["colour"]
        assert caption.get_text() == mark_caption(marks[k])
        box, tile = frame.get_bbox(), fig.axes[k].get_position()  # the frame lies round its own tile
        assert tile.x0 <= box.x0 < box.x1 <= tile.x1 and tile.y0 <= box.y0 < box.y1 <= tile.y1
    assert not [a for a in fig.findobj() if (a.get_gid() or "").endswith(":1") and "verdict" in a.get_gid()]
    with pytest.raises(ValueError, match="2 marks for 3 shapes"):
        still.gallery(shapes, marks=marks[:2])


def test_sources_row_shows_each_source_with_the_parts_taken_from_it(shapes):
    a, b = shapes[0], shapes[1]
    # a made-up recombination: a's first two parts and b's last part
    meshes = [a.parts[0].mesh, a.parts[1].mesh, b.parts[-1].mesh]
    sources = [(a.name, 0), (a.name, 1), (b.name, b.num_parts - 1)]
    fig = plot_sources([("new", meshes, sources, {a.name: a, b.name: b})])
    titles = [ax.get_title() for ax in fig.axes]
    assert titles[0] == "new\n3 parts, 2 sources"
    assert titles[1].startswith(a.name) and titles[2].startswith(b.name) and len(fig.axes) == 3
    assert titles[2].endswith(b.parts[-1].label)
