"""The one MLP shape of supp. D: two hidden layers with leaky ReLU."""

from __future__ import annotations

from torch import nn


def mlp(in_dim: int, out_dim: int, hidden: int | None = None) -> nn.Sequential:
    """Linear -> LeakyReLU -> Linear -> LeakyReLU -> Linear ("all MLPs have 2 hidden layers", supp. D)."""
    hidden = hidden or max(out_dim, min(in_dim, 128))   # hidden width: not given in the paper
    return nn.Sequential(nn.Linear(in_dim, hidden), nn.LeakyReLU(0.2),
                         nn.Linear(hidden, hidden), nn.LeakyReLU(0.2),
                         nn.Linear(hidden, out_dim))
