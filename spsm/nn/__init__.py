"""Neural networks of Sec. 4.3 and Sec. 5: the slot-graph encoder and the where / what / how modules."""

from .batch import GraphBatch, batch_graphs
from .encoder import SlotGraphEncoder

__all__ = ["GraphBatch", "SlotGraphEncoder", "batch_graphs"]
