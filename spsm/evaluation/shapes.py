"""What the Table 1 metrics read from a shape: part meshes in world pose, labels, contacts, sources.

The metrics take dataset shapes (``spsm.Shape``), assembled generated shapes (``AssembledShape``,
or any result object carrying one as ``.assembled``) or an ``EvalShape`` built by hand, and turn
each into one ``EvalShape``.  Contacts are the slot graph's (part pairs joined by a contact edge):
a generated shape brings its graph; a dataset shape is extracted (``spsm.extract_slot_graph``)
unless its graph is passed in.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import trimesh

from ..errors import SpsmError

if TYPE_CHECKING:
    from ..data.shape import Shape


@dataclass
class EvalShape:
    """One shape as the metrics see it.  ``meshes`` are in world pose, y up."""

    meshes: list[trimesh.Trimesh]
    labels: list[str]
    contacts: list[tuple[int, int]] | None = None  # sorted (i, j), i < j; None = not known
    sources: list[tuple[str, int]] | None = None  # (source shape name, part index there)
    name: str = ""
    _shape: Shape | None = field(default=None, repr=False)  # to extract contacts lazily

    @property
    def num_parts(self) -> int:
        return len(self.meshes)

    @property
    def height(self) -> float:
        lo, hi = self.bounds
        return float(hi[1] - lo[1])

    @property
    def bounds(self) -> np.ndarray:
        b = np.stack([np.asarray(m.bounds, float) for m in self.meshes])
        return np.stack([b[:, 0].min(0), b[:, 1].max(0)])

    def structure_contacts(self) -> list[tuple[int, int]]:
        """The contact pairs of the shape's slot graph (extracted once, on first use)."""
        if self.contacts is None:
            self.contacts = _contacts_of(self)
        return self.contacts


def _contacts_of(s: EvalShape) -> list[tuple[int, int]]:
    from ..errors import ShapeRejected
    from ..slots.extract import extract_slot_graph

    if s._shape is not None:
        try:
            return list(extract_slot_graph(s._shape).contacts)
        except ShapeRejected:
            pass  # e.g. a disconnected shape: fall back to the geometric contacts Root uses
    from .root import contact_pairs

    return contact_pairs(s.meshes)


def as_eval_shape(item, graph=None) -> EvalShape:
    """An ``EvalShape`` for a dataset shape, an assembled shape or a generation result.

    ``graph`` (a SlotGraph of the same parts, e.g. from ``toy_data/graphs``) gives a dataset
    shape its contacts without re-extracting it.
    """
    from ..data.shape import Shape

    if isinstance(item, EvalShape):
        return item
    if isinstance(item, Shape):
        if item.num_parts == 0:
            raise SpsmError(f"shape {item.name!r} has no parts to evaluate.")
        contacts = None
        if graph is not None:
            if graph.num_parts != item.num_parts:
                raise SpsmError(
                    f"shape {item.name!r}: its graph has {graph.num_parts} parts, the shape {item.num_parts}."
                )
            contacts = list(graph.contacts)
        return EvalShape(
            item.meshes,
            [p.label for p in item.parts],
            contacts,
            [(item.name, i) for i in range(item.num_parts)],
            item.name,
            _shape=item,
        )
    assembled = getattr(item, "assembled", item)
    if hasattr(assembled, "part_meshes") and hasattr(assembled, "graph"):
        g = assembled.graph
        return EvalShape(
            list(assembled.part_meshes), list(g.part_labels), list(g.contacts), list(g.part_sources), g.name
        )
    raise SpsmError(
        f"cannot evaluate a {type(item).__name__}: expected an spsm.Shape, an AssembledShape, "
        f"a result with .assembled, or an EvalShape."
    )


def as_eval_shapes(items, graphs=None) -> list[EvalShape]:
    items = list(items)
    if not items:
        raise SpsmError("no shapes to evaluate.")
    graphs = [None] * len(items) if graphs is None else list(graphs)
    return [as_eval_shape(x, g) for x, g in zip(items, graphs)]
