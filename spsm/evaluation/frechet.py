"""FD (Sec. 7, Table 1): the Fréchet distance between two sets of classifier features.

Heusel et al. 2017 (FID), on PointNet features instead of Inception ones: fit a Gaussian to each
set and take  FD = |mu_a - mu_b|^2 + tr(S_a + S_b - 2 (S_a S_b)^(1/2)),  the matrix square root by
``scipy.linalg.sqrtm``.  Like FID it is biased upwards for small sets: compare figures computed
from sets of the same sizes.
"""

from __future__ import annotations

import warnings

import numpy as np
from scipy import linalg

from ..errors import SpsmError


def frechet_distance(a: np.ndarray, b: np.ndarray, eps: float = 1e-6) -> float:
    """FD between feature sets ``a`` (n, d) and ``b`` (m, d), n, m >= 2."""
    a, b = np.asarray(a, np.float64), np.asarray(b, np.float64)
    if a.ndim != 2 or b.ndim != 2 or a.shape[1] != b.shape[1] or len(a) < 2 or len(b) < 2:
        raise SpsmError(f"FD needs two (n, d) feature sets with the same d and n >= 2; got {a.shape} and {b.shape}.")
    mu_a, mu_b = a.mean(0), b.mean(0)
    s_a, s_b = np.atleast_2d(np.cov(a, rowvar=False)), np.atleast_2d(np.cov(b, rowvar=False))  # (D, D), also D = 1
    with warnings.catch_warnings():  # fewer shapes than feature dimensions: singular, as expected
        warnings.simplefilter("ignore", linalg.LinAlgWarning)
        root = linalg.sqrtm(s_a @ s_b)
        if not np.isfinite(root).all():  # nudge both diagonals (as FID's reference code does)
            off = eps * np.eye(len(s_a))
            root = linalg.sqrtm((s_a + off) @ (s_b + off))
    root = np.real(root)  # imaginary parts are numerical noise
    diff = mu_a - mu_b
    return float(max(diff @ diff + np.trace(s_a) + np.trace(s_b) - 2.0 * np.trace(root), 0.0))
