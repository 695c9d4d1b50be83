"""The one MLP shape of supp. D: two hidden layers with leaky ReLU."""

from __future__ import annotations

from torch import nn


def mlp(in_dim: int, out_dim: int, hidden: int | None = None) -> nn.Sequential:
    """Linear -> LeakyReLU -> Linear -> LeakyReLU -> Linear ("all MLPs have 2 hidden layers", supp. D)."""
    hidden = hidden or max(out_dim, min(in_dim, 128))  # hidden width: not given in the paper
    net = nn.Sequential(
        nn.Linear(in_dim, hidden),
        nn.LeakyReLU(0.2),
        nn.Linear(hidden, hidden),
        nn.LeakyReLU(0.2),
        nn.Linear(hidden, out_dim),
    )
    # He initialisation for leaky ReLU keeps the signal's scale through the encoder's many stacked
    # MLPs; PyTorch's default shrinks it by about 3x a layer, and 10 rounds then make every graph
    # look alike (measured: clique embeddings differed by 1e-4 of their size).
    # The output layer keeps PyTorch's smaller default, so heads (MDN, logits) start near zero.
    for layer in (net[0], net[2]):
        nn.init.kaiming_normal_(layer.weight, a=0.2, nonlinearity="leaky_relu")
        nn.init.zeros_(layer.bias)
    return net
