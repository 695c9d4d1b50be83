"""Where the networks run: ``--device cpu|cuda|auto`` and ``device=`` of the Python API.

``auto`` is a GPU when torch sees one, else the CPU.  Every module's inputs follow the module's weights,
so choosing the device of the weights is all a caller does; checkpoints load onto any device.
"""

from __future__ import annotations

import torch

from .errors import SpsmError

DEVICES = ("auto", "cpu", "cuda")


def resolve_device(device=None) -> torch.device:
    """A ``torch.device`` for ``device``: None or ``"auto"`` (a GPU if there is one), ``"cpu"``, ``"cuda"``,
    ``"cuda:1"`` or a ``torch.device``; a GPU that is not there raises one sentence."""
    if isinstance(device, torch.device):
        name = str(device)
    else:
        name = "auto" if device is None else str(device)
    if name == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    if name == "cpu":
        return torch.device("cpu")
    if name.startswith("cuda"):
        if not torch.cuda.is_available():
            raise SpsmError(f"device {name!r} asked for, but torch sees no CUDA GPU here; use --device cpu or auto.")
        return torch.device(name)
    raise SpsmError(f"unknown device {name!r}; choose one of {', '.join(DEVICES)} (or cuda:N).")


def module_device(module: torch.nn.Module) -> torch.device:
    """The device of a module's weights (the CPU for a module without any)."""
    for p in module.parameters():
        return p.device
    return torch.device("cpu")
