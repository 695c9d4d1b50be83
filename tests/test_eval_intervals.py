"""95 % Wilson intervals of Table 1's shares, and the balanced real-vs-generated protocol behind Fool."""

import math
from dataclasses import replace

import pytest
import torch

import spsm
from spsm.errors import SpsmError
from spsm.evaluation import (
    PointNetConfig,
    evaluate_shapes,
    markdown_table,
    rounded,
    train_realism_classifier,
    train_realism_classifiers,
)
from spsm.evaluation.intervals import share_interval, wilson


def test_wilson_matches_hand_computed_bounds():
    # 0 of 10: the upper bound is z^2 / (n + z^2) = 3.8415 / 13.8415
    low, high = wilson(0, 10)
    assert low == 0.0 and high == pytest.approx(100 * 3.841459 / 13.841459, abs=1e-3)
    # 5 of 10: centre 0.5, half width z sqrt(1/40 + z^2/400) / (1 + z^2/10)
    half = 1.959964 * math.sqrt(0.025 + 3.841459 / 400) / 1.3841459
    assert wilson(5, 10) == pytest.approx((100 * (0.5 - half), 100 * (0.5 + half)), abs=1e-6)
    assert wilson(5, 10) == pytest.approx((23.66, 76.34), abs=0.01)


@pytest.mark.parametrize("n", [1, 7, 32, 64, 100])
def test_wilson_contains_the_share_is_mirror_symmetric_and_stays_in_range(n):
    for k in range(n + 1):
        low, high = wilson(k, n)
        assert 0 <= low <= 100 * k / n <= high <= 100
        mirror = wilson(n - k, n)
        assert (low, high) == pytest.approx((100 - mirror[1], 100 - mirror[0]), abs=1e-9)


def test_more_shapes_narrow_the_interval():
    widths = [high - low for low, high in (wilson(n // 2, n) for n in (32, 64, 128, 256))]
    assert widths == sorted(widths, reverse=True)
    assert widths[0] > 30 and widths[1] < 26  # 32 shapes: ±17 points around 50; 64: ±12


def test_share_interval_recovers_the_count_and_bad_counts_are_refused():
    assert share_interval(78.125, 32) == wilson(25, 32)
    with pytest.raises(ValueError, match="at least one"):
        wilson(0, 0)
    with pytest.raises(ValueError, match=r"\[0, n\]"):
        wilson(11, 10)


def test_markdown_cells_show_the_interval():
    row = {"root": 100.0, "stab": 78.125, "fool": None, "fd": 4.2, "parts": 9.0, "novel": 50.0}
    row["intervals"] = {"root": list(wilson(32, 32)), "stab": list(wilson(25, 32)), "novel": list(wilson(16, 32))}
    line = markdown_table({("chair", "ours"): rounded(row)}).splitlines()[-1]
    assert "| 78.1 (61–89) |" in line and "| 100.0 (89–100) |" in line and "| - |" in line and "| 4.2 |" in line


SMALL = PointNetConfig(points=128, widths=(16, 32, 64), feature=16, epochs=3, batch=8, lr=3e-3)


def test_equal_counts_draw_as_many_real_shapes_as_generated_ones():
    torch.set_num_threads(1)
    real, fake = spsm.load_toy("chair", "val")[:24], spsm.load_toy("table", "val")[:6]
    counted = train_realism_classifier(real, fake, SMALL, progress=False)
    weighted = train_realism_classifier(real, fake, SMALL, progress=False, balance="weights")
    assert counted.info["trained_on"] == {"real": 6, "generated": 6} and counted.info["balance"] == "counts"
    assert weighted.info["trained_on"] == {"real": 24, "generated": 6}
    with pytest.raises(SpsmError, match="balance must be one of counts, weights"):
        train_realism_classifier(real, fake, SMALL, progress=False, balance="equal")


def test_the_held_out_real_row_scores_dataset_shapes_as_if_generated():
    from spsm.evaluation.rows import held_out_real_row

    torch.set_num_threads(1)
    row = held_out_real_row("table", n=6, seed=1, config=SMALL, classifiers=2)
    assert row["method"] == "held-out-real" and row["shapes"] == 6
    assert row["root"] == 100.0 and row["novel"] == 0.0  # dataset shapes: rooted, structures all seen in training
    low, high = row["intervals"]["fool"]
    assert low <= row["fool"] <= high and high - low < 25  # Fool is read on the 100 test shapes, not on the 6
    assert row["fool"] == pytest.approx(sum(row["fool_by_classifier"]) / 2, abs=0.01)
    with pytest.raises(SpsmError, match=r"n must lie in \[2, 200\]"):
        held_out_real_row("table", n=1000)


def test_a_step_budget_trains_that_many_steps_whatever_the_number_of_clouds():
    torch.set_num_threads(1)
    real, fake = spsm.load_toy("chair", "val"), spsm.load_toy("table", "val")
    budget = replace(SMALL, steps=5)  # batches of 8 clouds
    for n in (6, 12):  # 12 and 24 clouds: 2 and 3 batches per pass
        c = train_realism_classifier(real[:n], fake[:n], budget, progress=False)
        assert c.info["steps"] == 5 and len(c.info["history"]) == -(-5 // -(-2 * n // 8))
    assert (
        train_realism_classifier(real[:6], fake[:6], SMALL, progress=False).info["steps"] == 3 * 2
    )  # epochs x batches


def test_fool_averages_several_classifiers_of_successive_seeds():
    torch.set_num_threads(1)
    real, fake = spsm.load_toy("chair", "val")[:24], spsm.load_toy("table", "val")[:6]
    judges = train_realism_classifiers(real, fake, SMALL, 3)
    assert [j.config.seed for j in judges] == [0, 1, 2]
    test = spsm.load_toy("chair", "test")[:10] + spsm.load_toy("table", "test")[:10]
    each = [j.fool(test) for j in judges]
    row = evaluate_shapes("chair", spsm.load_toy("chair", "test")[:3], reference=test, realism=judges)
    assert row["fool"] == pytest.approx(sum(each) / 3) and row["fool_by_classifier"] == [round(f, 2) for f in each]
    assert row["intervals"]["fool"] == pytest.approx(list(share_interval(row["fool"], 3 * len(test))))
    single = evaluate_shapes("chair", spsm.load_toy("chair", "test")[:3], reference=test, realism=judges[0])
    assert single["fool"] == each[0] and "fool_by_classifier" not in single
    with pytest.raises(SpsmError, match="at least one realism classifier"):
        train_realism_classifiers(real, fake, SMALL, 0)
