"""A module trained from scratch inside a lesson: its loss curve and its Sec. 7 metric before, after and shipped.

``train_live("where")`` runs the same training loop as ``spsm train`` (teacher forcing, Adam, batch 32;
``spsm.train.loop.train_module``) for 75 to 120 steps instead of thousands, sized so that each module's run
takes under a minute on one CPU core.  It scores the freshly initialised module (the weights training starts
from), the trained one and the shipped checkpoint on the same test steps, so a student sees what the steps
bought and how far the short run is from the full one.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import torch

from ..metrics.protocol import test_steps
from ..nn.build import MODULES, build_module
from ..nn.checkpoint_path import checkpoint_path
from ..nn.config import ModelConfig
from ..nn.modules_io import load_modules
from ..slots.cache import toy_graphs
from ..train.config import TrainConfig
from ..train.loop import METRIC, OBJECTIVES, bank_of, score_module, train_module

LIVE_STEPS = {"where": 75, "what": 81, "how": 120}
"""Optimisation steps of a lesson's run (not in the paper, which trains to convergence): each run, scoring
included, takes about 25 s on one CPU core."""


@dataclass(frozen=True)
class LiveClaim:
    """What a lesson's short run of one module must show, with room for any CPU (``LiveRun.claims``)."""

    loss_drop: float  # share of the test loss the run removes at least
    rise: float | None = None  # metric points it gains at least, or ...
    band: float | None = None  # ... metric points it stays within (a metric that need not move yet)


LIVE_CLAIMS = {"where": LiveClaim(0.4, band=10), "what": LiveClaim(0.3, rise=20), "how": LiveClaim(0.25, rise=15)}
"""The chair runs, the package's modules and the course's answer key, measured under three math-library code paths
(the native one, MKL's COMPATIBLE with ATen's scalar kernels, MKL's SSE4_2 with ATen's AVX2 kernels;
``experiments/live_run_spread.py``) gain 28-31 points of Avg Rank and 26-33 of Edge Acc, and remove 44-52 % of the
what loss, 37-43 % of the how loss and 44-48 % of the where loss; each threshold leaves several points of room
below that.  The where run's Attach Acc may move either way (the lesson says why): it gets a band, not a rise."""

METRIC_LABEL = {"attach_acc": "Attach Acc", "avg_rank": "Avg Rank", "edge_acc": "Edge Acc"}

LIVE_THREADS = 1
"""One thread, as the notebooks' other cells: the same floating-point order wherever the lesson runs, and no
slowdown beside another job (two OpenMP threads on a busy 2-core machine wait on each other at every
parallel region: a 40 s run took 300 s)."""

LIVE_WHERE_PREFIXES = "one"
"""Not in the paper: the lesson's where run scores one random prefix of V_target per step, weighted by
|V_target| + 1 (an unbiased estimate of the factorised loss at a third of the cost; ``WhereModule.loss``)."""

LIVE_EPOCHS = 3  # validation points on the curve; the last epoch's weights are kept (``TrainConfig.keep``)
LIVE_VAL_STEPS = 30  # validation steps per epoch: few, so scoring costs seconds, not the run


@dataclass
class LiveRun:
    """One short training run and the metric of three modules on the same test steps."""

    name: str  # "where", "what" or "how"
    category: str
    metric: str  # "attach_acc", "avg_rank" or "edge_acc"
    module: torch.nn.Module = field(repr=False)
    losses: list  # one per optimisation step
    val: list  # validation metric after each epoch
    before: float  # the freshly initialised module, the weights training starts from
    after: float  # the trained module (its last epoch)
    shipped: float  # the shipped checkpoint's module
    test_loss: tuple  # the training loss on the test steps: (before, after, shipped)
    seconds: float  # training time (scoring not counted)
    total_seconds: float = 0.0  # training and scoring, what the lesson's cell waits for

    def claims(self) -> list[tuple[str, bool]]:
        """What the run shows, as statements that hold on any CPU: (sentence, whether it holds).

        A few hundred steps from scratch are chaotic: another CPU, thread count or math-library code path
        changes the last bits of a sum, and a different step counts as right, so the exact figures of
        ``summary`` differ from machine to machine by a few points.  These statements leave room for that
        (``LIVE_CLAIMS``) and still say what the lesson teaches: the loss falls, the metric moves, the
        shipped module is better still.
        """
        before, after, shipped = self.test_loss
        claim, label = LIVE_CLAIMS[self.name], METRIC_LABEL[self.metric]
        if claim.band is not None:
            moved = (
                f"{label} stays within {claim.band} points of where it started",
                abs(self.after - self.before) <= claim.band,
            )
        else:
            moved = (f"{label} rose by more than {claim.rise} points", self.after - self.before > claim.rise)
        return [
            (f"the test loss fell by more than {claim.loss_drop:.0%}", after < (1 - claim.loss_drop) * before),
            moved,
            (f"the shipped module scores higher still on {label}", self.shipped > self.after),
            ("the shipped module's test loss is lower still", shipped < after),
        ]

    def report(self) -> str:
        """The claims, one per line: what a lesson's checked cell prints."""
        return "\n".join(f"{text}: {holds}" for text, holds in self.claims())

    def beside(self, other: LiveRun, names=("spsm's", "yours")) -> str:
        """Two runs of the same module, same seed and steps (e.g. the package's and a student's), side by side."""
        lines = [
            f"{self.name} module, {len(self.losses)} steps from the same seed",
            f"{'':12s}{names[0]:>8s} {names[1]:>8s}",
        ]
        lines.append(f"{self.metric:12s}{self.after:8.1f} {other.after:8.1f}")
        lines.append(f"{'test loss':12s}{self.test_loss[1]:8.2f} {other.test_loss[1]:8.2f}")
        return "\n".join(lines)

    def summary(self) -> str:
        rows = [(self.metric, (self.before, self.after, self.shipped), "6.1f"), ("test loss", self.test_loss, "6.2f")]
        lines = [f"{self.name} module, {len(self.losses)} steps from scratch", f"{'':12s}before   after  shipped"]
        lines += [f"{label:12s}" + "  ".join(format(v, fmt) for v in values) for label, values, fmt in rows]
        return "\n".join(lines)


def train_live(
    name: str,
    category: str = "chair",
    steps: int | None = None,
    lr: float = 1e-3,
    seed: int = 0,
    eval_steps=None,
    shipped: torch.nn.Module | None = None,
    progress: bool = True,
    module_class: type | None = None,
    step=None,
) -> LiveRun:
    """Train module ``name`` of ``category`` from scratch for ``steps`` steps (default ``LIVE_STEPS``).

    ``eval_steps``: the test steps that score the three modules (default: the protocol's 200 test steps,
    the ones the checkpoint's stored metrics use); ``shipped``: the shipped module if already loaded;
    ``module_class``: a student's module class to train instead of the package's (same seed, same start);
    ``step``: a student's training step ``step(module, opt, compute_loss) -> float`` (notebook 03) instead of spsm's.
    """
    if name not in MODULES:
        raise ValueError(f"unknown module {name!r}; choose one of {', '.join(MODULES)}.")
    steps = LIVE_STEPS[name] if steps is None else int(steps)
    if steps < LIVE_EPOCHS:
        raise ValueError(f"steps={steps} is too few: a run has {LIVE_EPOCHS} epochs of at least one step.")
    begin = time.perf_counter()
    mc = ModelConfig()
    train, val, test = (toy_graphs(category, s) for s in ("train", "val", "test"))
    eval_steps = test_steps(test) if eval_steps is None else eval_steps
    bank = bank_of(test) if name == "what" else None
    if shipped is None:
        shipped = load_modules(checkpoint_path(category))[0][name]

    torch.manual_seed(seed)  # train_module seeds the same way, so this is the module it starts from
    untrained = build_module(name, mc, module_class).eval()
    tc = TrainConfig(
        epochs=LIVE_EPOCHS,
        steps_per_epoch=max(1, steps // LIVE_EPOCHS),
        val_steps=LIVE_VAL_STEPS,
        lr=lr,
        seed=seed,
        where_prefixes=LIVE_WHERE_PREFIXES,
        keep="last",
    )
    threads = torch.get_num_threads()
    torch.set_num_threads(LIVE_THREADS)
    try:
        start = time.perf_counter()
        module, hist = train_module(name, train, val, mc, tc, progress=progress, module_class=module_class, step=step)
        seconds = time.perf_counter() - start
        trio = (untrained, module, shipped.eval())
        with torch.no_grad():
            before, after, ship = (score_module(name, m, eval_steps, bank) for m in trio)
            losses = tuple(test_loss(name, m, eval_steps, bank, replace(tc, where_prefixes="all")) for m in trio)
    finally:
        torch.set_num_threads(threads)
    total = time.perf_counter() - begin
    return LiveRun(
        name, category, METRIC[name], module, hist.losses, hist.val, before, after, ship, losses, seconds, total
    )


def test_loss(name: str, module, steps, bank, tc: TrainConfig = TrainConfig(), seed: int = 0) -> float:
    """The module's training loss on ``steps`` (batches of ``tc.batch_size``, seeded draws), no gradient.

    What training lowers, so it shows learning where the metric cannot yet: an untrained where module
    already scores the share of steps with one target slot on Attach Acc, by stopping at once.  The what
    module's triplet loss is averaged over every negative here, not only the semi-hard ones training uses
    (whose average stays near the margin whatever the module knows).
    """
    rng = np.random.default_rng(seed)
    total = 0.0
    with torch.no_grad():
        for i in range(0, len(steps), tc.batch_size):
            batch = steps[i : i + tc.batch_size]
            if name == "what":
                loss = module.loss(batch, bank, rng, tc.negatives, use="mean")
            else:
                loss = OBJECTIVES[name].loss(module, batch, bank, rng, tc)
            total += float(loss) * len(batch)
    return total / len(steps)


def shipped_curves(category: str, name: str) -> Path:
    """The PNG of the loss curves the shipped ``name`` module of ``category`` was trained with."""
    folder = checkpoint_path(category).parent
    own = folder / f"curves_{name}.png"
    return own if own.exists() else folder / "curves_all_modules_15_epochs.png"
