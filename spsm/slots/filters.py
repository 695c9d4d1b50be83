"""The data filters of supp. A ("Obtaining Part Level Geometry"), each a ``ShapeRejected`` reason.

- "too-few-parts" / "too-many-parts": shapes with only 1 part or more than 30 parts
  (``spsm/data/part_count.py``: loading applies it too);
- "floating-geometry": a part whose point cloud has a DBSCAN cluster much smaller than another
  (a stray bit of geometry; parts made of several equal pieces, like a pair of runners, pass);
- "disconnected": the adjacency graph does not join every part.
"""

from __future__ import annotations

import numpy as np
from sklearn.cluster import DBSCAN

from ..config import ExtractionConfig
from ..errors import ShapeRejected
from .pruning import is_connected


def cluster_sizes(points: np.ndarray, area: float, config: ExtractionConfig) -> list[int]:
    """Sizes of the DBSCAN clusters of one part's points, noise points counting as clusters of one."""
    step = max(1, len(points) // config.dbscan_points)
    sample = points[::step]
    eps = config.dbscan_eps_spacing * np.sqrt(area / len(sample))
    labels = DBSCAN(eps=eps, min_samples=config.dbscan_min_samples).fit(sample).labels_
    sizes = [int((labels == k).sum()) for k in range(labels.max() + 1)]
    return sizes + [1] * int((labels < 0).sum())


def check_floating(name: str, clouds, areas, config: ExtractionConfig) -> None:
    for i, (c, area) in enumerate(zip(clouds, areas)):
        sizes = cluster_sizes(c.points, area, config)
        if len(sizes) > 1 and min(sizes) < config.floating_cluster_ratio * max(sizes):
            raise ShapeRejected(
                "floating-geometry",
                f"shape {name!r}, part {i}: its points form {len(sizes)} "
                f"clusters and one holds {min(sizes)} of {max(sizes)}: floating geometry (supp. A).",
            )


def check_connected(name: str, n: int, edges) -> None:
    if not is_connected(n, edges):
        touched = {p for e in edges for p in e}
        alone = sorted(set(range(n)) - touched)
        detail = (
            f"parts {', '.join(map(str, alone))} touch no other part" if alone else "its parts form separate pieces"
        )
        raise ShapeRejected("disconnected", f"shape {name!r} is disconnected: {detail} (supp. A).")
