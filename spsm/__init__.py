"""spsm: a teaching implementation of the Shape Part Slot Machine (Wang et al., ECCV 2022).

The names below are imported when first used (PEP 562), so ``import spsm`` stays quick: torch, trimesh, scipy
and pybullet load with the first function that needs them, not with the package.
"""

from __future__ import annotations

import importlib

from ._version import __version__
from .config import FAST_ASSEMBLY, AssemblyConfig, ExtractionConfig
from .errors import DataFormatError, GraphError, MeshError, ShapeRejected, SpsmError, UnknownNameError

_LAZY = {  # public name -> the module that defines it
    "AssembledShape": "spsm.assembly",
    "assemble": "spsm.assembly",
    "assemble_many": "spsm.assembly",
    "CATEGORIES": "spsm.data",
    "SPLITS": "spsm.data",
    "Part": "spsm.data",
    "Shape": "spsm.data",
    "load_toy": "spsm.data",
    "GeneratedShape": "spsm.generate",
    "GenerationOptions": "spsm.generate",
    "score_report": "spsm.evaluation.rows",
    "GenerationModel": "spsm.generate",
    "PretrainedMissing": "spsm.generate",
    "load_pretrained": "spsm.generate",
    "SlotGraph": "spsm.slots",
    "extract_slot_graph": "spsm.slots",
}


def __getattr__(name: str):
    """A public name or a sub-package (``spsm.assembly``), imported on first use."""
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
    elif not name.startswith("__"):
        try:
            value = importlib.import_module(f"spsm.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"spsm.{name}":
                raise
            raise AttributeError(f"module 'spsm' has no attribute {name!r}") from None
    else:
        raise AttributeError(f"module 'spsm' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_LAZY))


__all__ = [
    "AssembledShape",
    "AssemblyConfig",
    "CATEGORIES",
    "DataFormatError",
    "ExtractionConfig",
    "FAST_ASSEMBLY",
    "GeneratedShape",
    "GenerationModel",
    "GenerationOptions",
    "GraphError",
    "MeshError",
    "Part",
    "PretrainedMissing",
    "SPLITS",
    "Shape",
    "ShapeRejected",
    "SlotGraph",
    "SpsmError",
    "UnknownNameError",
    "assemble",
    "assemble_many",
    "extract_slot_graph",
    "load_pretrained",
    "load_toy",
    "score_report",
    "__version__",
]
