"""Trained where / what / how modules saved and loaded as one checkpoint per category."""

from __future__ import annotations

from pathlib import Path

from .build import MODULES, build_module
from .checkpoint import CheckpointError, load_checkpoint, restore, save_checkpoint
from .config import ModelConfig


def save_modules(path, modules: dict, model_config: ModelConfig, metrics: dict | None = None) -> Path:
    """Write {name: module} with the model config (fp16 weights, ``torch.load(weights_only=True)``)."""
    return save_checkpoint(
        path,
        {n: m.state_dict() for n, m in modules.items()},
        {"model": model_config.to_dict()},
        extra={"metrics": metrics or {}},
    )


def load_modules(path) -> tuple[dict, ModelConfig, dict]:
    """({name: module in eval mode}, model config, stored metrics) from a checkpoint."""
    payload = load_checkpoint(path)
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
        modules[name] = module.eval()
    return modules, mc, payload.get("extra", {}).get("metrics", {})
