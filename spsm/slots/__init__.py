"""Slot graphs: adjacency, symmetry, pruning and the graph itself (Sec. 4 and supp. A)."""

from .dataset import extract_shapes, extract_split
from .extract import extract_slot_graph
from .graph import SlotGraph

__all__ = ["SlotGraph", "extract_shapes", "extract_slot_graph", "extract_split"]
