"""95 % intervals for a difference of two runs' figures and for several seeds pooled (not in the paper).

- A share (Root, Stab, Novel, Fool) is a count out of trials; the difference of two is given Newcombe's hybrid
  score interval (Newcombe 1998, method 10), built from the two Wilson intervals: it keeps its coverage near
  95 % for small n and for shares near 0 or 100, where the Wald interval of p1 - p2 fails.
- FD is a distance between two sets, not a mean over shapes: its interval is a percentile bootstrap over the
  scored shapes (resampled with replacement, the reference set fixed), which needs each shape's features and
  the reference set's feature mean and covariance (``evaluate_shapes(details=True)`` records them).
- Parts is a mean over shapes: a normal interval of the mean (or of the difference of two means, Welch).

Seeds pool: a share's counts and trials add up; FD is the mean of the seeds' FDs (bootstrapped within each).
"""

from __future__ import annotations

import math

import numpy as np

from .intervals import Z95, wilson

RESAMPLES = 1000  # bootstrap resamples of FD; seeded, so an interval is the same on every reading
SHARES = ("root", "stab", "novel", "fool")


def newcombe(successes_b: int, n_b: int, successes_a: int, n_a: int) -> tuple[float, float, float]:
    """(difference, low, high) in percent points of share B minus share A: Newcombe's hybrid score interval."""
    p_b, p_a = 100.0 * successes_b / n_b, 100.0 * successes_a / n_a
    lb, ub = wilson(successes_b, n_b)
    la, ua = wilson(successes_a, n_a)
    d = p_b - p_a
    return d, d - math.hypot(p_b - lb, ua - p_a), d + math.hypot(ub - p_b, p_a - la)


def share_counts(row: dict, key: str) -> tuple[int, int] | None:
    """(successes, trials) of a share in a row: its percentage over its trials (Fool's: the shapes it
    classified times the classifiers, recorded beside the row)."""
    value = row.get(key)
    if value is None:
        return None
    trials = row.get("trials", {}).get(key, row["shapes"])
    return round(value * trials / 100.0), trials


def fd_fast(features: np.ndarray, mean: np.ndarray, cov: np.ndarray) -> float:
    """FD of ``features`` against a reference Gaussian, tr((S_a S_b)^1/2) from the eigenvalues of S_a S_b
    (real and >= 0 for two covariance matrices): ``frechet.frechet_distance``'s value, fast enough to bootstrap."""
    mu = features.mean(0)
    s = np.atleast_2d(np.cov(features, rowvar=False))
    root = np.sqrt(np.clip(np.linalg.eigvals(s @ cov).real, 0.0, None)).sum()
    diff = mu - mean
    return float(max(diff @ diff + np.trace(s) + np.trace(cov) - 2.0 * root, 0.0))


def fd_resamples(sets: list[dict], resamples: int = RESAMPLES, seed: int = 0) -> np.ndarray:
    """``resamples`` bootstrap values of the mean FD over ``sets`` (one per seed: features, reference mean, cov)."""
    rng = np.random.default_rng(seed)
    arrays = [[np.asarray(s[k]) for k in ("features", "reference_mean", "reference_cov")] for s in sets]
    out = np.empty(resamples)
    for k in range(resamples):
        out[k] = np.mean([fd_fast(f[rng.integers(0, len(f), len(f))], m, c) for f, m, c in arrays])
    return out


def percentile_interval(values: np.ndarray) -> list[float]:
    return [float(np.percentile(values, 2.5)), float(np.percentile(values, 97.5))]


def mean_interval(values) -> list[float]:
    """Normal 95 % interval of a mean (a single value: its own point)."""
    v = np.asarray(values, float)
    half = Z95 * v.std(ddof=1) / math.sqrt(len(v)) if len(v) > 1 else 0.0
    return [float(v.mean() - half), float(v.mean() + half)]


def welch(b, a) -> tuple[float, float, float]:
    """(difference, low, high) of mean(b) - mean(a), the normal approximation with each sample's own variance."""
    b, a = np.asarray(b, float), np.asarray(a, float)
    d = float(b.mean() - a.mean())
    var = (b.var(ddof=1) / len(b) if len(b) > 1 else 0.0) + (a.var(ddof=1) / len(a) if len(a) > 1 else 0.0)
    half = Z95 * math.sqrt(var)
    return d, d - half, d + half


def pooled_row(rows: list[dict]) -> dict:
    """Several seeds' rows (each with ``per_shape``, and ``fd_sets`` when it has FD) as one row with intervals."""
    shapes = sum(r["shapes"] for r in rows)
    out = {"seeds": len(rows), "shapes": shapes, "intervals": {}, "trials": {}}
    for key in SHARES:
        counts = [share_counts(r, key) for r in rows]
        if any(c is None for c in counts):
            out[key] = None
            continue
        hits, trials = sum(c[0] for c in counts), sum(c[1] for c in counts)
        out[key] = 100.0 * hits / trials
        out["intervals"][key] = list(wilson(hits, trials))
        out["trials"][key] = trials
    per_shape = [s for r in rows for s in r.get("per_shape", [])]
    out["parts"] = float(np.mean([s["parts"] for s in per_shape])) if per_shape else None
    if per_shape:
        out["intervals"]["parts"] = mean_interval([s["parts"] for s in per_shape])
    sets = [s for r in rows for s in fd_sets_of(r)]
    out["fd"] = float(np.mean([r["fd"] for r in rows])) if sets and all(r.get("fd") is not None for r in rows) else None
    if out["fd"] is not None:
        out["intervals"]["fd"] = percentile_interval(fd_resamples(sets))
    out["by_seed"] = {k: [r.get(k) for r in rows] for k in ("root", "stab", "fool", "fd", "parts", "novel")}
    out["per_shape"], out["fd_sets"] = per_shape, sets
    return out


def fd_sets_of(row: dict) -> list[dict]:
    """The FD feature sets of a row: one for a run, one per seed for a pooled row."""
    sets = row.get("fd_sets")
    if sets is None:
        return []
    return sets if isinstance(sets, list) else [sets]


def difference(row_b: dict, row_a: dict, key: str) -> dict | None:
    """{"value": B - A, "interval": [low, high], "how": ...} of one figure, or None when either lacks it."""
    if row_b.get(key) is None or row_a.get(key) is None:
        return None
    if key in SHARES:
        d, low, high = newcombe(*share_counts(row_b, key), *share_counts(row_a, key))
        return {"value": d, "interval": [low, high], "how": "Newcombe hybrid score"}
    if key == "fd":
        sets_b, sets_a = fd_sets_of(row_b), fd_sets_of(row_a)
        d = row_b["fd"] - row_a["fd"]
        if not sets_b or not sets_a:
            return {"value": d, "interval": None, "how": "no per-shape features recorded"}
        diffs = fd_resamples(sets_b, seed=1) - fd_resamples(sets_a, seed=2)
        return {"value": d, "interval": percentile_interval(diffs), "how": f"bootstrap over shapes, {RESAMPLES}"}
    if key == "parts":
        pb, pa = [s["parts"] for s in row_b.get("per_shape", [])], [s["parts"] for s in row_a.get("per_shape", [])]
        if not pb or not pa:
            return {"value": row_b["parts"] - row_a["parts"], "interval": None, "how": "no per-shape parts recorded"}
        d, low, high = welch(pb, pa)
        return {"value": d, "interval": [low, high], "how": "Welch normal"}
    return None
