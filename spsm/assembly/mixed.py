"""Mixed-source slot graphs: one part replaced by a part of another shape (for examples and tests).

A generated slot graph (Sec. 5) combines parts of different source shapes; their slots were cut,
and their d_o measured, in shapes of different sizes, so translation alone cannot make every slot
touch and the scale phase of Sec. 6 has to stretch parts.  ``swap_part`` builds such a graph by
hand: part ``part`` of ``graph`` becomes part ``donor_part`` of ``donor``, and each of its slots
takes the donor slot that touches a part of the same label at the most similar place.
"""

from __future__ import annotations

import copy

import numpy as np

from ..errors import GraphError
from .problem import check_graph


def _donor_slot(graph, slot, donor, donor_part) -> int:
    """The donor part's slot most like ``slot``: same neighbour label first, then nearest normalised box."""
    want = graph.part_labels[int(graph.slot_other[slot])]
    candidates = donor.slots_of(donor_part)
    same = [c for c in candidates if donor.part_labels[int(donor.slot_other[c])] == want]
    pool = same or list(candidates)
    if not pool:
        raise GraphError(f"part {donor_part} of {donor.name!r} has no slots to swap in.")
    gap = [np.abs(donor.features[c, 6:] - graph.features[slot, 6:]).sum() for c in pool]
    return int(pool[int(np.argmin(gap))])


def swap_part(graph, part: int, donor, donor_part: int):
    """A copy of ``graph`` whose part ``part`` is ``donor``'s part ``donor_part`` (mesh, frame, slots)."""
    check_graph(graph)
    out = copy.copy(graph)
    out.part_centres, out.part_extents = graph.part_centres.copy(), graph.part_extents.copy()
    out.part_meshes, out.part_labels = list(graph.part_meshes), list(graph.part_labels)
    out.part_sources, out.features = list(graph.part_sources), graph.features.copy()
    out.slot_points, out.slot_dists = list(graph.slot_points), list(graph.slot_dists)
    out.part_centres[part] = donor.part_centres[donor_part]
    out.part_extents[part] = donor.part_extents[donor_part]
    out.part_meshes[part] = donor.part_meshes[donor_part]
    out.part_labels[part] = donor.part_labels[donor_part]
    out.part_sources[part] = donor.part_sources[donor_part]
    for slot in graph.slots_of(part):
        d = _donor_slot(graph, slot, donor, donor_part)
        out.slot_points[slot], out.slot_dists[slot] = donor.slot_points[d], donor.slot_dists[d]
        out.features[slot] = donor.features[d]
    out.name = f"{graph.name}+{donor.name}[{donor_part}]"
    return out
