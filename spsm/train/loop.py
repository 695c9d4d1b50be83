"""Training of the where / what / how modules with teacher forcing (Sec. 5), Adam, batch 32 (supp. D).

Each module trains on its own stream of teacher-forcing steps, is scored on fixed validation steps
after every epoch with its Sec. 7 metric, and the best epoch's weights are kept.
"""

from __future__ import annotations

import contextlib
import copy
import math
import time
from dataclasses import dataclass, field

import numpy as np
import torch
from tqdm.auto import tqdm

from ..metrics.modules import attach_accuracy, average_rank, edge_accuracy
from ..metrics.protocol import split_seed
from ..nn.build import build_module
from ..nn.config import ModelConfig
from .config import TrainConfig
from .samples import TeacherForcingSamples, fixed_steps


@dataclass(frozen=True)
class Objective:
    """How one module trains and is scored: its Sec. 7 metric and its teacher-forcing loss."""

    metric: str  # the metric's key in checkpoints and command output
    score: object  # (module, steps, bank) -> the metric, 0-100
    loss: object  # (module, steps, bank, rng, tc) -> the loss tensor


OBJECTIVES = {
    "where": Objective(
        "attach_acc",
        lambda m, steps, bank: attach_accuracy(m, steps),
        lambda m, steps, bank, rng, tc: m.loss(steps, rng, tc.where_prefixes),
    ),
    "what": Objective(
        "avg_rank",
        lambda m, steps, bank: average_rank(m, steps, bank),
        lambda m, steps, bank, rng, tc: m.loss(
            steps, bank, rng, tc.negatives, tc.semi_hard, tc.what_in_batch, tc.what_same_label, tc.negatives_from
        ),
    ),
    "how": Objective(
        "edge_acc",
        lambda m, steps, bank: edge_accuracy(m, steps),
        lambda m, steps, bank, rng, tc: m.loss(steps, rng, tc.how_extra_slots),
    ),
}
METRIC = {name: o.metric for name, o in OBJECTIVES.items()}


def bank_of(graphs) -> list:
    """The retrieval bank: every part clique of every graph (Sec. 5)."""
    return [g.clique(i) for g in graphs for i in range(g.num_parts)]


def score_module(name: str, module, steps, bank=None) -> float:
    return OBJECTIVES[name].score(module, steps, bank)


def train_step(name: str, module, opt, samples, k: int, bank, rng, tc: TrainConfig, step=None) -> float:
    """Optimisation step ``k``: batch k of ``samples``, the module's loss, backward, clipping, Adam; the loss.

    ``step(module, opt, compute_loss) -> float``: another function for the part after the batch (e.g. a
    student's, notebook 03), given the module's loss on batch k as ``compute_loss()``."""
    steps = [samples[k * tc.batch_size + b] for b in range(tc.batch_size)]
    if step is not None:
        return step(module, opt, lambda: OBJECTIVES[name].loss(module, steps, bank, rng, tc))
    loss = OBJECTIVES[name].loss(module, steps, bank, rng, tc)
    opt.zero_grad()
    loss.backward()
    torch.nn.utils.clip_grad_norm_(module.parameters(), tc.grad_clip, foreach=True)
    opt.step()
    return float(loss.detach())


def adam(module, lr: float) -> torch.optim.Adam:
    """Adam over the module's ~300 weight tensors in one vectorised update (``foreach``): the same numbers
    as the per-tensor loop, which torch picks on the CPU, at a smaller share of a training step."""
    return torch.optim.Adam(module.parameters(), lr=lr, foreach=True)


@dataclass
class History:
    losses: list = field(default_factory=list)  # one per optimisation step
    val: list = field(default_factory=list)  # one per validated epoch (every epoch from TrainConfig.val_from)
    val_epochs: list = field(default_factory=list)
    best_epoch: int = -1
    seconds: float = 0.0
    # per epoch, at its validation: wall and process CPU seconds since the start, training only
    # (validation excluded), for time-to-accuracy curves
    val_seconds: list = field(default_factory=list)
    val_cpu_seconds: list = field(default_factory=list)


@contextlib.contextmanager
def deterministic_algorithms():
    """torch's deterministic kernels while inside (the previous setting restored after).

    With two or more threads the backward of an indexing gather (``h[u]``, an accumulating ``index_put_``)
    adds its contributions in whatever order the threads finish, and 120 steps of training turn those
    last-bit differences into runs 15 points of Edge Acc apart; the deterministic kernel sorts first.
    """
    before, warn_only = (
        torch.are_deterministic_algorithms_enabled(),
        torch.is_deterministic_algorithms_warn_only_enabled(),
    )
    torch.use_deterministic_algorithms(True, warn_only=True)  # warn, not fail, on a kernel without a deterministic form
    try:
        yield
    finally:
        torch.use_deterministic_algorithms(before, warn_only=warn_only)


@deterministic_algorithms()  # a fresh context per call: at a given thread count the run is reproducible
def train_module(
    name: str,
    train_graphs,
    val_graphs,
    mc: ModelConfig = ModelConfig(),
    tc: TrainConfig = TrainConfig(),
    progress: bool = True,
    device: str = "cpu",
    start_from: torch.nn.Module | None = None,
    on_validation=None,
    module_class: type | None = None,
    report=None,
    step=None,
):
    """(trained module with its best epoch's weights, History).

    ``report(line)``: called with one line per validated epoch (epoch, validation metric, best so far).

    ``module_class``: train this class instead of the package's (same constructor; ``build_module``), e.g.
    a student's module in a lesson; ``step``: a student's optimisation step (``train_step``).
    ``start_from``: a trained module whose weights the run continues from (a warm restart of the rate schedule);
    its own validation score is the one to beat, so a resumed module never comes back worse on validation.
    At a given number of threads the run is reproducible bit for bit (``deterministic_algorithms``).
    ``on_validation(epoch, module)``: called after each validation, e.g. to score another split for a
    time-to-accuracy curve; its time counts neither as training nor as validation.
    """
    torch.manual_seed(tc.seed)
    rng = np.random.default_rng(tc.seed)
    module = build_module(name, mc, module_class).to(device)
    if start_from is not None:
        module.load_state_dict(start_from.state_dict())
    opt = adam(module, tc.lr)
    total = tc.epochs * tc.steps_per_epoch
    # Cosine decay (ours): at a constant rate the validation metric swung by +-5 points between epochs.
    schedule = torch.optim.lr_scheduler.LambdaLR(
        opt, lambda k: tc.lr_floor + (1 - tc.lr_floor) * 0.5 * (1 + math.cos(math.pi * min(k, total) / total))
    )
    samples = TeacherForcingSamples(train_graphs, seed=tc.seed, length=10**9)
    val_steps = fixed_steps(val_graphs, tc.val_steps, split_seed(tc.seed, "val"))
    bank = bank_of(train_graphs) if name == "what" else None
    val_bank = bank_of(val_graphs) if name == "what" else None
    hist, best, best_state = History(), -1.0, None
    if start_from is not None:
        module.eval()
        best, best_state = score_module(name, module, val_steps, val_bank), copy.deepcopy(module.state_dict())
    start, cpu_start, paused, cpu_paused = time.perf_counter(), time.process_time(), 0.0, 0.0
    bar = tqdm(total=total, desc=f"train {name}", disable=not progress)
    k = 0
    for epoch in range(tc.epochs):
        module.train()
        for _ in range(tc.steps_per_epoch):
            hist.losses.append(float(train_step(name, module, opt, samples, k, bank, rng, tc, step)))
            k += 1
            schedule.step()
            bar.update(1)
            bar.set_postfix(loss=f"{hist.losses[-1]:.3f}")
        if epoch < min(tc.val_from, tc.epochs - 1):
            continue
        hist.val_seconds.append(time.perf_counter() - start - paused)
        hist.val_cpu_seconds.append(time.process_time() - cpu_start - cpu_paused)
        t0, c0 = time.perf_counter(), time.process_time()
        score = score_module(name, module, val_steps, val_bank)
        if on_validation is not None:
            on_validation(epoch, module)
        paused, cpu_paused = paused + time.perf_counter() - t0, cpu_paused + time.process_time() - c0
        hist.val.append(score)
        hist.val_epochs.append(epoch)
        if score > best:
            best, best_state, hist.best_epoch = score, copy.deepcopy(module.state_dict()), epoch
        if report is not None:
            report(
                f"{name} epoch {epoch + 1}/{tc.epochs}: validation {METRIC[name]} {score:.1f} "
                f"(best {best:.1f}, epoch {hist.best_epoch + 1}), training loss {hist.losses[-1]:.3f}"
            )
    bar.close()
    if tc.keep == "last":
        best_state, hist.best_epoch = copy.deepcopy(module.state_dict()), tc.epochs - 1
    module.load_state_dict(best_state)
    module.eval()
    hist.seconds = time.perf_counter() - start
    return module, hist
