"""Checkpoints are data, not code: state dicts + config + version, read with weights_only=True."""

from __future__ import annotations

from pathlib import Path

import torch

from .._version import __version__
from ..data.atomic import atomic_path
from ..errors import SpsmError


class CheckpointError(SpsmError):
    """A checkpoint is missing, corrupt, unsafe or made for another configuration."""


class PretrainedMissing(CheckpointError):
    """No trained checkpoint exists (yet) where spsm looked."""


def save_checkpoint(path, states: dict, config: dict, extra: dict | None = None, half: bool = True) -> Path:
    """Write {module name: state dict} with the config; floats stored as fp16 when ``half``."""

    def pack(sd):
        return {k: (v.half() if half and v.is_floating_point() else v).contiguous() for k, v in sd.items()}

    payload = {
        "spsm": __version__,
        "format": 1,
        "config": config,
        "extra": extra or {},
        "states": {name: pack(sd) for name, sd in states.items()},
    }
    with atomic_path(path, suffix=".pt") as tmp:
        torch.save(payload, tmp)
    return Path(path)


@torch.no_grad()
def round_to_stored(module: torch.nn.Module, half: bool = True) -> torch.nn.Module:
    """Round the weights as ``save_checkpoint`` stores them, so metrics describe the shipped file."""
    if half:
        for t in list(module.parameters()) + list(module.buffers()):
            if t.is_floating_point():
                t.copy_(t.half().float())
    return module


def load_checkpoint(path, map_location="cpu") -> dict:
    """The checkpoint's payload, with one clear sentence for every way it can be unusable.

    ``map_location``: where its tensors go (``torch.load``'s; the CPU by default), so a file written on
    a GPU loads on a machine without one."""
    path = Path(path)
    if not path.exists():
        raise CheckpointError(f"checkpoint {path} does not exist.")
    try:
        payload = torch.load(path, map_location=map_location, weights_only=True)
    except Exception as exc:  # unpickling errors, truncated zips, unsafe globals
        kind = (
            "holds code or objects that are not plain tensors"
            if "weights_only" in str(exc) or "global" in str(exc)
            else "is corrupt or not a torch file"
        )
        raise CheckpointError(f"checkpoint {path} {kind}; refusing to load it.") from None
    if not isinstance(payload, dict) or payload.get("format") != 1 or "states" not in payload:
        raise CheckpointError(f"checkpoint {path} is not an spsm checkpoint.")
    return payload


def check_made_for(payload: dict, category: str, path) -> None:
    """Refuse, in one sentence naming both, a checkpoint whose recorded category is not ``category``
    (a file that records none, written before checkpoints did, is taken at its word)."""
    made = (payload.get("extra", {}).get("identity") or {}).get("category")
    if made is not None and made != category:
        raise CheckpointError(
            f"checkpoint {path} was trained for {made!r}, not {category!r}; give a {category} checkpoint "
            f"(or --category {made})."
        )


def restore(module: torch.nn.Module, state: dict, path, name: str) -> None:
    """Load a state dict (stored in fp16 or fp32) into ``module``, naming the mismatch if any."""
    try:
        module.load_state_dict({k: v.float() if v.is_floating_point() else v for k, v in state.items()})
    except RuntimeError:
        raise CheckpointError(f"checkpoint {path}: the {name} weights do not fit this model's configuration.") from None
