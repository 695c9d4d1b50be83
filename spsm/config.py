"""Configuration of slot-graph extraction (``ExtractionConfig``) and of the assembly optimizer
(``AssemblyConfig`` and its faster option ``FAST_ASSEMBLY``).

Defaults are the paper's numbers; where the toy scale or an unstated detail needs a number of our
own, the field's comment says so.  Every field of ``ExtractionConfig`` is read by exactly one stage
of ``spsm.slots``; ``AssemblyConfig`` is read by ``spsm.assembly``.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace

from .domains import FLAG, check_domains, choice, number, positive, whole, within

SLOT_CUTS = ("tau", "official")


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
    large_group_min_parts: int = 4  # "more than 3 parts"
    large_group_min_adjacent: int = 3  # "at least 3 other parts are adjacent to B"
    # Supp. A: "We use the same threshold tau for computing the points for each slot": "tau" cuts a pair's
    # slots at the theta * r that made it adjacent (up to 0.3 r beside symmetry groups).  "official" is the
    # official code's reading (brownvc/spsm, parse_partnet.py create_adj): 1.5 * 0.05 r for a first-pass pair,
    # 1.5 * 1.01 * the pair's smallest point distance for a second-pass one (not in the paper).
    slot_cut: str = "tau"
    # Supp. A, filters: "We remove shapes that contain only 1 part or more than 30 parts."
    min_parts: int = 2
    max_parts: int = 30
    # Not in the paper: a symmetry holds when the symmetric chamfer distance of the transformed
    # point clouds is below this share of the pair's average bounding-sphere radius.  Sampling
    # noise alone is about 0.01 at 3000 points; real near-misses of toy parts are above 0.1.
    symmetry_tolerance: float = 0.04
    # Not in the paper: "significantly" and "roughly the same" of the triplet heuristics (supp. A).
    significant_ratio: float = 1.5  # a is significantly larger than b when a > 1.5 b
    roughly_equal_ratio: float = 1.1  # a and b are roughly equal when max/min < 1.1
    # Supp. A, triplet heuristic 2: "at least a distance of 0.05 away from each" (y coordinates).
    centroid_gap: float = 0.05
    # Not in the paper: DBSCAN parameters of the floating-geometry filter.  eps is this many times
    # the mean spacing of the sampled points (sqrt(area / points)); a cluster "significantly
    # smaller" than the largest one holds fewer than ``floating_cluster_ratio`` of its points.
    dbscan_eps_spacing: float = 4.0
    dbscan_min_samples: int = 4
    dbscan_points: int = 600  # DBSCAN runs on this many of the part's samples
    floating_cluster_ratio: float = 0.1
    seed: int = 0

    def __post_init__(self):
        if self.slot_cut not in SLOT_CUTS:
            raise ValueError(f"slot_cut must be one of {', '.join(SLOT_CUTS)}, got {self.slot_cut!r}.")

    def to_dict(self) -> dict:
        return asdict(self)

    def replace(self, **changes) -> ExtractionConfig:
        return replace(self, **changes)


@dataclass(frozen=True)
class AssemblyConfig:
    """Parameters of the assembly optimizer (Sec. 6, "Optimization Process").

    The schedule's iteration counts are the paper's.  The rest (Adam, its rate, the start) are ours or
    the official code's; each comment says why (``benchmarks/assembly.py`` measures the options).
    """

    # Sec. 6: "we optimize for translation only for the first 1000 iterations, and then alternate
    # between translation and scaling every 50 iterations for the next 500 iterations."
    translation_iterations: int = within(1000, whole(0))
    alternating_iterations: int = within(500, whole(0))
    alternate_every: int = within(50, whole(1))
    # Sec. 6 says "we minimize this objective using gradient descent"; Adam is our choice (the official
    # code's too).  The official code's rate is 0.005, dropped to 0.001 at iteration 1000; ours stays
    # 0.005 throughout (see ``keep_best``).
    learning_rate: float = within(0.005, positive())
    # Not in the paper (Sec. 6 says nothing about the initial poses): "slots", the default, is a
    # least-squares start from the slot centroids (forgets the world pose but is not blind); the
    # official code's random start ("random") falls into local minima at 1-2 %.
    init: str = within("slots", choice("slots", "random"))
    # Not in the paper: the slot start matches the centroids of each slot's contact core, the points
    # whose d_o lies in the lowest 30 % of the slot's range.  Whole-slot centroids are biased by
    # the margin band (a leg's slot reaches down its side): 4-5 % off on the toy data, the core ~1 %.
    start_core_share: float = within(0.3, number(0, 1, open_low=True))
    # The official code's random start: part offsets drawn from N(0, 0.2^2) per axis.
    random_offset_std: float = within(0.2, number(0))
    # The official code computes 100 * sum (1 - s)^4 but never adds it to the loss; without it,
    # parts with a free end change length by 27-100 % at no cost, so we add it.
    scale_prior_weight: float = within(100.0, number(0))
    # The official code makes up to five attempts, retrying only after an error; we retry runs whose
    # loss stays up.
    restarts: int = within(4, whole(0))
    # Not in the paper: a run counts as stuck when its RMS residual per slot point is above this
    # (shapes are about unit size; sampling noise of a true fit is far below it).
    restart_rms: float = within(1e-3, number(0))
    # Not in the paper: restarts of the slot start jitter it by N(0, this^2) per axis.
    restart_jitter: float = within(0.02, number(0))
    # Not in the paper: the nearest neighbours q of the min are searched again when some part has
    # moved by more than ``rematch_shift`` (a sixth of the slot point spacing at 3000 points per
    # part) since the last search, and at least every ``rematch_every`` iterations.  In between,
    # the matched pairs are kept (as in ICP).  rematch_every = 1 is the objective exactly as
    # written, at every iteration; benchmarks/assembly.py measures both.
    rematch_every: int = within(50, whole(1))
    rematch_shift: float = within(0.002, number(0))
    # ... but not more often than every ``rematch_gap`` iterations: a part that cannot settle (a
    # mixed-source graph) would otherwise force a full search at every step.
    rematch_gap: int = within(5, whole(1))
    # Not in the paper: how the min over q is searched, "tree" (scipy k-d trees, fastest on CPU) or
    # "blocks" (padded batched torch products, runs on any torch device); both are exact.
    matcher: str = within("tree", choice("tree", "blocks"))
    # Not in the paper, off by default: stop a phase early when the loss fell by less than this
    # share over the last ``alternate_every`` iterations (a faster option).
    early_stop_tol: float | None = within(None, positive(none=True))
    # Not in the paper: scales are kept above this so that no part collapses or flips.
    min_scale: float = within(0.05, positive())
    # Not in the paper: return the lowest-loss pose of the run (or the last, if lower).  At a constant
    # learning rate Adam passes through the minimum (on the toy shapes, the source pose to a loss
    # of 1e-13) and then keeps stepping about it, so the last iterate is a draw from a band one to
    # two orders of magnitude wide (benchmarks/assembly.py); the lowest one is what the run found.
    keep_best: bool = within(True, FLAG)
    # Not in the paper: "adam" runs Adam on the paper's schedule above; "gauss-newton" minimises the
    # same objective (and prior) with damped Gauss-Newton steps on nearest neighbours searched again
    # at every step, translations first, then translations and scales (``assembly/gauss_newton.py``);
    # a faster option, see ``FAST_ASSEMBLY``.
    solver: str = within("adam", choice("adam", "gauss-newton"))
    # Gauss-Newton only: at most this many accepted steps per phase; a phase ends when a step lowers
    # the loss by less than ``gn_tol`` of it, or no damping makes it go down.
    gn_iterations: int = within(50, whole(1))
    gn_tol: float = within(1e-4, number(0))
    # Gauss-Newton only: ... or once the RMS residual per slot point is below this (a fit exact to
    # about a millionth of the shape's size; float64 rounding alone leaves ~1e-8).
    gn_stop_rms: float = within(1e-6, number(0))
    # Gauss-Newton only: starting damping lambda (Levenberg-Marquardt, times diag H + gn_ridge).
    gn_damping: float = within(1e-3, number(0))
    gn_ridge: float = within(1e-6, number(0))
    # Gauss-Newton only: after a step that lowers the loss, try it 2, 4, ... 2^this times as long and
    # keep the longest that still lowers it.  A part with one long contact strip (a door on its
    # hinge) otherwise slides into place by a millimetre per step (storage-test-0029: 34 steps -> 16).
    gn_extrapolate: int = within(3, whole(0))
    # Gauss-Newton only: the first rounds sum over an even spread of at most this many points of
    # each slot (the nearest partner point is still searched among all the partner's points); the
    # last rounds use every point.  None: all points throughout.  On the test split 64 took the
    # median storage shape from 0.29 s to 0.07 s with the same shapes in place.
    coarse_points_per_slot: int | None = within(64, whole(1, none=True))

    def __post_init__(self):
        check_domains(self)  # every field's domain, stated beside it

    def to_dict(self) -> dict:
        return asdict(self)

    def replace(self, **changes) -> AssemblyConfig:
        return replace(self, **changes)


# The faster option for the same objective and prior: Levenberg-Marquardt steps on nearest
# neighbours searched again at every step instead of 1500 Adam iterations (benchmarks/assembly.py
# measures both; the README's assembly table has the figures).
FAST_ASSEMBLY = AssemblyConfig(solver="gauss-newton")
