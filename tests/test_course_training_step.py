"""The training step (notebook 03): the student's step(module, opt, compute_loss), replayed beside spsm's loop.

Right answers written in other ways pass; each slip fails with a sentence naming what its gradient did (the norm
after backward and at the optimiser's step), so that different slips read differently."""

import pytest
import torch

from spsm.course import check, exercises
from spsm.course.checks import answers


def by_hand_clip(module, opt, compute_loss):  # the clipping written out, the loss returned through float()
    opt.zero_grad(set_to_none=True)
    loss = compute_loss()
    loss.backward()
    grads = [p.grad for p in module.parameters() if p.grad is not None]
    norm = torch.linalg.vector_norm(torch.stack([torch.linalg.vector_norm(g) for g in grads]))
    for g in grads:
        g.mul_(torch.clamp(5.0 / (norm + 1e-6), max=1.0))
    opt.step()
    return float(loss.detach())


def zero_first(module, opt, compute_loss):  # zero_grad before the loss, module.zero_grad instead of opt's
    module.zero_grad()
    loss = compute_loss()
    loss.backward()
    torch.nn.utils.clip_grad_norm_(list(module.parameters()), 5.0, foreach=False)
    opt.step()
    return loss.detach().item()


def _step(clip=None, zero=True, zero_between=False, clip_after=False, twice=False, tensor=False, step=True):
    def train_step(module, opt, compute_loss):
        loss = compute_loss()
        if zero:
            opt.zero_grad()
        loss.backward()
        if zero_between:
            opt.zero_grad()
        if clip is not None and not clip_after:
            clip(module.parameters())
        if step:
            opt.step()
        if clip is not None and clip_after:
            clip(module.parameters())
        if twice:
            compute_loss()
        return loss if tensor else loss.item()

    return train_step


norm5 = lambda ps: torch.nn.utils.clip_grad_norm_(ps, 5.0)  # noqa: E731
SLIPS = {
    "no clipping": (_step(), "reaches opt.step() unclipped"),
    "clipped after the step": (_step(norm5, clip_after=True), "clipped after opt.step()"),
    "clipped by value": (_step(lambda ps: torch.nn.utils.clip_grad_value_(ps, 5.0)), "scaled down to 5.0 as a whole"),
    "clipped to norm 1": (_step(lambda ps: torch.nn.utils.clip_grad_norm_(ps, 1.0)), "your gradient's norm is 1,"),
    "no zero_grad": (_step(norm5, zero=False), "after backward in step 2 the gradient's norm"),
    "zeroed between backward and step": (_step(norm5, zero=False, zero_between=True), "the gradient was zero"),
    "the loss computed twice": (_step(norm5, twice=True), "compute_loss() ran 2 times"),
    "a tensor returned": (_step(norm5, tensor=True), "return the loss as a Python float"),
    "no step": (_step(norm5, step=False), "opt.step() never ran"),
}


@pytest.mark.parametrize("right", [answers.train_step, by_hand_clip, zero_first])
def test_right_steps_pass(capsys, right):
    assert check("where-training-step", right) is True, capsys.readouterr().out


@pytest.mark.parametrize("slip", list(SLIPS), ids=list(SLIPS))
def test_each_slip_fails_with_its_own_sentence(capsys, slip):
    answer, says = SLIPS[slip]
    assert check("where-training-step", answer) is False
    out = capsys.readouterr().out
    assert out.startswith("where-training-step — ") and says in out, out


def test_the_slips_read_differently(capsys):
    sentences = set()
    for answer, _ in SLIPS.values():
        check("where-training-step", answer)
        sentences.add(capsys.readouterr().out.splitlines()[0].split(": ", 1)[-1])
    assert len(sentences) == len(SLIPS)


def test_wrong_forms_get_a_sentence(capsys):
    assert check("where-training-step", 3.0) is False
    assert "takes your function itself" in capsys.readouterr().out
    assert check("where-training-step", lambda m, o, c: "done") is False
    assert "return the loss as a Python float" in capsys.readouterr().out
    assert check("where-training-step", lambda m, o: 0.0) is False  # a missing argument: a sentence, no raise
    assert "raised TypeError" in capsys.readouterr().out


def test_the_step_is_listed():
    assert ("where-training-step", "03", "step") in {(e.id, e.notebook, e.scope) for e in exercises()}


def test_a_student_step_trains_as_spsm_does():
    """train_module with the answer key's step leaves the weights spsm's own step leaves (the same operations)."""
    from spsm.nn.config import ModelConfig
    from spsm.slots.cache import toy_graphs
    from spsm.train.config import TrainConfig
    from spsm.train.loop import train_module

    graphs = toy_graphs("chair", "train")[:40]
    tc = TrainConfig(epochs=1, steps_per_epoch=2, val_steps=4, batch_size=4, keep="last")
    ours, _ = train_module("how", graphs, graphs[:8], ModelConfig(), tc, progress=False)
    theirs, _ = train_module("how", graphs, graphs[:8], ModelConfig(), tc, progress=False, step=answers.train_step)
    for (name, a), (_, b) in zip(ours.named_parameters(), theirs.named_parameters()):
        assert torch.allclose(a, b, rtol=1e-5, atol=1e-7), name
