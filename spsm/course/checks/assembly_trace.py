"""The assembly loop's run as a trace: what a loop asked of the objective's functions and what its optimisers did.

While a loop runs, ``reference_matches``, ``reference_objective`` and ``scale_prior`` are wrapped (in the loop's
own globals and in ``spsm.assembly.objective``) and every optimiser's step is watched (a global step hook), so that
each call is kept with the translations t and scales s it saw.  ``first_divergence`` then walks the student's trace
beside spsm's iteration by iteration and names the first iteration and phase (matching, translation step, scale
step, clamp, prior) where they part.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass, field

import torch
from torch.optim.optimizer import register_optimizer_step_pre_hook

NAMES = ("reference_matches", "reference_objective", "scale_prior")


@dataclass
class Iteration:
    """One iteration as a loop ran it: the pose the objective saw, where its matches came from, the scale priors
    asked for, and each optimiser step (which of t and s it held, their gradients)."""

    t: torch.Tensor
    s: torch.Tensor
    searched_at: int | None  # the iteration whose pose the matches were searched at; None: the objective searched
    priors: list = field(default_factory=list)  # (s seen, weight)
    steps: list = field(default_factory=list)  # per step: {"t": grad or None, "s": grad or None, "both": bool}


class Trace:
    """Calls of the objective's functions and optimiser steps, grouped into iterations (one per objective call)."""

    def __init__(self):
        self.iterations: list[Iteration] = []
        self._matches: list[tuple[object, int]] = []  # (matches returned, iteration count when searched)
        self._pending_priors: list = []
        self._live: tuple = (None, None)  # the t and s tensors of the latest objective call

    def wrap(self, name: str, fn):
        def matches(graph, t, s, *args, **kwargs):
            out = fn(graph, t, s, *args, **kwargs)
            self._matches.append((out, len(self.iterations)))
            return out

        def objective(graph, t, s, matches=None, *args, **kwargs):
            searched = None
            if matches is not None:
                searched = next((k for m, k in reversed(self._matches) if m is matches), -1)
            it = Iteration(t.detach().clone(), s.detach().clone(), searched, list(self._pending_priors))
            self._pending_priors.clear()
            self.iterations.append(it)
            self._live = (t, s)
            return fn(graph, t, s, matches, *args, **kwargs)

        def prior(s, weight, *args, **kwargs):
            seen = (s.detach().clone(), float(weight))
            (self.iterations[-1].priors if self.iterations else self._pending_priors).append(seen)
            return fn(s, weight, *args, **kwargs)

        return {"reference_matches": matches, "reference_objective": objective, "scale_prior": prior}[name]

    def step_hook(self, optimizer, args, kwargs):
        if not self.iterations:
            return
        t, s = self._live
        held = [p for group in optimizer.param_groups for p in group["params"]]
        grads = {"t": None, "s": None}
        for p in held:
            for role, mine in (("t", t), ("s", s)):
                if p is mine and p.grad is not None:
                    grads[role] = p.grad.detach().clone()
        has = {role: any(p is mine for p in held) for role, mine in (("t", t), ("s", s))}
        self.iterations[-1].steps.append({**grads, "both": has["t"] and has["s"]})


@contextlib.contextmanager
def traced(namespaces, cells=()):
    """A ``Trace`` of whatever runs inside, the objective's functions wrapped in each of ``namespaces`` (dicts of
    globals) and ``cells`` (a closure's cells) that hold them, and in ``spsm.assembly.objective``."""
    from ...assembly import objective

    trace = Trace()
    originals = {name: getattr(objective, name) for name in NAMES}
    by_function = {id(fn): name for name, fn in originals.items()}
    spaces = [objective.__dict__, *namespaces]
    saved = [(space, name, space[name]) for space in spaces for name in NAMES if space.get(name) is originals[name]]
    held = [(cell, cell.cell_contents) for cell in cells if _holds(cell) and id(cell.cell_contents) in by_function]
    handle = register_optimizer_step_pre_hook(trace.step_hook)
    try:
        for space, name, fn in saved:
            space[name] = trace.wrap(name, fn)
        for cell, fn in held:
            cell.cell_contents = trace.wrap(by_function[id(fn)], fn)
        yield trace
    finally:
        handle.remove()
        for space, name, fn in saved:
            space[name] = fn
        for cell, fn in held:
            cell.cell_contents = fn


def _holds(cell) -> bool:
    try:
        cell.cell_contents  # noqa: B018  (an empty cell raises)
    except ValueError:
        return False
    return True


def _moved(before: torch.Tensor, after: torch.Tensor) -> bool:
    return not torch.equal(before, after)


def _close(a, b, rtol: float) -> bool:
    if a is None or b is None:
        return a is None and b is None
    return a.shape == b.shape and float((a - b).abs().max()) <= rtol * (1.0 + float(b.abs().max()))


def first_divergence(mine: Trace, spsm: Trace, config, rtol: float) -> str | None:
    """None when the student's loop ran spsm's iterations with spsm's poses, else what parts first: the
    iteration, its phase and what the loop did there, to end a sentence."""
    from ...assembly.schedule import phase

    ours, theirs = mine.iterations, spsm.iterations
    if not ours:  # a loop with an objective of its own: only its final pose can be compared
        return None
    for k, want in enumerate(theirs):
        if k >= len(ours):
            return f"your loop ran {len(ours)} iterations, spsm's {len(theirs)} (range(total_iterations(config)))"
        got = ours[k]
        if _close(got.t, want.t, rtol) and _close(got.s, want.s, rtol):
            continue
        if k == 0:
            return "the pose your loop starts from differs from t0 and unit scales"
        return _why_parted(ours, theirs, k - 1, phase(k - 1, config), config, rtol)
    if len(ours) > len(theirs):
        return f"your loop ran {len(ours)} iterations, spsm's {len(theirs)} (range(total_iterations(config)))"
    return None


def _why_parted(ours, theirs, k: int, kind: str, config, rtol: float) -> str:
    """Iteration ``k`` (a ``kind`` step) started at spsm's pose and ended elsewhere: say why."""
    got, want, after = ours[k], theirs[k], ours[k + 1]
    where = f"iteration {k} (a {kind} step)"
    stale = [j for j in range(k + 1) if ours[j].searched_at not in (None, j)]
    if stale:
        j = stale[0]
        at = ours[j].searched_at
        seen = "never searched" if at < 0 else f"searched at iteration {at}"
        return (
            f"matching: at iteration {j} your objective used matches {seen}, spsm's searches the nearest partner "
            f"points again at every iteration, so from {where} on your poses differ"
        )
    other = "s" if kind == "translation" else "t"
    name = {"t": "translations", "s": "scales"}
    if not got.steps:
        return f"{where}: your loop took no optimiser step"
    if any(step["both"] for step in got.steps) and _moved(getattr(got, other), getattr(after, other)):
        return (
            f"{where}: one optimiser holds both t and s, so its step moved the {name[other]} too; spsm's has two "
            "Adam, one for t and one for s, and steps only the phase's"
        )
    if _moved(getattr(got, other), getattr(after, other)):
        return (
            f"{where}: your loop stepped the {name[other]} too; spsm's steps only the optimiser of the phase that "
            "phase(it, config) names"
        )
    if bool((after.s < config.min_scale).any()):
        low = float(after.s.min())
        return f"clamp: after {where} a scale is {low:.4f}, below config.min_scale = {config.min_scale}: clamp s there"
    weights = [w for it in ours[: k + 1] for _, w in it.priors]
    if kind == "scale" and (not weights or any(w != config.scale_prior_weight for w in weights)):
        found = "no scale_prior" if not weights else f"scale_prior with weight {weights[0]}"
        return (
            f"prior: your loss has {found} where spsm's adds scale_prior(s, config.scale_prior_weight = "
            f"{config.scale_prior_weight}).sum(); at {where} the poses part"
        )
    role = "t" if kind == "translation" else "s"
    stepped = [step[role] for step in got.steps if step[role] is not None]
    wanted = [step[role] for step in want.steps if step[role] is not None]
    if stepped and wanted and not _close(stepped[-1], wanted[-1], rtol):
        return (
            f"{where}: the gradient of the {name[role]} your optimiser stepped with is not this iteration's loss's "
            "(old gradients add up when zero_grad is missing or comes after backward)"
        )
    return f"{where}: from spsm's pose your step leads to other {name[role]} (the optimiser or its learning rate?)"
