"""A batch of slot graphs flattened into tensors, ready for the Sec. 6 objective.

Every slot point of every graph becomes one row: its coordinates in its part's frame, its d_o,
the (batch-wide) index of its part and of its slot.  Slots keep a contiguous run of rows, and each
slot knows its partner, the slot on the other side of its contact edge.  Nothing here is padded;
padding happens only where nearest neighbours are searched (``matching.py``).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
import torch

from ..errors import GraphError


def check_graph(graph) -> None:
    """Refuse graphs the objective cannot read: every slot needs exactly one contact edge and points."""
    name = graph.name or "unnamed"
    if graph.num_parts < 1:
        raise GraphError(f"slot graph {name!r} has no parts to assemble.")
    counts = np.bincount(np.asarray(graph.contact_edges, np.int64).ravel(), minlength=graph.num_slots)
    for s in range(graph.num_slots):
        if counts[s] == 0:
            raise GraphError(
                f"slot graph {name!r}: slot {s} on part {int(graph.slot_part[s])} is not "
                f"attached to any contact edge, so Sec. 6 has no partner slot for it."
            )
        if counts[s] > 1:
            raise GraphError(
                f"slot graph {name!r}: slot {s} is in {counts[s]} contact edges; a slot touches exactly one other slot."
            )
    for a, b in graph.contact_edges:
        if graph.slot_part[a] == graph.slot_part[b]:
            raise GraphError(
                f"slot graph {name!r}: contact edge ({a}, {b}) joins two slots of part {int(graph.slot_part[a])}."
            )
    for s, (pts, d) in enumerate(zip(graph.slot_points, graph.slot_dists)):
        pts, d = np.asarray(pts), np.asarray(d)
        if len(pts) == 0:
            raise GraphError(f"slot graph {name!r}: slot {s} has no points.")
        if pts.shape != (len(d), 3) or not (np.isfinite(pts).all() and np.isfinite(d).all()):
            raise GraphError(f"slot graph {name!r}: slot {s} has malformed or non-finite points or distances.")


@dataclass
class Problem:
    """Flat tensors of a batch of graphs (see the module docstring)."""

    points: torch.Tensor  # (N, 3) part-frame coordinates
    d_o: torch.Tensor  # (N,) Sec. 6 target distance of each point
    point_part: torch.Tensor  # (N,) batch-wide part index
    point_shape: torch.Tensor  # (N,) graph index in the batch
    slot_start: np.ndarray  # (S,) first row of each slot
    slot_count: np.ndarray  # (S,) rows of each slot
    slot_partner: np.ndarray  # (S,) the slot it touches
    part_shape: torch.Tensor  # (P,) graph of each part
    part_offset: np.ndarray  # (B + 1,) parts of graph b are part_offset[b]:part_offset[b + 1]
    num_shapes: int
    slot_sum: torch.Tensor  # (S, N) sparse: row s sums the rows of slot s
    slot_part: torch.Tensor  # (S,) batch-wide part of each slot ...
    slot_other: torch.Tensor  # (S,) ... and of its partner slot
    slot_shape: torch.Tensor  # (S,) graph of each slot

    @property
    def num_parts(self) -> int:
        return len(self.part_shape)

    def slot_rows(self, s: int) -> slice:
        return slice(int(self.slot_start[s]), int(self.slot_start[s] + self.slot_count[s]))

    def points_per_shape(self) -> torch.Tensor:
        return torch.bincount(self.point_shape, minlength=self.num_shapes)


def pack(graphs, dtype=torch.float32, device="cpu") -> Problem:
    """Flatten ``graphs`` (each checked with ``check_graph``) into one ``Problem``."""
    pts, dists, ppart, pshape, starts, counts, partners, part_shape = [], [], [], [], [], [], [], []
    slot_part, slot_shape = [], []
    part_offset, slot_base, row = [0], 0, 0
    for b, g in enumerate(graphs):
        check_graph(g)
        partner = np.empty(g.num_slots, np.int64)
        for a, c in g.contact_edges:
            partner[a], partner[c] = c, a
        for s in range(g.num_slots):
            k = len(g.slot_points[s])
            pts.append(np.asarray(g.slot_points[s], np.float64))
            dists.append(np.asarray(g.slot_dists[s], np.float64))
            ppart.append(np.full(k, part_offset[-1] + int(g.slot_part[s])))
            pshape.append(np.full(k, b))
            slot_part.append(part_offset[-1] + int(g.slot_part[s]))
            slot_shape.append(b)
            starts.append(row)
            counts.append(k)
            row += k
        partners.append(partner + slot_base)
        slot_base += g.num_slots
        part_shape.append(np.full(g.num_parts, b))
        part_offset.append(part_offset[-1] + g.num_parts)
    cat = lambda xs, shape: np.concatenate(xs) if xs else np.zeros(shape)  # noqa: E731
    as_long = lambda x: torch.as_tensor(np.asarray(x, np.int64), device=device)  # noqa: E731
    counts_a, partner_a = np.asarray(counts, np.int64), cat(partners, (0,)).astype(np.int64)
    slot_part = np.asarray(slot_part, np.int64)
    crow = np.concatenate([[0], np.cumsum(counts_a)])
    with warnings.catch_warnings():  # "sparse CSR support is in beta": we use only its product
        warnings.simplefilter("ignore", UserWarning)
        slot_sum = torch.sparse_csr_tensor(
            as_long(crow),
            as_long(np.arange(row)),
            torch.ones(row, dtype=dtype, device=device),
            size=(len(counts_a), row),
            check_invariants=False,
        )
    return Problem(
        points=torch.as_tensor(cat(pts, (0, 3)), dtype=dtype, device=device).reshape(-1, 3),
        d_o=torch.as_tensor(cat(dists, (0,)), dtype=dtype, device=device),
        point_part=as_long(cat(ppart, (0,))),
        point_shape=as_long(cat(pshape, (0,))),
        slot_start=np.asarray(starts, np.int64),
        slot_count=np.asarray(counts, np.int64),
        slot_partner=cat(partners, (0,)).astype(np.int64),
        part_shape=as_long(cat(part_shape, (0,))),
        part_offset=np.asarray(part_offset, np.int64),
        num_shapes=len(graphs),
        slot_sum=slot_sum,
        slot_part=as_long(slot_part),
        slot_other=as_long(slot_part[partner_a]),
        slot_shape=as_long(slot_shape),
    )
