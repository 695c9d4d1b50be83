"""Nearest dataset shape (Fig. 8 view): Chamfer and PointNet-feature distances, ranks, errors; paper's Table 1."""

import numpy as np
import pytest
from helpers import box

from spsm.errors import SpsmError
from spsm.evaluation import EvalShape, chamfer, distance_matrix, nearest_shapes, paper_row


def _stack(widths, name):
    """A stack of boxes, one per width: distinct silhouettes after normalisation."""
    meshes, y = [], 0.0
    for w in widths:
        meshes.append(box([-w / 2, y, -0.2], [w / 2, y + 0.3, 0.2]))
        y += 0.3
    return EvalShape(meshes, ["p"] * len(meshes), name=name)


CANDIDATES = [
    _stack([1.0], "slab"),
    _stack([0.2, 0.2, 0.2, 0.2], "pole"),
    _stack([1.0, 0.2, 1.0], "spool"),
    _stack([1.0, 0.6, 0.2], "cone"),
]


def test_chamfer_is_symmetric_and_zero_on_itself():
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=(200, 3)), rng.normal(size=(150, 3)) + 1.0
    assert chamfer(a, a) == 0.0
    assert chamfer(a, b) == pytest.approx(chamfer(b, a))
    assert chamfer(a, b) > chamfer(a, a + 0.01)


@pytest.mark.parametrize("by", ["chamfer", "features"])
def test_each_candidate_is_its_own_nearest(by):
    # queries are re-sampled with other seeds than the candidates, so distances are small, not 0
    found = nearest_shapes(CANDIDATES, CANDIDATES, by=by, k=2, points=512)
    assert [n[0].name for n in found] == [c.name for c in CANDIDATES]
    for row in found:
        assert row[0].rank == 0 and row[1].rank == 1 and row[0].distance <= row[1].distance
        assert row[0].index != row[1].index


def test_a_perturbed_shape_finds_its_origin_and_is_deterministic():
    query = _stack([0.95, 0.25, 1.05], "spool-like")
    first = nearest_shapes([query], CANDIDATES, points=512)
    assert first[0][0].name == "spool"
    assert nearest_shapes([query], CANDIDATES, points=512) == first
    d = distance_matrix([query], CANDIDATES, points=512)
    assert d.shape == (1, len(CANDIDATES)) and d[0].argmin() == 2


def test_bad_arguments():
    with pytest.raises(SpsmError, match="unknown distance"):
        nearest_shapes(CANDIDATES[:1], CANDIDATES, by="hausdorff")
    with pytest.raises(SpsmError, match="k must be"):
        nearest_shapes(CANDIDATES[:1], CANDIDATES, k=5)
    with pytest.raises(SpsmError, match="no shapes"):
        nearest_shapes([], CANDIDATES)


def test_paper_table1_rows():
    assert paper_row("chair", "ours") == {"root": 98.1, "stab": 70.1, "fool": 6.4, "fd": 61.1, "parts": 7.8}
    assert paper_row("chair", "no-duplicate")["fool"] == 13.8
    assert paper_row("lamp", "ours")["stab"] is None
    assert paper_row("storage", "ground-truth")["stab"] == 99.4
    assert paper_row("table", "no-symmetry") is None and paper_row("chair", "random") is None
