"""Many slot graphs as one disjoint union, so the encoder runs without a per-graph Python loop."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch


@dataclass
class GraphBatch:
    x: torch.Tensor  # (S, F) node inputs: the 12 slot features, then optional highlight bits
    part_edges: torch.Tensor  # (2, E) node indices into the union, both directions
    contact_edges: torch.Tensor  # (2, C) both directions
    graph: torch.Tensor  # (S,) which graph each node belongs to
    num_graphs: int

    def to(self, device) -> GraphBatch:
        return GraphBatch(
            self.x.to(device),
            self.part_edges.to(device),
            self.contact_edges.to(device),
            self.graph.to(device),
            self.num_graphs,
        )

    @property
    def num_nodes(self) -> int:
        return int(self.x.shape[0])

    def offsets(self) -> torch.Tensor:
        """(num_graphs + 1,) start of each graph's nodes in the union."""
        counts = torch.bincount(self.graph, minlength=self.num_graphs)
        return torch.cat([counts.new_zeros(1), counts.cumsum(0)])


def _both_ways(edges: np.ndarray) -> np.ndarray:
    e = np.asarray(edges, np.int64).reshape(-1, 2)
    return np.concatenate([e, e[:, ::-1]]).T


def batch_graphs(graphs, highlights=None, nodes=None, use_contacts=True) -> GraphBatch:
    """Stack slot graphs into one ``GraphBatch``.

    ``highlights``: per graph, a (S_g, H) array of extra one-hot input bits (Sec. 4.3 "highlight").
    ``nodes``: per graph, the slot indices to keep (a partial graph); edges among kept slots remain.
    ``use_contacts=False`` drops contact edges (a part clique has none).
    """
    xs, pe, ce, gid = [], [], [], []
    start = 0
    for g_index, g in enumerate(graphs):
        keep = np.arange(g.num_slots) if nodes is None else np.asarray(nodes[g_index], np.int64)
        remap = -np.ones(g.num_slots, np.int64)
        remap[keep] = np.arange(len(keep))
        x = g.features[keep].astype(np.float32)
        if highlights is not None:
            x = np.concatenate([x, np.asarray(highlights[g_index], np.float32).reshape(len(keep), -1)], 1)
        xs.append(x)
        for src, out in ((g.part_edges, pe), (g.contact_edges if use_contacts else np.zeros((0, 2)), ce)):
            e = remap[np.asarray(src, np.int64).reshape(-1, 2)]
            e = e[(e >= 0).all(1)]
            out.append(_both_ways(e) + start)
        gid.append(np.full(len(keep), g_index, np.int64))
        start += len(keep)

    def cat(parts):
        return torch.from_numpy(np.concatenate(parts, 1) if parts else np.zeros((2, 0), np.int64))

    return GraphBatch(
        torch.from_numpy(np.concatenate(xs)), cat(pe), cat(ce), torch.from_numpy(np.concatenate(gid)), len(graphs)
    )
