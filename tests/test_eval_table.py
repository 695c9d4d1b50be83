"""Fool (Sec. 7) and a whole Table 1 row through ``evaluate_shapes``."""

import pytest
import torch
from helpers import box

import spsm
from spsm.errors import SpsmError
from spsm.evaluation import (
    EvalShape,
    PointNetConfig,
    evaluate_shapes,
    load_category_classifier,
    markdown_table,
    rounded,
    train_realism_classifier,
)

pytest.importorskip("pybullet")

SMALL = PointNetConfig(points=128, widths=(16, 32, 64), feature=16, epochs=15, batch=8, lr=3e-3)


@pytest.fixture(scope="module")
def realism():
    """A real-vs-"generated" classifier where the "generated" shapes are tables: easy to tell apart."""
    torch.set_num_threads(1)
    return train_realism_classifier(
        spsm.load_toy("chair", "val")[:24], spsm.load_toy("table", "val")[:24], SMALL, progress=False
    )


def test_fool_is_the_share_of_dataset_shapes_called_generated(realism):
    chairs, tables = spsm.load_toy("chair", "test")[:20], spsm.load_toy("table", "test")[:20]
    assert realism.fool(chairs) <= 20  # held-out real chairs are seen as real
    assert realism.generated_as_real(tables) <= 20
    assert realism.fool(tables) >= 80  # a "dataset" that looks generated fools it


def test_the_category_classifier_has_no_fool(realism):
    with pytest.raises(SpsmError, match="real-vs-generated"):
        load_category_classifier().fool(spsm.load_toy("chair", "test")[:2])


def test_a_row_of_dataset_shapes(realism):
    shapes = spsm.load_toy("chair", "test")[:6]
    row = evaluate_shapes("chair", shapes, reference=spsm.load_toy("chair", "test")[6:12], realism=realism)
    assert set(row) >= {"root", "stab", "fool", "fd", "parts", "novel", "multi_source"}
    assert row["root"] == 100.0 and row["stab"] == 100.0
    assert row["parts"] == pytest.approx(sum(s.num_parts for s in shapes) / 6)
    assert 0 <= row["fool"] <= 100 and row["fd"] >= 0
    assert row["multi_source"] == 0.0
    assert "| chair | GT |" in markdown_table({("chair", "GT"): rounded(row)})


def test_a_row_of_broken_shapes():
    floating = EvalShape(
        [box([0, 0, 0], [1, 0.1, 1]), box([0, 0.5, 0], [1, 0.6, 1])], ["top", "top"], [], [("a", 0), ("b", 0)]
    )
    pole = EvalShape([box([0, 0, 0], [0.04, 1, 0.04])], ["leg"], [], [("c", 0)])
    row = evaluate_shapes("table", [floating, pole], reference=spsm.load_toy("table", "test")[:4])
    assert row["root"] == 50.0 and row["stab"] == 0.0
    assert row["stab_failures"] == {"not-rooted": 1, "tipped": 1} or row["stab_failures"] == {
        "not-rooted": 1,
        "drifted": 1,
    }
    assert row["novel"] == 100.0 and row["multi_source"] == 50.0 and row["fool"] is None


def test_bad_input_is_refused():
    with pytest.raises(SpsmError):
        evaluate_shapes("sofa", spsm.load_toy("chair", "test")[:2])
    with pytest.raises(SpsmError):
        evaluate_shapes("chair", [])
    with pytest.raises(SpsmError):
        evaluate_shapes("chair", ["not a shape"])
