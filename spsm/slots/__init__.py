"""Slot graphs: adjacency, symmetry, pruning and the graph itself (Sec. 4 and supp. A)."""

from .extract import extract_slot_graph
from .graph import SlotGraph
from .dataset import extract_shapes, extract_split
