"""spsm: a teaching implementation of the Shape Part Slot Machine (Wang et al., ECCV 2022)."""

from ._version import __version__
from .errors import DataFormatError, GraphError, MeshError, ShapeRejected, SpsmError, UnknownNameError
from .config import FAST_ASSEMBLY, AssemblyConfig, ExtractionConfig
from .data import CATEGORIES, SPLITS, Part, Shape, load_toy
from .slots import SlotGraph, extract_slot_graph
from .assembly import AssembledShape, assemble, assemble_many
from .generate import GeneratedShape, GenerationModel, PretrainedMissing, load_pretrained
