"""The one MLP shape of supp. D: two hidden layers with leaky ReLU."""

from __future__ import annotations

from torch import nn
from torch.nn import functional as F


class MLP(nn.Sequential):
    """An ``nn.Sequential`` of linear and leaky-ReLU layers that calls their functions directly.

    The numbers are those of ``nn.Sequential`` (the same functions on the same weights); skipping five
    module calls per MLP matters because an encoder pass runs about fifty MLPs on a few dozen slots,
    where the per-call overhead of ``nn.Module`` costs as much as the arithmetic.  Forward hooks of
    the inner layers do not fire.
    """

    def forward(self, x):
        for layer in self:
            if type(layer) is nn.Linear:
                x = F.linear(x, layer.weight, layer.bias)
            elif type(layer) is nn.LeakyReLU:
                x = F.leaky_relu(x, layer.negative_slope, layer.inplace)
            else:
                x = layer(x)
        return x


def mlp(in_dim: int, out_dim: int, hidden: int | None = None) -> MLP:
    """Linear -> LeakyReLU -> Linear -> LeakyReLU -> Linear ("All MLP we use have 2 hidden layers and uses
    leaky ReLU as the activation function", supp. D); the negative slope 0.2 is ours, not the paper's."""
    hidden = hidden or max(out_dim, min(in_dim, 128))  # hidden width: not given in the paper
    net = MLP(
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
