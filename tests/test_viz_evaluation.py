"""Evaluation stills: parts coloured by source shape (Fig. 8) and the generalisation pairs."""

import matplotlib

matplotlib.use("Agg")

from helpers import box

from spsm.evaluation import EvalShape, nearest_shapes
from spsm.viz.evaluation import plot_by_source, plot_generalisation, source_colours
from spsm.viz.palette import part_colour


def _shape(name, sources):
    meshes = [box([0, k, 0], [1, k + 1, 1]) for k in range(len(sources))]
    return EvalShape(meshes, ["p"] * len(meshes), sources=sources, name=name)


def test_one_colour_per_source_in_order_of_first_use():
    colours, names = source_colours([("b", 0), ("a", 3), ("b", 1), ("c", 0)])
    assert names == ["b", "a", "c"]
    assert colours == [part_colour(0), part_colour(1), part_colour(0), part_colour(2)]


def test_plot_by_source_and_generalisation_pairs():
    gen = [_shape("g0", [("x", 0), ("y", 0)]), _shape("g1", [("x", 0), ("x", 1), ("z", 2)])]
    train = [_shape("x", [("x", 0), ("x", 1)]), _shape("y", [("y", 0), ("y", 1), ("y", 2)])]
    fig, ax, names = plot_by_source(gen[1])
    assert names == ["x", "z"]
    assert sum(1 for c in ax.collections if (c.get_gid() or "").startswith("part:")) == 3
    near = nearest_shapes(gen, train, points=256)
    fig = plot_generalisation(gen, near, train)
    assert len(fig.axes) == 4
    assert fig.axes[1].get_title().startswith("nearest: ")
