"""Test-time generation of slot graphs (Sec. 5 "Generating New Slot Graphs at Test Time", supp. C).

Read in this order: ``build`` (a generated slot graph grown from copied part cliques), ``bank``
(the retrieval bank: parts of training shapes with < 20 parts), ``scoring`` (the modules answering
queries with the bank encoded once), ``rules`` (supplement C's rejection rules), ``symmetry``
(re-ranking), ``outliers`` (one OCSVM per part count), ``trace``, ``loop`` (one attempt: where ->
what -> how until complete), ``driver`` (attempts in lockstep batches), ``sources`` (points and
meshes for assembly), ``model`` (``load_pretrained`` and ``generate``), ``output`` (files).
"""

from .loop import GenerationOptions
from .model import GeneratedShape, GenerationModel, GenerationReport, PretrainedMissing, load_pretrained
from .outliers import OutlierModel, graph_features
from .trace import Trace

__all__ = [
    "GenerationOptions",
    "GeneratedShape",
    "GenerationModel",
    "GenerationReport",
    "PretrainedMissing",
    "load_pretrained",
    "OutlierModel",
    "graph_features",
    "Trace",
]
