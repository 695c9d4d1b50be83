"""Configuration of slot-graph extraction.

Defaults are the paper's numbers; where the toy scale or an unstated detail needs a number of our
own, the field's comment says so.  Every field is read by exactly one stage of ``spsm.slots``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace


@dataclass(frozen=True)
class ExtractionConfig:
    """Parameters of Sec. 4.2 and supplement A ("Extracting Relationships Between Parts")."""

    # Supp. A: "we sample the surface of each part uniformly to obtain a 3000-point representation".
    points_per_part: int = 3000
    # Supp. A, "Detecting Adjacency": tau = theta * r, r = the pair's average bounding-sphere radius.
    theta: float = 0.05
    # Supp. A, second pass: theta = 0.1 next to a symmetry group ...
    theta_symmetric: float = 0.1
    # ... and 0.3 when the group has more than 3 parts and at least 3 others touch the neighbour.
    theta_symmetric_large: float = 0.3
    large_group_min_parts: int = 4          # "more than 3 parts"
    large_group_min_adjacent: int = 3       # "at least 3 other parts are adjacent to B"
    # Supp. A, filters: "We remove shapes that contain only 1 part or more than 30 parts."
    min_parts: int = 2
    max_parts: int = 30
    # Not in the paper: a symmetry holds when the symmetric chamfer distance of the transformed
    # point clouds is below this share of the pair's average bounding-sphere radius.  Sampling
    # noise alone is about 0.01 at 3000 points; real near-misses of toy parts are above 0.1.
    symmetry_tolerance: float = 0.04
    # Not in the paper: "significantly" and "roughly the same" of the triplet heuristics (supp. A).
    significant_ratio: float = 1.5          # a is significantly larger than b when a > 1.5 b
    roughly_equal_ratio: float = 1.1        # a and b are roughly equal when max/min < 1.1
    # Supp. A, triplet heuristic 2: "at least a distance of 0.05 away from each" (y coordinates).
    centroid_gap: float = 0.05
    # Not in the paper: DBSCAN parameters of the floating-geometry filter.  eps is this many times
    # the mean spacing of the sampled points (sqrt(area / points)); a cluster "significantly
    # smaller" than the largest one holds fewer than ``floating_cluster_ratio`` of its points.
    dbscan_eps_spacing: float = 4.0
    dbscan_min_samples: int = 4
    dbscan_points: int = 600                # DBSCAN runs on this many of the part's samples
    floating_cluster_ratio: float = 0.1
    seed: int = 0

    def to_dict(self) -> dict:
        return asdict(self)

    def replace(self, **changes) -> "ExtractionConfig":
        return replace(self, **changes)


PAPER = ExtractionConfig()
