"""Replaying a generation trace: the partial graph G' before every step (for pictures and teaching).

A ``Trace`` (``trace.py``) records, per where -> what -> how step, the bank entry attached
(``chosen``) and the contact edges added (``edges``: slot in G', slot of the new part, probability).
Slot ids are assigned in insertion order (``GraphBuilder.add_part``), so re-applying the steps to
the start clique rebuilds every partial graph exactly; nothing is re-scored.

    frames = replay(trace, model.bank)            # one Frame per step, then the end state
    frames[k].graph                               # G' before step k (a SlotGraph, point-free)
    frames = replay(trace, model.bank, geometry=shape.graph)   # parts carry the hydrated meshes

``geometry``: a hydrated graph of the same attempt (``GeneratedShape.graph``, or
``model.sources.hydrate(*replay_builder(trace, bank))``); every partial graph is a prefix of it, so
its meshes are copied onto the first parts.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np

from ..errors import SpsmError
from .build import GraphBuilder

if TYPE_CHECKING:
    from ..slots.graph import SlotGraph
    from .trace import StepTrace


@dataclass
class Frame:
    step: int | None  # index into trace.steps, None for the end state
    graph: SlotGraph  # G' before the step (after the last step for the end state)
    part_bank: list  # bank entry of each part of ``graph``
    trace: StepTrace | None  # None for the end state
    new_part: int | None  # part index the step added (in the next frame), None if it attached nothing
    new_slots: np.ndarray  # slot ids of that part in the next frame (empty if none)

    @property
    def v_target(self) -> list:
        return [] if self.trace is None else list(self.trace.v_target)


def _builder_steps(trace, bank):
    builder = GraphBuilder(f"replay-{trace.seed}-{trace.attempt}")
    builder.add_part(trace.start_entry, bank.cliques[trace.start_entry])
    yield builder, None, None
    for st in trace.steps:
        if st.chosen is None:
            yield builder, st, None
            continue
        new = builder.add_part(st.chosen, bank.cliques[st.chosen])
        for a, b, _ in st.edges:
            if not 0 <= int(b) - int(new[0]) < len(new):
                raise SpsmError(
                    f"trace step {st.step}: edge ({a}, {b}) does not reach the attached part "
                    f"(its slots are {int(new[0])}..{int(new[-1])}); is this the bank the trace came from?"
                )
            builder.connect(a, b)
        yield builder, st, new


def builder_before(trace, bank, step: int) -> GraphBuilder:
    """The builder of G' just before step ``step`` of ``trace`` (the state the loop scored at that step)."""
    if not 0 <= int(step) < len(trace.steps):
        raise SpsmError(f"the trace has steps 0 to {len(trace.steps) - 1}, not {step}.")
    for k, (builder, _, _) in enumerate(_builder_steps(trace, bank)):
        if k == int(step):
            return builder
    raise AssertionError("unreachable: _builder_steps yields once per step and once more")


def replay_builder(trace, bank) -> tuple:
    """``(graph, builder)`` after the whole trace: what ``SourceStore.hydrate`` takes."""
    builder = None
    for builder, _, _ in _builder_steps(trace, bank):  # noqa: B007 (the last step's builder is the graph)
        pass
    return builder.graph(), builder


def with_meshes(graph, geometry):
    """``graph`` (a prefix of ``geometry``'s parts) with ``geometry``'s meshes and name."""
    n = graph.num_parts
    if geometry.num_parts < n:
        raise SpsmError(f"geometry has {geometry.num_parts} parts, fewer than the {n} of the partial graph.")
    return replace(
        graph,
        name=geometry.name or graph.name,
        part_meshes=list(geometry.part_meshes[:n]),
        part_centres=np.asarray(geometry.part_centres[:n], float).copy(),
        part_extents=np.asarray(geometry.part_extents[:n], float).copy(),
    )


def replay(trace, bank, geometry=None) -> list[Frame]:
    """One ``Frame`` per step of ``trace`` (G' before it), then the end state (``step=None``)."""
    snaps, added = [], []
    for builder, st, new in _builder_steps(trace, bank):
        graph = builder.graph()
        snaps.append((with_meshes(graph, geometry) if geometry is not None else graph, list(builder.part_bank)))
        if st is not None:
            added.append(None if new is None else (builder.num_parts - 1, np.asarray(new, np.int64)))
    frames = []
    for k, st in enumerate(trace.steps):
        graph, part_bank = snaps[k]
        part, slots = added[k] if added[k] is not None else (None, np.zeros(0, np.int64))
        frames.append(Frame(k, graph, part_bank, st, part, slots))
    graph, part_bank = snaps[-1]
    frames.append(Frame(None, graph, part_bank, None, None, np.zeros(0, np.int64)))
    return frames


def candidate_entries(frames, top: int = 3) -> list[int]:
    """Bank entries of the first ``top`` candidates of every step (the ones pictures show), sorted."""
    return sorted({int(c.entry) for f in frames if f.trace is not None for c in f.trace.candidates[:top]})


def candidate_meshes(frames, sources, top: int = 3) -> dict:
    """entry -> its part mesh (source pose) for ``candidate_entries``; ``sources`` is ``model.sources``."""
    out = {}
    for e in candidate_entries(frames, top):
        name, part = sources.bank.source(e)
        out[e] = sources.part_mesh(name, part)
    return out
