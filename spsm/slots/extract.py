"""From a segmented shape to its slot graph (Sec. 4.2 and supp. A), one stage after another."""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from ..config import ExtractionConfig
from ..data.part_count import check_part_count
from ..data.shape import Shape
from ..geometry import bounding_sphere_radius
from .adjacency import detect_adjacency, pair_radius
from .filters import check_connected, check_floating
from .graph import SlotGraph, part_edges_for
from .pruning import PartFacts, prune_adjacency
from .symmetry import PartCloud, detect_symmetry_groups, prune_symmetry_groups

PROBE_POINTS = 400  # query side of the symmetry chamfer tests (the other side uses every point)


def part_samples(shape: Shape, i: int, config: ExtractionConfig) -> np.ndarray:
    """Part i's surface samples (supp. A: uniform, ``points_per_part``), seeded per part."""
    return shape.parts[i].sample_points(config.points_per_part, seed=config.seed * 100_003 + i)


def part_clouds(shape: Shape, config: ExtractionConfig) -> list[PartCloud]:
    """Surface samples of every part (``part_samples``) with their trees and summaries."""
    clouds = []
    for i, part in enumerate(shape.parts):
        pts = part_samples(shape, i, config)
        centre = part.centre
        step = max(1, len(pts) // PROBE_POINTS)
        clouds.append(
            PartCloud(
                pts, cKDTree(pts), centre, part.extent, bounding_sphere_radius(part.mesh.vertices, centre), pts[::step]
            )
        )
    return clouds


def within(points: np.ndarray, tree: cKDTree, tau: float) -> np.ndarray:
    """Which of ``points`` lie within tau of the tree's points (supp. A: a slot is such a region)."""
    d, _ = tree.query(points, k=1, distance_upper_bound=tau)
    return d < tau


def slot_arrays(world: np.ndarray, partner: np.ndarray, centre: np.ndarray, extent: np.ndarray):
    """One slot's 12 features (its box in the part frame, absolute and relative to the part's extent),
    its points in the part frame and each point's distance d_o to the partner slot (Sec. 6)."""
    d_o, _ = cKDTree(partner).query(world, k=1)
    local = world - centre
    lo, hi = local.min(0), local.max(0)
    ext = np.maximum(extent, 1e-9)
    feature = np.concatenate([lo, hi, lo / ext, hi / ext]).astype(np.float32)
    return feature, local.astype(np.float32), d_o.astype(np.float32)


class _SlotMasks:
    """Which points of part a lie within tau of part b (computed once per ordered pair)."""

    def __init__(self, clouds, taus):
        self.clouds, self.taus = clouds, taus
        # A per-instance dict, not functools.lru_cache: a cached method keeps every instance (and its
        # clouds and KD-trees) alive for the life of the process (measured: +0.7 MB per extracted shape).
        self._masks: dict[tuple[int, int], np.ndarray] = {}

    def mask(self, a: int, b: int) -> np.ndarray:
        if (a, b) not in self._masks:
            tau = self.taus[(min(a, b), max(a, b))]
            self._masks[(a, b)] = within(self.clouds[a].points, self.clouds[b].tree, tau)
        return self._masks[(a, b)]

    def overlap(self, a: int, b: int, c: int) -> bool:
        """Three parts overlap at one region when one of them has a point in both its slots."""
        return any((self.mask(x, y) & self.mask(x, z)).any() for x, y, z in ((a, b, c), (b, a, c), (c, a, b)))


OFFICIAL_CUT_FACTOR = 1.5
"""The official code's slot cut (``ExtractionConfig.slot_cut="official"``): 1.5 times its adjacency threshold."""
OFFICIAL_MIN_DISTANCE_FACTOR = 1.01
"""... which, for a second-pass pair, is 1.01 times the pair's smallest point distance."""


def slot_taus(clouds, thetas: dict, config: ExtractionConfig) -> dict:
    """The radius each adjacent pair's slots are cut at (``config.slot_cut``).

    ``"tau"`` (supp. A, "the same threshold tau"): theta * r, the threshold that made the pair adjacent.
    ``"official"`` (not in the paper): 1.5 * 0.05 r for a pair adjacent in the first pass, 1.5 * 1.01 * d_min
    for one the second pass added (d_min: the pair's smallest point distance)."""
    if config.slot_cut == "tau":
        return {p: th * pair_radius(clouds[p[0]], clouds[p[1]]) for p, th in thetas.items()}
    out = {}
    for i, j in thetas:
        first = config.theta * pair_radius(clouds[i], clouds[j])
        d_min = float(clouds[j].tree.query(clouds[i].points, k=1)[0].min())
        out[(i, j)] = OFFICIAL_CUT_FACTOR * (first if d_min < first else OFFICIAL_MIN_DISTANCE_FACTOR * d_min)
    return out


def extract_slot_graph(
    shape: Shape, config: ExtractionConfig | None = None, *, details: dict | None = None
) -> SlotGraph:
    """The slot graph of ``shape`` (Sec. 4.2, supp. A).

    Raises ``ShapeRejected`` (with ``.reason``) when the shape fails a filter of supp. A.
    Pass a dict as ``details`` to receive the intermediate results (raw symmetry groups, the
    adjacency before pruning with each pair's theta, the pruning log) for teaching and debugging.
    """
    config = config or ExtractionConfig()
    name = shape.name or "unnamed"
    n = shape.num_parts
    check_part_count(name, n, config)
    clouds = part_clouds(shape, config)
    areas = np.array([p.mesh.area for p in shape.parts])
    check_floating(name, clouds, areas, config)
    bounds = [p.bounds for p in shape.parts]

    raw_groups = detect_symmetry_groups(clouds, config.symmetry_tolerance)
    groups = prune_symmetry_groups(raw_groups)
    thetas = detect_adjacency(clouds, bounds, raw_groups, config)
    check_connected(name, n, thetas)
    taus = slot_taus(clouds, thetas, config)
    masks = _SlotMasks(clouds, taus)
    facts = PartFacts(
        parent=[p.parent for p in shape.parts], centroid=np.stack([c.points.mean(0) for c in clouds]), area=areas
    )
    kept, log = prune_adjacency(n, set(thetas), raw_groups, groups, facts, masks.overlap, config)
    if details is not None:
        details.update(
            raw_symmetry_groups=raw_groups, adjacency=dict(thetas), taus=dict(taus), pruned=log, clouds=clouds
        )
    return _build_graph(shape, clouds, sorted(kept), taus, masks, groups)


def _build_graph(shape, clouds, contacts, taus, masks, groups) -> SlotGraph:
    """Slots: the points of P_i within tau of P_j (one slot per contact pair), features and edges."""
    slot_part, slot_other, idx = [], [], []
    contact_edges = []
    for i, j in contacts:
        for a, b in ((i, j), (j, i)):
            slot_part.append(a)
            slot_other.append(b)
            idx.append(np.flatnonzero(masks.mask(a, b)))
        contact_edges.append((len(slot_part) - 2, len(slot_part) - 1))
    slot_part = np.array(slot_part, np.int64)
    centres = np.stack([c.centre for c in clouds])
    extents = np.stack([c.extent for c in clouds])
    feats, pts, dists = [], [], []
    for s, (a, b) in enumerate(zip(slot_part, slot_other)):
        world = clouds[a].points[idx[s]]
        partner = clouds[b].points[idx[s ^ 1]]  # slots come in pairs (2k, 2k+1)
        feature, local, d_o = slot_arrays(world, partner, centres[a], extents[a])
        feats.append(feature)
        pts.append(local)
        dists.append(d_o)
    return SlotGraph(
        part_centres=centres,
        part_extents=extents,
        part_labels=[p.label for p in shape.parts],
        part_meshes=[p.mesh for p in shape.parts],
        part_sources=[(shape.name, i) for i in range(shape.num_parts)],
        slot_part=slot_part,
        slot_other=np.array(slot_other, np.int64),
        features=np.array(feats, np.float32).reshape(-1, 12),
        slot_points=pts,
        slot_dists=dists,
        contact_edges=np.array(contact_edges, np.int64).reshape(-1, 2),
        part_edges=part_edges_for(slot_part),
        symmetry_groups=groups,
        taus={p: taus[p] for p in contacts},
        name=shape.name,
    )
