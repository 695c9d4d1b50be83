"""A faster solver for the same Sec. 6 objective: Levenberg–Marquardt on re-searched nearest neighbours.

Once every slot point p has its nearest partner point q* (the min of Sec. 6), the offset
Δ = T_i p − T_j q* = s_i∘p + t_i − s_j∘q* − t_j is *linear* in the unknowns (translations and
anisotropic scales), and the term (|Δ| − d_o)² depends on Δ alone.  So each step

1. searches q* for every slot point at the current pose (exact, k-d trees);
2. builds, for these matches, the gradient and a positive semi-definite curvature of the loss: per
   point, in Δ-space, gradient r·n and curvature n nᵀ + c (I − n nᵀ) with r = |Δ| − d_o, n = Δ/|Δ|
   and c = max(0, r/|Δ|) (the Gauss–Newton term plus the tangential part of the exact Hessian where
   that part is positive); mapped to the unknowns through dΔ/dθ and summed per slot; plus the
   scale prior's gradient and curvature;
3. solves the damped normal equations (H + λ(diag H + μ)) δ = −g, searches q* again at the trial
   pose and keeps the step only if the loss there (exact nearest neighbours) is lower; otherwise
   it damps more (Levenberg–Marquardt).  The μ term also pins the one global translation the
   objective cannot see.

Phases follow the paper's order: translations only, then translations and scales together (one
joint step sees how they trade off, where Adam has to take turns).  The first rounds use a subset of
each slot's points as the p of the sum (``coarse_points_per_slot``; q still ranges over the whole
partner slot), which is enough to find the basin; the last rounds use every point, so the result
minimises the full objective.  While scales are all 1 (the translation phase) the k-d trees are
built once, in the parts' own frames.  About ten searches replace 1500 Adam iterations;
``benchmarks/assembly.py`` measures both.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

from .optimize import Run
from .problem import check_graph


class _Problem:
    """One graph's slot points in part frames (float64), per-slot parts, partner slots and trees."""

    def __init__(self, graph):
        check_graph(graph)
        self.P = graph.num_parts
        self.points = np.concatenate([np.asarray(p, np.float64) for p in graph.slot_points]).reshape(-1, 3)
        self.d_o = np.concatenate([np.asarray(d, np.float64) for d in graph.slot_dists])
        self.count = np.array([len(p) for p in graph.slot_points], np.int64)
        self.start = np.concatenate([[0], np.cumsum(self.count)[:-1]]).astype(np.int64)
        self.partner = np.empty(graph.num_slots, np.int64)
        for a, b in graph.contact_edges:
            self.partner[a], self.partner[b] = b, a
        self.slot_part = np.asarray(graph.slot_part, np.int64)
        self.point_part = np.repeat(self.slot_part, self.count)
        self.frame_trees = [cKDTree(self.points[s : s + c]) for s, c in zip(self.start, self.count)]
        # unknowns are [t.ravel(), s.ravel()]; per slot the 12 it touches: t_i, t_j, s_i, s_j
        i, j, ax = self.slot_part, self.slot_part[self.partner], np.arange(3)
        self.slot_index = np.concatenate(
            [
                3 * i[:, None] + ax,
                3 * j[:, None] + ax,
                3 * self.P + 3 * i[:, None] + ax,
                3 * self.P + 3 * j[:, None] + ax,
            ],
            1,
        )

    def rows(self, per_slot: int | None):
        """The point rows used as p: all, or an even spread of at most ``per_slot`` of each slot."""
        if per_slot is None or per_slot >= self.count.max():
            return _Rows(self, np.arange(len(self.points)), self.count)
        picks = [
            s + np.unique(np.linspace(0, c - 1, min(c, per_slot)).round().astype(np.int64))
            for s, c in zip(self.start, self.count)
        ]
        return _Rows(self, np.concatenate(picks), np.array([len(p) for p in picks], np.int64))


class _Rows:
    """A subset of the slot points (contiguous per slot) used as the p of the Sec. 6 sum."""

    def __init__(self, prob: _Problem, rows: np.ndarray, count: np.ndarray):
        self.rows, self.count = rows, count
        self.start = np.concatenate([[0], np.cumsum(count)[:-1]]).astype(np.int64)
        self.slices = [slice(int(s), int(s + c)) for s, c in zip(self.start, count)]
        self.points, self.d_o = prob.points[rows], prob.d_o[rows]
        self.part = prob.point_part[rows]
        self.other = prob.slot_part[prob.partner][np.repeat(np.arange(len(count)), count)]
        self.share = len(prob.points) / len(rows)  # to report the subset sum at full scale


def _nearest(prob: _Problem, sub: _Rows, t, s):
    """(posed p, posed q*, q* in its part frame) for every row of ``sub``, exact nearest neighbours."""
    world = sub.points * s[sub.part] + t[sub.part]
    q = np.empty_like(world)
    for a, sl in enumerate(sub.slices):
        b = int(prob.partner[a])
        j = int(prob.slot_part[b])
        x = world[sl]
        if np.all(s[j] == 1.0):  # partner unscaled: its frame tree holds
            idx = prob.frame_trees[b].query(x - t[j])[1]
        else:
            partner = prob.points[prob.start[b] : prob.start[b] + prob.count[b]]
            idx = cKDTree(partner * s[j] + t[j]).query(x)[1]
        q[sl] = prob.points[prob.start[b] + idx]
    return world, q


class _State:
    """Pose, matches, offsets and the loss at one point of the search, on the rows of ``sub``."""

    def __init__(self, prob: _Problem, sub: _Rows, t, s, prior_weight: float):
        self.t, self.s = t, s
        world, self.q = _nearest(prob, sub, t, s)
        self.delta = world - (self.q * s[sub.other] + t[sub.other])
        self.dist = np.sqrt((self.delta**2).sum(1))
        self.r = self.dist - sub.d_o
        self.objective = float((self.r**2).sum())
        self.loss = self.objective + prior_weight * float(((1 - s) ** 4).sum())


def _system(prob: _Problem, sub: _Rows, st: _State, prior_weight: float):
    """Half-gradient g and curvature H of the loss at ``st`` for its matches (unknowns [t, s])."""
    safe = np.where(st.dist > 0, st.dist, 1.0)
    n = np.where(st.dist[:, None] > 0, st.delta / safe[:, None], 0.0)
    # curvature in Δ-space: c I + w n nᵀ with c = max(0, r/|Δ|) in [0, 1) and w = 1 - c
    c = np.where(st.dist > 0, np.clip(st.r / safe, 0.0, None), np.where(sub.d_o == 0, 1.0, 0.0))
    w = 1.0 - c
    # dΔ/dθ for the local unknowns [t_i, t_j, s_i, s_j]: I, -I, diag(p), -diag(q*); coef[:, b, k]
    # is block b's coefficient on axis k (local column 3b + k)
    coef = np.stack([np.ones_like(sub.points), -np.ones_like(sub.points), sub.points, -st.q], 1)  # (n, 4, 3)
    v = (coef * n[:, None, :]).reshape(-1, 12)  # Jᵀ n per point
    # rows whose Gram matrix, per slot, is the curvature: sqrt(w) Jᵀn, and sqrt(c) coef per axis
    rows = np.concatenate(
        [np.sqrt(w)[:, None] * v, (np.sqrt(c)[:, None, None] * coef).transpose(0, 2, 1).reshape(-1, 12)], 1
    )
    g_slot = np.add.reduceat(st.r[:, None] * v, sub.start, axis=0)
    size = 6 * prob.P
    H, g = np.zeros((size, size)), np.zeros(size)
    for slot, sl in enumerate(sub.slices):
        m = rows[sl]
        gram = m.T @ m  # (24, 24)
        block = gram[:12, :12].copy()
        for k in range(3):  # the c I part: axis k only
            o = 12 + 4 * k
            block[k::3, k::3] += gram[o : o + 4, o : o + 4]
        idx = prob.slot_index[slot]
        H[np.ix_(idx, idx)] += block
    np.add.at(g, prob.slot_index, g_slot)
    # scale prior w (1 - s)^4: half-gradient -2w(1 - s)^3, half-curvature 6w(1 - s)^2
    u = (1 - st.s).ravel()
    diag = np.arange(3 * prob.P, size)
    g[diag] += -2 * prior_weight * u**3
    H[diag, diag] += 6 * prior_weight * u**2
    return H, g


def _phase(prob, sub, st, active, config, log):
    """Damped Gauss–Newton steps on the ``active`` unknowns until the loss stops falling."""
    lam, P = config.gn_damping, prob.P
    floor = config.gn_stop_rms**2 * len(sub.rows)
    eye = np.eye(len(active))
    for _ in range(config.gn_iterations):
        if st.loss <= floor:
            break
        H, g = _system(prob, sub, st, config.scale_prior_weight)
        Ha, ga = H[np.ix_(active, active)], g[active]
        trial = None
        while lam < 1e8:
            step = np.zeros(6 * P)
            step[active] = np.linalg.solve(Ha + lam * (np.diag(np.diag(Ha)) + config.gn_ridge * eye), -ga)
            t = st.t + step[: 3 * P].reshape(P, 3)
            s = np.maximum(st.s + step[3 * P :].reshape(P, 3), config.min_scale)
            trial = _State(prob, sub, t, s, config.scale_prior_weight)
            if trial.loss < st.loss:
                break
            lam, trial = lam * 4, None
        if trial is None:  # no damping lowers the loss: a minimum
            break
        base = st
        for k in range(config.gn_extrapolate):  # the step went down: try it longer
            f = 2.0 ** (k + 1)
            t = base.t + f * step[: 3 * P].reshape(P, 3)
            s = np.maximum(base.s + f * step[3 * P :].reshape(P, 3), config.min_scale)
            longer = _State(prob, sub, t, s, config.scale_prior_weight)
            if longer.loss >= trial.loss:
                break
            trial = longer
        old, st = st.loss, trial
        lam = max(lam / 3, 1e-9)
        log(st, sub)
        if old - st.loss <= config.gn_tol * old:
            break
    return st


def gauss_newton_run(graph, t0, config, record_every: int | None = None) -> Run:
    """One attempt from start translations ``t0`` (scales start at 1): translations, then both,
    first on ``config.coarse_points_per_slot`` points per slot, then on all of them."""
    prob = _Problem(graph)
    P = prob.P
    curve, frames = [], []

    def log(st, sub):
        curve.append(st.objective * sub.share + (st.loss - st.objective))
        if record_every:
            frames.append((len(curve) - 1, st.t.copy(), st.s.copy()))

    t, s = np.asarray(t0, np.float64).reshape(P, 3).copy(), np.ones((P, 3))
    stages = [prob.rows(config.coarse_points_per_slot)] if config.coarse_points_per_slot else []
    stages.append(prob.rows(None))
    phases = [np.arange(3 * P)] + ([np.arange(6 * P)] if config.alternating_iterations > 0 else [])
    for sub in stages:
        st = _State(prob, sub, t, s, config.scale_prior_weight)
        log(st, sub)
        for active in phases if sub is stages[-1] else phases[:1]:  # the subset: translations only
            st = _phase(prob, sub, st, active, config, log)
        t, s = st.t, st.s
    return Run(t, s, st.objective, len(prob.points), np.array(curve), frames)


def gauss_newton(graphs, starts, config, record_every: int | None = None, bar=None) -> list[Run]:
    """``optimize`` for ``config.solver == "gauss-newton"``: one attempt per graph (``bar`` counts graphs)."""
    if bar is not None:
        bar.reset(total=len(graphs))
    runs = []
    for g, t0 in zip(graphs, starts):
        runs.append(gauss_newton_run(g, t0, config, record_every))
        if bar is not None:
            bar.update(1)
    return runs
