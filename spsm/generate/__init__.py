"""Test-time generation of slot graphs (Sec. 5 "Generating New Slot Graphs at Test Time", supp. C).

Read in this order: ``build`` (a generated slot graph grown from copied part cliques), ``bank``
(the retrieval bank: parts of training shapes with < 20 parts), ``scoring`` (the modules answering
queries with the bank encoded once), ``rules`` (supplement C's rejection rules), ``symmetry``
(re-ranking), ``outliers`` (one OCSVM per part count), ``trace``, ``loop`` (one attempt: where ->
what -> how until complete), ``driver`` (attempts in lockstep batches), ``sources`` (points and
meshes for assembly), ``model`` (``load_pretrained`` and ``generate``), ``output`` (files).
"""

from ..lazy import lazy_names

_LAZY = {  # public name -> the submodule that defines it, imported when first used (PEP 562), so that the
    # light submodules (``options``, ``rules``) load without torch
    "GenerationOptions": ".options",
    "GeneratedShape": ".model",
    "GenerationModel": ".model",
    "GenerationReport": ".model",
    "PretrainedMissing": ".model",
    "load_pretrained": ".model",
    "OutlierModel": ".outliers",
    "graph_features": ".outliers",
    "Trace": ".trace",
}


__getattr__ = lazy_names(__name__, _LAZY, globals())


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
