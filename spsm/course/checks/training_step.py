"""Step exercise of notebook 03: one teacher-forcing step of the where module, replayed beside spsm's loop.

The check builds the same start twice from one seed (a module and its optimiser), runs the student's step on
one and the package's ``train_step`` on the other for a few steps, and compares the losses and the weights
each step leaves, naming the first that differs.
"""

from __future__ import annotations

import numpy as np
import torch

from .kinds import StepExercise
from .values import tensor_difference

# ------------------------------------------------------------------------------ 03: one teacher-forcing step
TRAIN_STEPS = 3  # optimisation steps replayed: enough for a missing zero_grad or clipping to show
WEIGHT_RTOL = 1e-6  # the same operations give the same weights to float precision; Adam's normalised steps
# make a missing clip a small change (its first step moves every weight by about the rate either way)


def _where_training_start(seed: int):
    from ...nn.build import build_module
    from ...nn.config import ModelConfig
    from ...slots.cache import toy_graphs
    from ...train.loop import adam
    from ...train.samples import TeacherForcingSamples

    torch.manual_seed(seed)
    module = build_module("where", ModelConfig()).train()
    samples = TeacherForcingSamples(toy_graphs("chair", "train"), seed=seed, length=10**6)
    return module, adam(module, 1e-3), samples


def _replay_training_step(answer, seed: int, say) -> bool:
    from ...train.config import TrainConfig
    from ...train.loop import deterministic_algorithms, train_step

    tc = TrainConfig(seed=seed, lr=1e-3)
    with deterministic_algorithms():
        mine, mine_opt, samples = _where_training_start(seed)
        ref, ref_opt, _ = _where_training_start(seed)
        mine_rng, ref_rng = np.random.default_rng(seed), np.random.default_rng(seed)
        for k in range(TRAIN_STEPS):
            batch = [samples[k * tc.batch_size + b] for b in range(tc.batch_size)]
            want = train_step("where", ref, ref_opt, samples, k, None, ref_rng, tc)
            try:
                got = answer(mine, mine_opt, batch, mine_rng)
            except Exception as exc:  # the student's code: report it, never raise
                say(f"where-training-step — your step raised {type(exc).__name__} at step {k + 1}: {exc}")
                return False
            try:
                got = float(got)
            except (TypeError, ValueError):
                say(f"where-training-step — your step returned {type(got).__name__}: return the loss as a float.")
                return False
            if abs(got - want) > 1e-4 * (1 + abs(want)):
                say(f"where-training-step — the loss of step {k + 1} is {got:.5f}, spsm's {want:.5f}.")
                return False
            for (name, a), (_, b) in zip(mine.named_parameters(), ref.named_parameters()):
                why = tensor_difference(a, b, rtol=WEIGHT_RTOL)
                if why is not None:
                    say(f"where-training-step — after step {k + 1}, the weights {name} differ: {why}.")
                    return False
    say(f"where-training-step — your step leaves the same weights as spsm's loop after {TRAIN_STEPS} steps.")
    return True


TRAINING_STEP = StepExercise(
    "where-training-step",
    "03",
    "train_step(module, opt, batch, rng) -> the loss: one teacher-forcing step of the where module (Sec. 5)",
    "The loss is module.loss(batch, rng): every factor of each step, V_target in the rng's order, as spsm "
    "train uses it (not the lessons' one-prefix estimate); then opt.zero_grad(), loss.backward(), "
    "torch.nn.utils.clip_grad_norm_(module.parameters(), 5.0) (the package's clipping, before the step), "
    "opt.step(), and return loss.item(). Without zero_grad the last step's gradient is added in; zeroing "
    "between backward and step leaves nothing to step with.",
    _replay_training_step,
)
