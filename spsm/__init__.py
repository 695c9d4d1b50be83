"""spsm: a teaching implementation of the Shape Part Slot Machine (Wang et al., ECCV 2022)."""

__version__ = "0.1.0"

from .errors import DataFormatError, MeshError, ShapeRejected, SpsmError, UnknownNameError  # noqa: E402
from .data import CATEGORIES, SPLITS, Part, Shape, load_toy  # noqa: E402
from .config import ExtractionConfig  # noqa: E402
from .slots import SlotGraph, extract_slot_graph  # noqa: E402
from .config import FAST_ASSEMBLY, AssemblyConfig  # noqa: E402
from .errors import GraphError  # noqa: E402
from .assembly import AssembledShape, assemble, assemble_many  # noqa: E402
from .generate import GeneratedShape, GenerationModel, PretrainedMissing, load_pretrained  # noqa: E402
