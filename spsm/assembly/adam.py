"""Adam (Kingma & Ba; the same update as ``torch.optim.Adam``), one step count per part.

A hand-written Adam lets each part of a batch of shapes take a step only when its shape is in the
right phase of the schedule (translation or scale) and still running, without the momentum of a
frozen parameter group leaking into the other phase.
"""

from __future__ import annotations

import torch


class MaskedAdam:
    def __init__(self, param: torch.Tensor, lr: float, betas=(0.9, 0.999), eps: float = 1e-8):
        self.param, self.lr, self.betas, self.eps = param, lr, betas, eps
        self.m = torch.zeros_like(param)
        self.v = torch.zeros_like(param)
        self.steps = torch.zeros(len(param), dtype=param.dtype, device=param.device)

    def step(self, grad: torch.Tensor, rows: torch.Tensor | None = None) -> None:
        """Update the rows (parts) where ``rows`` is True (all rows if None); the others keep their
        values and moments."""
        if rows is not None and not bool(rows.any()):
            return
        b1, b2 = self.betas
        if rows is None or bool(rows.all()):  # every part moves (one shape, or all in one phase)
            self.steps += 1
            self.m.mul_(b1).add_(grad, alpha=1 - b1)
            self.v.mul_(b2).addcmul_(grad, grad, value=1 - b2)
            steps = self.steps[:, None]
            denom = (self.v / torch.rsub(torch.pow(b2, steps), 1)).sqrt_().add_(self.eps)
            self.param.addcdiv_(self.m / torch.rsub(torch.pow(b1, steps), 1), denom, value=-self.lr)
            return
        mask = rows[:, None]
        self.steps = self.steps + rows.to(self.steps.dtype)
        self.m = torch.where(mask, b1 * self.m + (1 - b1) * grad, self.m)
        self.v = torch.where(mask, b2 * self.v + (1 - b2) * grad * grad, self.v)
        steps = self.steps.clamp_min(1)[:, None]
        m_hat = self.m / (1 - b1**steps)
        v_hat = self.v / (1 - b2**steps)
        update = self.lr * m_hat / (v_hat.sqrt() + self.eps)
        self.param.copy_(torch.where(mask, self.param - update, self.param))

    def take(self, parts: torch.Tensor) -> MaskedAdam:
        """The optimizer state of a subset of parts (when finished shapes leave the batch)."""
        out = MaskedAdam(self.param[parts].clone(), self.lr, self.betas, self.eps)
        out.m, out.v, out.steps = self.m[parts].clone(), self.v[parts].clone(), self.steps[parts].clone()
        return out
