"""Gradient probes of the module exercises: what training would send back, compared tensor by tensor.

A module whose outputs agree with spsm's can still be unable to learn (a ``.detach()``, ``.item()`` or a numpy
round trip on the way from a parameter to the loss leaves every value unchanged).  A gradient probe computes the
gradient of one loss with respect to named tensors (inputs of a method, the encoders' outputs, every parameter)
and ``gradient_difference`` names the first tensor whose gradient differs from spsm's, in words a student can act
on: "no gradient reaches f_continue.0.weight from ...".
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import torch

from .values import NoGradient

ENCODERS = ("encoder", "clique_encoder")  # the module's encoders whose outputs are watched
OUTPUT_WORDS = ("node features h_u", "graph features h_G", "readout over the highlighted slots")
DETACHED = "is a tensor detached (.detach(), .item(), numpy or torch.no_grad) on its way?"


@dataclass
class Gradients:
    """The gradient of ``loss`` (words naming it) with respect to each tensor named in ``names``; None where
    the loss does not depend on it."""

    loss: str
    names: list[str]
    grads: list[torch.Tensor | None]


def projection(outputs, seed: int) -> torch.Tensor:
    """A fixed random linear function of a method's outputs (a tensor or a tuple of them): its gradient with
    respect to anything upstream is what any loss built on those outputs sends back, up to that loss's weights."""
    outputs = outputs if isinstance(outputs, (tuple, list)) else (outputs,)
    g = torch.Generator().manual_seed(seed)
    total = 0.0
    for out in outputs:
        if out is None:
            continue
        weights = torch.randn(out.shape, generator=g, dtype=torch.float64).to(out.dtype)
        total = total + (out * weights).sum()
    return total


def _gradients(loss, named: Sequence[tuple[str, torch.Tensor]], words: str) -> Gradients:
    if not isinstance(loss, torch.Tensor) or loss.grad_fn is None:
        raise NoGradient(words)
    wanted = [(n, t) for n, t in named if isinstance(t, torch.Tensor) and t.requires_grad]
    grads = torch.autograd.grad(loss, [t for _, t in wanted], allow_unused=True) if wanted else []
    return Gradients(words, [n for n, _ in wanted], list(grads))


def _parameters(module, encoders: bool):
    """The module's parameters as (words, tensor): its own first (the heads), the encoders' when asked."""
    inside = lambda name: name.split(".")[0] in ENCODERS  # noqa: E731
    return [(f"the parameter {n}", p) for n, p in module.named_parameters() if inside(n) == encoders]


def method_gradients(words: str, method: Callable, inputs: Sequence[tuple[str, torch.Tensor]], module, seed: int):
    """The gradient of a fixed linear function of ``method(*inputs)`` with respect to each input (as a fresh leaf)
    and each of ``module``'s parameters: one method judged on what it sends back, apart from the rest."""
    leaves = [(n, t.detach().clone().requires_grad_(t.is_floating_point())) for n, t in inputs]
    out = method(*[t for _, t in leaves])
    named = leaves + _parameters(module, False) + _parameters(module, True)
    return _gradients(projection(out, seed), named, words)


def loss_gradients(words: str, module, compute_loss: Callable[[], torch.Tensor]) -> Gradients:
    """The gradient of ``compute_loss()`` with respect to the module's own parameters (its heads), then each output
    of its encoders (caught by a forward hook, call by call), then the encoders' parameters."""
    caught: list[tuple[str, torch.Tensor]] = []
    calls = dict.fromkeys(ENCODERS, 0)
    handles = []
    for name in ENCODERS:
        encoder = getattr(module, name, None)
        if isinstance(encoder, torch.nn.Module):

            def keep(_mod, _inputs, outputs, name=name):
                calls[name] += 1
                for j, out in enumerate(outputs if isinstance(outputs, tuple) else (outputs,)):
                    if isinstance(out, torch.Tensor):
                        caught.append((f"{name}'s {OUTPUT_WORDS[min(j, 2)]} (its call {calls[name]})", out))

            handles.append(encoder.register_forward_hook(keep))
    try:
        loss = compute_loss()
    finally:
        for handle in handles:
            handle.remove()
    named = _parameters(module, False) + caught + _parameters(module, True)
    return _gradients(loss, named, words)


def _largest(g) -> float:
    return 0.0 if g is None or not g.numel() else float(g.detach().abs().max())


def gradient_difference(got: Gradients, want: Gradients, rtol: float = 1e-4) -> str | None:
    """None when every gradient agrees with spsm's, else a sentence naming the first tensor that differs.

    Each tensor's gradient agrees within ``rtol`` of its own largest value, plus ``rtol`` / 100 of the largest of
    all (a gradient that is zero in exact arithmetic, as a softmax's for a shift of every logit, is rounding)."""
    if got.names != want.names:
        missing = [n for n in want.names if n not in got.names]
        return f"{missing[0] if missing else got.names[0]} does not take part in {want.loss} as in spsm's: {DETACHED}"
    atol = rtol / 100 * max((_largest(g) for g in want.grads), default=0.0)
    for name, mine, theirs in zip(want.names, got.grads, want.grads):
        ref = theirs if theirs is not None else (mine if mine is not None else None)
        if ref is None:
            continue
        a = (mine if mine is not None else torch.zeros_like(ref)).detach().double()
        b = (theirs if theirs is not None else torch.zeros_like(ref)).detach().double()
        if a.shape != b.shape:
            shapes = f"{tuple(a.shape)}, spsm's {tuple(b.shape)}"
            return f"the gradient of {want.loss} with respect to {name} has shape {shapes}"
        if bool(torch.isnan(a).any()):
            return f"the gradient of {want.loss} with respect to {name} holds NaN"
        worst = float((a - b).abs().max()) if a.numel() else 0.0
        if worst <= rtol * _largest(b) + atol:
            continue
        if _largest(a) <= atol:
            return f"no gradient reaches {name} from {want.loss}: {DETACHED}"
        if _largest(b) <= atol:
            return f"{want.loss} sends a gradient to {name}, spsm's sends none there"
        return (
            f"the gradient of {want.loss} with respect to {name} differs (off by up to {worst:.3g}, spsm's reach "
            f"{_largest(b):.3g}): is one of its paths cut (a tensor detached on one way) or is a function with "
            "another derivative used?"
        )
    return None
