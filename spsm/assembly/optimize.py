"""One attempt of the Sec. 6 optimisation for a batch of slot graphs, vectorised.

Every shape of the batch runs the paper's schedule (``schedule.py``) on its own iteration count,
so that with early stopping a converged shape can skip ahead or finish while the others go on;
finished shapes leave the batch once they are a third of it (the tensors are re-packed).  Each
shape also searches nearest neighbours again on its own (``_search_due``), and a re-pack keeps the
matches, so a shape's run is the same whatever shapes share its batch.
"""

from __future__ import annotations

from contextlib import contextmanager
from dataclasses import dataclass, field

import numpy as np
import torch

from .adam import MaskedAdam
from .matching import make_matcher
from .objective import loss_and_grad, objective
from .problem import pack
from .schedule import total_iterations, translating

REPACK_SHARE = 1 / 3


@dataclass
class Run:
    """The outcome of one attempt for one graph."""

    translations: np.ndarray  # (N, 3)
    scales: np.ndarray  # (N, 3)
    objective: float  # Sec. 6 objective at the end, exact nearest neighbours
    points: int  # slot points (for the RMS residual)
    curve: np.ndarray  # loss (objective + prior) before each iteration run
    frames: list = field(default_factory=list)  # (iteration, translations, scales) snapshots

    @property
    def rms(self) -> float:
        return float(np.sqrt(self.objective / max(self.points, 1)))


class _Batch:
    """Tensors and optimizer state of the shapes still running."""

    def __init__(self, graphs, ids, t, s, adam_t, adam_s, dtype, device, matcher):
        self.graphs, self.ids, self.matcher_kind = graphs, ids, matcher
        self.problem = pack([graphs[i] for i in ids], dtype, device)
        self.matcher = make_matcher(self.problem, matcher)
        self.t, self.s, self.adam_t, self.adam_s = t, s, adam_t, adam_s
        self.match = None
        # the lowest-loss pose of each shape so far (``AssemblyConfig.keep_best``)
        self.best_loss = np.full(len(ids), np.inf)
        self.best_t, self.best_s = t.clone(), s.clone()
        # the largest |p| per axis over each part's slot points: scale changes move points by at most this
        rows = self.problem.point_part[:, None].expand(-1, 3)
        self.reach = torch.zeros_like(t).scatter_reduce(0, rows, self.problem.points.abs().to(t.dtype), "amax")

    def rematch(self, due: np.ndarray | None = None) -> None:
        """Search the nearest partner point of every slot point of the shapes in ``due`` (a (B,) mask;
        all shapes if None) again (the min of Sec. 6); the other shapes keep their matches."""
        if self.match is None or due is None or due.all():
            self.match = self.matcher.at(self.t, self.s)
            self.matched_at = (self.t.clone(), self.s.clone())
            self.since_search = np.zeros(len(self.ids), np.int64)
        else:
            shapes = np.flatnonzero(due)
            self.match = self.matcher.at(self.t, self.s, shapes=shapes, previous=self.match)
            parts = torch.as_tensor(due, device=self.t.device)[self.problem.part_shape][:, None]
            t0, s0 = self.matched_at
            self.matched_at = (torch.where(parts, self.t, t0), torch.where(parts, self.s, s0))
            self.since_search[shapes] = 0
        self.matched = self.problem.points.index_select(0, self.match)

    def moved(self) -> np.ndarray:
        """(B,) the largest displacement of any of a shape's slot points since its last search (a bound)."""
        t0, s0 = self.matched_at
        shift = torch.linalg.vector_norm(self.t - t0, dim=1) + torch.linalg.vector_norm(
            (self.s - s0) * self.reach, dim=1
        )
        per_shape = shift.new_zeros(len(self.ids)).scatter_reduce(0, self.problem.part_shape, shift, "amax")
        return per_shape.cpu().numpy()

    def remember(self, loss: np.ndarray) -> None:
        """Keep the current pose of every shape whose loss is its lowest so far."""
        better = loss < self.best_loss
        if better.all():
            self.best_loss = loss.copy()
            self.best_t.copy_(self.t)
            self.best_s.copy_(self.s)
        elif better.any():
            self.best_loss = np.where(better, loss, self.best_loss)
            rows = torch.as_tensor(better, device=self.t.device)[self.problem.part_shape][:, None]
            self.best_t = torch.where(rows, self.t, self.best_t)
            self.best_s = torch.where(rows, self.s, self.best_s)

    def keep(self, local: list[int], dtype, device) -> _Batch:
        off = self.problem.part_offset
        parts = torch.as_tensor(np.concatenate([np.arange(off[b], off[b + 1]) for b in local]))
        at, as_ = self.adam_t.take(parts), self.adam_s.take(parts)
        out = _Batch(
            self.graphs, [self.ids[b] for b in local], at.param, as_.param, at, as_, dtype, device, self.matcher_kind
        )
        out.best_loss = self.best_loss[local]
        out.best_t, out.best_s = self.best_t[parts], self.best_s[parts]
        if self.match is not None:  # the kept shapes' matches, renumbered to the new rows
            point_shape = self.problem.point_shape.cpu().numpy()
            rows = np.flatnonzero(np.isin(point_shape, local))  # kept rows, in the order pack() lays them out
            renumber = np.full(len(point_shape), -1, np.int64)
            renumber[rows] = np.arange(len(rows))
            out.match = torch.as_tensor(renumber[self.match.cpu().numpy()[rows]], device=self.match.device)
            out.matched = out.problem.points.index_select(0, out.match)
            out.matched_at = (self.matched_at[0][parts], self.matched_at[1][parts])
            out.since_search = self.since_search[local]
        return out


@contextmanager
def one_thread():
    """Run torch on one thread: the tensors here are small (thousands of rows), and on a shared
    2-core machine a second thread made a run 5x slower (waiting for a busy core), not faster."""
    before = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        yield
    finally:
        torch.set_num_threads(before)


def optimize(graphs, starts, config, **options):
    """Run the schedule from the given start translations (list of (N, 3)); scales start at 1."""
    with one_thread():
        return _optimize(graphs, starts, config, **options)


def _optimize(graphs, starts, config, *, dtype=torch.float64, device="cpu", record_every: int | None = None, bar=None):
    """``bar``: a tqdm bar that follows the furthest shape's iteration (a new total per attempt)."""
    total = total_iterations(config)
    if bar is not None:
        bar.reset(total=total)
    t = torch.as_tensor(np.concatenate(starts), dtype=dtype, device=device).reshape(-1, 3).clone()
    s = torch.ones_like(t)
    adam_t, adam_s = MaskedAdam(t, config.learning_rate), MaskedAdam(s, config.learning_rate)
    batch = _Batch(graphs, list(range(len(graphs))), t, s, adam_t, adam_s, dtype, device, config.matcher)
    its = np.zeros(len(graphs), np.int64)
    curves = np.full((len(graphs), total), np.nan)
    frames = [[] for _ in graphs]
    results: dict[int, tuple] = {}
    while batch.ids:
        p = batch.problem
        ids = np.array(batch.ids)
        alive = np.array([i not in results for i in ids])
        if batch.match is None:
            batch.rematch()
        else:
            due = _search_due(batch, config)
            if due.any():
                batch.rematch(due)
        loss, g_t, g_s = loss_and_grad(p, batch.t, batch.s, batch.match, config.scale_prior_weight, batch.matched)
        loss = loss.detach().cpu().numpy()
        if config.keep_best:
            batch.remember(np.where(alive, loss, np.inf))
        running = ids[alive]
        in_t = translating(its[ids], config)
        if record_every:
            for b in np.flatnonzero(alive):
                if its[ids[b]] % record_every == 0:
                    frames[ids[b]].append(_frame(batch, b, int(its[ids[b]])))
        curves[running, its[running]] = loss[alive]
        for adam, grad, moving in ((batch.adam_t, g_t, alive & in_t), (batch.adam_s, g_s, alive & ~in_t)):
            if moving.all():
                adam.step(grad)
            elif moving.any():
                adam.step(grad, torch.as_tensor(moving, device=device)[p.part_shape])
        batch.s.clamp_(min=config.min_scale)
        its[running] += 1
        batch.since_search += 1
        if bar is not None and int(its.max()) > bar.n:
            bar.update(int(its.max()) - bar.n)
        for b in np.flatnonzero(alive):
            if _finished(ids[b], its, curves, config, total):
                results[int(ids[b])] = _final(batch, b)
        keep = [b for b, i in enumerate(ids) if i not in results]
        if len(keep) < len(ids) and (not keep or len(keep) <= (1 - REPACK_SHARE) * len(ids)):
            if not keep:
                break
            batch = batch.keep(keep, dtype, device)
    out = []
    for i, g in enumerate(graphs):
        (tr, sc), best = results[i]
        obj = _exact_objective(g, tr, sc, dtype, device)
        if config.keep_best:  # the lowest-loss pose seen, unless the pose after the last step is lower
            best_obj = _exact_objective(g, *best, dtype, device)
            prior = lambda x: config.scale_prior_weight * float(((1 - x) ** 4).sum())  # noqa: E731
            if best_obj + prior(best[1]) < obj + prior(sc):
                (tr, sc), obj = best, best_obj
        if record_every:
            frames[i].append((int(its[i]), tr, sc))
        out.append(Run(tr, sc, obj, int(sum(len(x) for x in g.slot_points)), curves[i, : its[i]], frames[i]))
    return out


def _search_due(batch, config) -> np.ndarray:
    """(B,) which shapes search nearest neighbours again: every ``rematch_every`` steps, or sooner once
    their parts have moved (each shape by its own parts, as if it ran alone)."""
    since = batch.since_search
    if config.rematch_every <= 1:
        return np.ones(len(since), bool)
    due = since >= config.rematch_every
    maybe = ~due & (since >= config.rematch_gap)
    if maybe.any():
        due |= maybe & (batch.moved() > config.rematch_shift)
    return due


def _finished(i, its, curves, config, total) -> bool:
    """A shape is done at the end of the schedule, or (early stopping) when a phase stops improving."""
    it = int(its[i])
    if it >= total:
        return True
    tol, every = config.early_stop_tol, config.alternate_every
    if tol is None or it % every or it < 2 * every:
        return False
    earlier = curves[i, : it - every]
    earlier = earlier[~np.isnan(earlier)]  # iterations skipped by an early jump hold NaN
    if not len(earlier):
        return False
    old, new = earlier[-1], curves[i, it - 1]
    if old - new >= tol * max(old, 1e-12):
        return False
    if it < config.translation_iterations:
        its[i] = config.translation_iterations  # translation has converged: go on to the turns ...
        return its[i] >= total  # ... unless there are none (alternating_iterations = 0)
    return True


def _frame(batch, b, iteration):
    off = batch.problem.part_offset
    sl = slice(int(off[b]), int(off[b + 1]))
    return iteration, batch.t[sl].detach().cpu().numpy().copy(), batch.s[sl].detach().cpu().numpy().copy()


def _final(batch, b):
    """Shape b's last pose and its lowest-loss pose so far, each (translations, scales)."""
    off = batch.problem.part_offset
    sl = slice(int(off[b]), int(off[b + 1]))
    grab = lambda x: x[sl].detach().cpu().numpy().astype(np.float64).copy()  # noqa: E731
    return (grab(batch.t), grab(batch.s)), (grab(batch.best_t), grab(batch.best_s))


def _exact_objective(graph, t, s, dtype, device) -> float:
    p = pack([graph], dtype, device)
    tt = torch.as_tensor(t, dtype=dtype, device=device)
    ss = torch.as_tensor(s, dtype=dtype, device=device)
    return float(objective(p, tt, ss)[0])
