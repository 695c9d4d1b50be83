"""spsm: a teaching implementation of the Shape Part Slot Machine (Wang et al., ECCV 2022)."""

from ._version import __version__
from .assembly import AssembledShape, assemble, assemble_many
from .config import FAST_ASSEMBLY, AssemblyConfig, ExtractionConfig
from .data import CATEGORIES, SPLITS, Part, Shape, load_toy
from .errors import DataFormatError, GraphError, MeshError, ShapeRejected, SpsmError, UnknownNameError
from .generate import GeneratedShape, GenerationModel, PretrainedMissing, load_pretrained
from .slots import SlotGraph, extract_slot_graph

__all__ = [
    "AssembledShape",
    "AssemblyConfig",
    "CATEGORIES",
    "DataFormatError",
    "ExtractionConfig",
    "FAST_ASSEMBLY",
    "GeneratedShape",
    "GenerationModel",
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
    "__version__",
]
