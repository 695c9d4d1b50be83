"""The where / what / how modules built from a ``ModelConfig``, one table for the three names."""

from __future__ import annotations

import torch

from .config import ModelConfig
from .how import HowModule
from .what import WhatModule
from .where import WhereModule

BUILDERS = {
    "where": lambda mc, cls=WhereModule: cls(mc.rounds, mc.node_dim, mc.graph_dim),
    "what": lambda mc, cls=WhatModule: cls(
        mc.rounds, mc.clique_rounds, mc.emb_dim, mc.components, mc.margin, mc.node_dim, mc.graph_dim
    ),
    "how": lambda mc, cls=HowModule: cls(mc.rounds, mc.clique_rounds, mc.node_dim, mc.graph_dim),
}
MODULES = tuple(BUILDERS)
CLASSES = {"where": WhereModule, "what": WhatModule, "how": HowModule}


def build_module(name: str, mc: ModelConfig, cls: type | None = None) -> torch.nn.Module:
    """A freshly initialised module (the caller seeds torch first).

    ``cls``: another class with the same constructor, e.g. a student's subclass (``spsm.course``); built
    with the same arguments in the same order, it starts from the same weights for the same seed."""
    if name not in BUILDERS:
        raise ValueError(f"unknown module {name!r}; choose one of {', '.join(MODULES)}.")
    return BUILDERS[name](mc) if cls is None else BUILDERS[name](mc, cls)
