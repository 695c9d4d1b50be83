"""The where / what / how modules built from a ``ModelConfig``, one table for the three names."""

from __future__ import annotations

import torch

from .config import ModelConfig
from .how import HowModule
from .what import WhatModule
from .where import WhereModule

BUILDERS = {
    "where": lambda mc: WhereModule(mc.rounds, mc.node_dim, mc.graph_dim),
    "what": lambda mc: WhatModule(
        mc.rounds, mc.clique_rounds, mc.emb_dim, mc.components, mc.margin, mc.node_dim, mc.graph_dim
    ),
    "how": lambda mc: HowModule(mc.rounds, mc.clique_rounds, mc.node_dim, mc.graph_dim),
}
MODULES = tuple(BUILDERS)


def build_module(name: str, mc: ModelConfig) -> torch.nn.Module:
    """A freshly initialised module (the caller seeds torch first)."""
    if name not in BUILDERS:
        raise ValueError(f"unknown module {name!r}; choose one of {', '.join(MODULES)}.")
    return BUILDERS[name](mc)
