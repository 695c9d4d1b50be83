"""Names and meshes for pictures of slot graphs read from ``toy_data/graphs`` (notebooks 02-05).

``slot_label`` names a slot by its part and the part it touches; ``with_meshes`` gives a point-free
graph (or a teacher-forcing step) the part meshes of the shapes it came from.
"""

from __future__ import annotations

import dataclasses

from ..errors import SpsmError


def slot_label(graph, slot: int) -> str:
    """A short name for a slot: ``"7 seat>leg"`` is slot 7, on the seat, where it touches a leg."""
    s = int(slot)
    other = int(graph.slot_other[s])
    touches = graph.part_labels[other] if 0 <= other < graph.num_parts else f"part {other}"
    return f"{s} {graph.part_labels[int(graph.slot_part[s])]}>{touches}"


def with_meshes(obj, shapes):
    """A copy of a SlotGraph (or a teacher-forcing Step) whose ``part_meshes`` come from ``shapes``.

    Graphs read from ``toy_data/graphs`` carry no meshes; each part's ``part_sources`` entry
    (source shape name, part index) finds its mesh among ``shapes`` (e.g. ``spsm.load_toy(cat, split)``).
    """
    if hasattr(obj, "partial_slots"):  # a Step: replace its graph
        return dataclasses.replace(obj, graph=with_meshes(obj.graph, shapes))
    by_name = shapes if isinstance(shapes, dict) else {s.name: s for s in shapes}
    meshes = []
    for name, part in obj.part_sources:
        if name not in by_name:
            raise SpsmError(f"no shape named {name!r} to take the meshes of {obj.name!r} from.")
        meshes.append(by_name[name].parts[int(part)].mesh)
    return dataclasses.replace(obj, part_meshes=meshes)
