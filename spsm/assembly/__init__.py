"""Assembling shapes from slot graphs (Sec. 6): objective, schedule, starts, vectorised optimizer.

Read in this order: ``problem`` (flat tensors of a batch of graphs), ``matching`` (the min over q:
k-d trees or padded torch blocks, searched again when parts have moved),
``objective`` (the Sec. 6 sum and the per-contact reference loop), ``starts``, ``schedule``,
``adam``, ``optimize`` (one attempt for a batch), ``api`` (restarts, ``assemble``), ``result``.
``gauss_newton`` is the faster solver option for the same objective (``spsm.FAST_ASSEMBLY``).
``reference`` is the straightforward loop kept for tests and the benchmark; ``truth`` scores a
reassembly against the source pose; ``mixed`` builds mixed-source graphs for examples.
"""

from .api import assemble, assemble_many
from .result import AssembledShape

__all__ = ["AssembledShape", "assemble", "assemble_many"]
