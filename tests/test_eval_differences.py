"""Intervals of a difference between two runs: Newcombe's hybrid score interval against the values Newcombe
(1998, Table II, method 10) publishes, the bootstrap's fast FD against ``frechet_distance``, seeds pooled."""

import numpy as np
import pytest

from spsm.evaluation.differences import difference, fd_fast, fd_resamples, newcombe, pooled_row, welch
from spsm.evaluation.frechet import frechet_distance
from spsm.evaluation.intervals import wilson


@pytest.mark.parametrize(
    "b, nb, a, na, expected",
    [
        (56, 70, 48, 80, (0.0524, 0.3339)),  # Newcombe's example (a)
        (9, 10, 3, 10, (0.1705, 0.8090)),  # (b)
        (6, 7, 2, 7, (0.0582, 0.8062)),  # (c)
        (5, 56, 0, 29, (-0.0381, 0.1926)),  # (d)
        (0, 10, 0, 20, (-0.1611, 0.2775)),  # (e): both zero
        (0, 10, 0, 10, (-0.2775, 0.2775)),  # (f)
        (10, 10, 0, 20, (0.6791, 1.0000)),  # (g): 1 and 0
        (10, 10, 0, 10, (0.6075, 1.0000)),  # (h)
    ],
)
def test_newcombe_gives_the_published_interval(b, nb, a, na, expected):
    d, low, high = newcombe(b, nb, a, na)
    assert d == pytest.approx(100 * (b / nb - a / na))
    assert (low / 100, high / 100) == pytest.approx(expected, abs=6e-5)


def test_the_fast_fd_is_frechet_distance():
    rng = np.random.default_rng(0)
    for n, m, d in ((12, 40, 8), (5, 30, 16), (50, 100, 64)):
        a, ref = rng.normal(size=(n, d)), rng.normal(0.3, 1.2, size=(m, d))
        fast = fd_fast(a, ref.mean(0), np.cov(ref, rowvar=False))
        assert fast == pytest.approx(frechet_distance(a, ref), rel=1e-6, abs=1e-9)


def _row(stab_hits, n, features, ref, parts):
    return {
        "root": 100.0,
        "stab": 100.0 * stab_hits / n,
        "fool": None,
        "novel": 0.0,
        "fd": frechet_distance(features, ref),
        "parts": float(np.mean(parts)),
        "shapes": n,
        "trials": {"root": n, "stab": n, "novel": n},
        "per_shape": [{"parts": p} for p in parts],
        "fd_sets": {
            "features": features.tolist(),
            "reference_mean": ref.mean(0).tolist(),
            "reference_cov": np.cov(ref, rowvar=False).tolist(),
        },
    }


def test_an_fd_difference_interval_covers_its_value_and_shrinks_with_more_shapes():
    rng = np.random.default_rng(1)
    ref = rng.normal(size=(100, 4))
    widths = []
    for n in (10, 80):
        a = _row(5, n, rng.normal(size=(n, 4)), ref, [3] * n)
        b = _row(5, n, rng.normal(0.8, 1.0, size=(n, 4)), ref, [4] * n)
        d = difference(b, a, "fd")
        assert d["interval"][0] < d["value"] < d["interval"][1] and d["value"] > 0
        widths.append(d["interval"][1] - d["interval"][0])
    assert widths[1] < widths[0] / 2
    assert difference(b, a, "stab")["value"] == 0 and difference(b, a, "fool") is None
    assert difference(b, a, "parts")["value"] == pytest.approx(1.0)


def test_fd_resamples_are_seeded():
    rng = np.random.default_rng(2)
    sets = _row(1, 20, rng.normal(size=(20, 3)), rng.normal(size=(50, 3)), [1] * 20)["fd_sets"]
    assert np.array_equal(fd_resamples([sets], 50, seed=3), fd_resamples([sets], 50, seed=3))


def test_seeds_pool_counts_and_average_fd():
    rng = np.random.default_rng(3)
    ref = rng.normal(size=(60, 3))
    rows = [_row(3, 4, rng.normal(size=(4, 3)), ref, [2, 3, 4, 5]), _row(1, 6, rng.normal(size=(6, 3)), ref, [3] * 6)]
    pooled = pooled_row(rows)
    assert pooled["shapes"] == 10 and pooled["stab"] == pytest.approx(40.0)
    assert pooled["intervals"]["stab"] == pytest.approx(list(wilson(4, 10)))
    assert pooled["fd"] == pytest.approx((rows[0]["fd"] + rows[1]["fd"]) / 2)
    assert pooled["by_seed"]["stab"] == [75.0, pytest.approx(100 / 6)]
    assert len(pooled["per_shape"]) == 10 and len(pooled["fd_sets"]) == 2


def test_welch_difference_of_means():
    d, low, high = welch([4, 5, 6], [1, 2, 3])
    half = 1.959964 * np.sqrt(1 / 3 + 1 / 3)
    assert (d, low, high) == pytest.approx((3.0, 3 - half, 3 + half))
