"""Step exercise of notebook 03: one optimisation step, replayed on the where module beside spsm's loop.

The check builds the same start twice from one seed (a module and its optimiser), runs the student's step on
one and the package's ``train_step`` on the other for a few steps, and compares the losses and the weights
each step leaves.  Where they differ it says why from the gradient's norm after backward and at the
optimiser's step, both sides watched the same way (autograd's accumulate hooks, the optimiser's pre-step hook).
The same student step trains all three modules in notebook 09 (``train_live(..., step=train_step)``).
"""

from __future__ import annotations

import numpy as np
import torch

from .kinds import StepExercise
from .values import kind_of, tensor_difference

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


def _grad_norm(module) -> float:
    """The total norm of the module's gradient as it stands (0 where no gradient is kept)."""
    grads = [p.grad.detach().double().reshape(-1) for p in module.parameters() if p.grad is not None]
    return float(torch.cat(grads).norm()) if grads else 0.0


class _Watch:
    """What the student's step does to the gradient: its norm after each backward and at each ``opt.step()``, and
    how often the loss was computed."""

    def __init__(self, module, opt):
        self.module, self.after_backward, self.at_step, self.losses = module, [], [], 0
        params = [p for p in module.parameters() if p.requires_grad]
        self._handles = [p.register_post_accumulate_grad_hook(self._accumulated) for p in params]
        self._handles.append(opt.register_step_pre_hook(lambda o, a, k: self.at_step.append(_grad_norm(module))))
        self._queued = False

    def _accumulated(self, param):
        if not self._queued:  # once per backward pass: read the whole gradient when the pass is over
            self._queued = True
            torch.autograd.Variable._execution_engine.queue_callback(self._after_backward)

    def _after_backward(self):
        self._queued = False
        self.after_backward.append(_grad_norm(self.module))

    def close(self):
        for h in self._handles:
            h.remove()


def _diagnosis(watch: _Watch, before: float, after: float, clip: float, k: int) -> str:
    """Why the weights after step ``k`` differ, from the gradient norms the student's step left."""
    if watch.losses != 1:
        return (
            f"compute_loss() ran {watch.losses} times in step {k}: each call computes the batch's loss anew "
            "(and draws its random orders), once per step is what spsm's loop does"
        )
    if not watch.at_step:
        return f"opt.step() never ran in step {k}, so the weights did not move"
    if len(watch.at_step) > 1:
        return f"opt.step() ran {len(watch.at_step)} times in step {k}"
    if not watch.after_backward:
        return f"no gradient reached the weights in step {k} (backward never ran)"
    back, stepped = watch.after_backward[-1], watch.at_step[-1]
    near = lambda a, b: abs(a - b) <= 1e-6 * (1 + abs(b))  # noqa: E731
    if not near(back, before):
        return (
            f"after backward in step {k} the gradient's norm is {back:.6g}, spsm's {before:.6g} (the gradient of "
            "this step's loss alone)"
        )
    if stepped == 0.0:
        return f"the gradient was zero when opt.step() ran in step {k} (spsm's norm there: {after:.6g})"
    left = _grad_norm(watch.module)
    if near(stepped, before) and not near(before, after):
        if near(left, after):
            return (
                f"your gradient is clipped after opt.step() in step {k}: at the step its norm was {stepped:.6g}, "
                f"spsm's {after:.6g} (clipped to {clip} before the step)"
            )
        return f"your gradient reaches opt.step() unclipped in step {k}: norm {stepped:.6g}, spsm's {after:.6g}"
    if not near(stepped, after):
        return (
            f"at opt.step() in step {k} your gradient's norm is {stepped:.6g}, spsm's {after:.6g} (its norm "
            f"{before:.6g} scaled down to {clip} as a whole)"
        )
    return f"the gradient at opt.step() matches spsm's in step {k}, but the step moves the weights otherwise"


def _replay_training_step(answer, seed: int, say) -> bool:
    from ...train.config import TrainConfig
    from ...train.loop import OBJECTIVES, deterministic_algorithms, train_step

    ex_id = "where-training-step"
    tc = TrainConfig(seed=seed, lr=1e-3)
    with deterministic_algorithms():
        mine, mine_opt, samples = _where_training_start(seed)
        ref, ref_opt, _ = _where_training_start(seed)
        mine_rng, ref_rng = np.random.default_rng(seed), np.random.default_rng(seed)
        for k in range(TRAIN_STEPS):
            batch = [samples[k * tc.batch_size + b] for b in range(tc.batch_size)]
            probe = _Watch(ref, ref_opt)  # spsm's own step, watched the same way: its norms before / after clipping
            want = train_step("where", ref, ref_opt, samples, k, None, ref_rng, tc)
            before, after = probe.after_backward[-1], probe.at_step[-1]
            probe.close()
            watch = _Watch(mine, mine_opt)

            def compute_loss(watch=watch, batch=batch):
                watch.losses += 1
                return OBJECTIVES["where"].loss(mine, batch, None, mine_rng, tc)

            try:
                got = answer(mine, mine_opt, compute_loss)
            except Exception as exc:  # the student's code: report it, never raise
                watch.close()
                say(f"{ex_id} — your step raised {type(exc).__name__} at step {k + 1}: {exc}")
                return False
            watch.close()
            if isinstance(got, torch.Tensor) or not isinstance(got, (int, float)) or isinstance(got, bool):
                say(
                    f"{ex_id} — your step returned {kind_of(got)}: return the loss as a Python float, which keeps "
                    "no autograd graph alive between steps."
                )
                return False
            if watch.losses != 1:
                say(f"{ex_id} — {_diagnosis(watch, 0.0, 0.0, tc.grad_clip, k + 1)}.")
                return False
            if abs(got - want) > 1e-4 * (1 + abs(want)):
                say(f"{ex_id} — the loss your step returned at step {k + 1} is {got:.5f}, spsm's {want:.5f}.")
                return False
            for (name, a), (_, b) in zip(mine.named_parameters(), ref.named_parameters()):
                why = tensor_difference(a, b, rtol=WEIGHT_RTOL)
                if why is not None:
                    cause = _diagnosis(watch, before, after, tc.grad_clip, k + 1)
                    say(f"{ex_id} — after step {k + 1} the weights {name} differ ({why}): {cause}.")
                    return False
    say(f"{ex_id} — your step leaves the same weights as spsm's loop after {TRAIN_STEPS} steps.")
    return True


TRAINING_STEP = StepExercise(
    "where-training-step",
    "03",
    "train_step(module, opt, compute_loss) -> float: one optimisation step of any of the three modules (Adam, "
    "supp. D; the gradient's total norm clipped to 5 first, as spsm train does: not in the paper); compute_loss() "
    "returns this step's teacher-forcing loss (Sec. 5) as a scalar torch tensor; return the loss as a Python float",
    "zero the old gradient, backpropagate the loss, clip the gradient's total norm to 5.0 "
    "(torch.nn.utils.clip_grad_norm_) before the optimiser's step, return loss.item().",
    _replay_training_step,
)
