"""Trained where / what / how modules saved and loaded as one checkpoint per category."""

from __future__ import annotations

from pathlib import Path

import torch

from ..device import resolve_device
from .build import MODULES, build_module
from .checkpoint import CheckpointError, check_made_for, load_checkpoint, restore, save_checkpoint
from .config import ModelConfig


def save_modules(
    path,
    modules: dict,
    model_config: ModelConfig,
    metrics: dict | None = None,
    recipe: dict | None = None,
    identity: dict | None = None,
) -> Path:
    """Write {name: module} with the model config (fp16 weights, ``torch.load(weights_only=True)``);
    ``recipe``: per module, how it was trained (``spsm.train.workflow.recipe_of``), stored beside the metrics;
    ``identity``: what the file is for (``spsm.train.saving.checkpoint_identity``: category, data, seed ...)."""
    extra = {"metrics": metrics or {}}
    if recipe:
        extra["recipe"] = recipe
    if identity:
        extra["identity"] = identity
    return save_checkpoint(
        path,
        {n: {k: v.cpu() for k, v in m.state_dict().items()} for n, m in modules.items()},
        {"model": model_config.to_dict()},
        extra=extra,
    )


def load_modules(path, device=None, category: str | None = None) -> tuple[dict, ModelConfig, dict]:
    """({name: module in eval mode}, model config, stored metrics) from a checkpoint.

    ``device``: where the modules go (``spsm.device.resolve_device``; None = the CPU).  ``category``: the
    category the modules are for; a checkpoint that records another is refused (``check_made_for``)."""
    dev = torch.device("cpu") if device is None else resolve_device(device)
    payload = load_checkpoint(path, map_location=dev)
    if category is not None:
        check_made_for(payload, category, path)
    try:
        mc = ModelConfig.from_dict(payload["config"]["model"])
    except (KeyError, TypeError):
        raise CheckpointError(f"checkpoint {path} has no model configuration.") from None
    modules = {}
    for name, state in payload["states"].items():
        if name not in MODULES:
            raise CheckpointError(f"checkpoint {path} holds an unknown module {name!r}.")
        module = build_module(name, mc)
        restore(module, state, path, name)
        modules[name] = module.to(dev).eval()
    return modules, mc, payload.get("extra", {}).get("metrics", {})
