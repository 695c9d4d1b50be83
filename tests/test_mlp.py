"""The supp. D MLP: its direct forward gives nn.Sequential's numbers, in eval and in training."""

import torch
from torch import nn

from spsm.nn.mlp import MLP, mlp


def test_direct_forward_equals_the_sequential_call_bit_for_bit():
    torch.manual_seed(0)
    net = mlp(12, 5, hidden=16)
    plain = nn.Sequential(*net)  # the same layer objects, called one module at a time
    x = torch.randn(37, 12, requires_grad=True)
    assert torch.equal(net(x), plain(x))
    # a slice (the encoder's training path reads f[1:]) still runs every layer it holds
    h = torch.randn(37, 16)
    assert isinstance(net[1:], MLP) and torch.equal(net[1:](h), plain[1:](h))
    # gradients too
    net(x).sum().backward()
    mine = [p.grad.clone() for p in net.parameters()] + [x.grad.clone()]
    for p in net.parameters():
        p.grad = None
    x.grad = None
    plain(x).sum().backward()
    theirs = [p.grad for p in plain.parameters()] + [x.grad]
    assert all(torch.equal(a, b) for a, b in zip(mine, theirs))


def test_other_layers_are_called_as_modules():
    net = MLP(nn.Linear(3, 4), nn.Tanh(), nn.Linear(4, 2))
    x = torch.randn(5, 3)
    assert torch.allclose(net(x), net[2](torch.tanh(net[0](x))))
