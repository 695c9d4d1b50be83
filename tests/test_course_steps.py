"""Step-scope exercises: the student's step replayed beside the package's loop from the same seed."""

import pytest
import torch

from spsm.course import check, exercises


def one_step(module, opt, batch, rng):  # written from the lesson: loss, zero, backward, clip, step
    loss = module.loss(batch, rng)
    opt.zero_grad()
    loss.backward()
    torch.nn.utils.clip_grad_norm_(module.parameters(), max_norm=5.0)
    opt.step()
    return loss.item()


def one_step_tensor_loss(module, opt, batch, rng):  # the same step, the loss returned as a 0-d tensor
    opt.zero_grad(set_to_none=True)
    loss = module.loss(batch, rng, "all")
    loss.backward()
    grads = [p.grad for p in module.parameters() if p.grad is not None]
    norm = torch.linalg.vector_norm(torch.stack([torch.linalg.vector_norm(g) for g in grads]))
    for g in grads:
        g.mul_(torch.clamp(5.0 / (norm + 1e-6), max=1.0))
    opt.step()
    return loss.detach()


def no_clipping(module, opt, batch, rng):
    loss = module.loss(batch, rng)
    opt.zero_grad()
    loss.backward()
    opt.step()
    return float(loss)


def no_zero_grad(module, opt, batch, rng):
    loss = module.loss(batch, rng)
    loss.backward()
    torch.nn.utils.clip_grad_norm_(module.parameters(), 5.0)
    opt.step()
    return float(loss)


def zero_after_backward(module, opt, batch, rng):
    loss = module.loss(batch, rng)
    loss.backward()
    opt.zero_grad()
    opt.step()
    return float(loss)


def one_prefix_loss(module, opt, batch, rng):  # the lesson's cheaper estimate, not the loss spsm train uses
    loss = module.loss(batch, rng, "one")
    opt.zero_grad()
    loss.backward()
    torch.nn.utils.clip_grad_norm_(module.parameters(), 5.0)
    opt.step()
    return float(loss)


@pytest.mark.parametrize("right", [one_step, one_step_tensor_loss])
def test_a_right_step_passes(capsys, right):
    assert check("where-training-step", right) is True, capsys.readouterr().out


@pytest.mark.parametrize("wrong", [no_clipping, no_zero_grad, zero_after_backward, one_prefix_loss])
def test_a_slip_fails_with_a_sentence(capsys, wrong):
    assert check("where-training-step", wrong) is False
    assert capsys.readouterr().out.startswith("where-training-step — ")


def test_wrong_forms_get_a_sentence(capsys):
    assert check("where-training-step", 3.0) is False
    assert "takes your function itself" in capsys.readouterr().out
    assert check("where-training-step", lambda m, o, b, r: "done") is False
    assert "return the loss as a float" in capsys.readouterr().out
    assert check("where-training-step", lambda m, o, b: 0.0) is False  # a missing argument: a sentence, no raise
    assert "raised TypeError" in capsys.readouterr().out


def test_the_step_is_listed():
    assert ("where-training-step", "03", "step") in {(e.id, e.notebook, e.scope) for e in exercises()}
