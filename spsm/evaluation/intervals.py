"""95 % intervals for the shares of Table 1 (not in the paper, which reports point values only).

A share measured on n shapes is a binomial proportion: on 32 shapes one shape moves it 3 points.  The
Wilson score interval (Wilson 1927) keeps its coverage near 95 % for small n and for shares near 0 or
100, where the normal approximation p ± 1.96 sqrt(p(1-p)/n) gives intervals outside [0, 100] or of width 0.
"""

from __future__ import annotations

import math

Z95 = 1.959964  # the normal quantile of a two-sided 95 % interval


def wilson(successes: int, n: int, z: float = Z95) -> tuple[float, float]:
    """(low, high) in percent of the Wilson score interval for ``successes`` out of ``n``."""
    if n <= 0:
        raise ValueError(f"a share needs at least one trial; got n = {n}.")
    if not 0 <= successes <= n:
        raise ValueError(f"successes must lie in [0, n]; got {successes} of {n}.")
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return 100.0 * max(0.0, centre - half), 100.0 * min(1.0, centre + half)


def share_interval(percent: float, n: int) -> tuple[float, float]:
    """The Wilson interval of a share given in percent of ``n`` items (its count recovered by rounding)."""
    return wilson(round(percent * n / 100.0), n)
