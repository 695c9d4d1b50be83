"""The slot-graph encoder of Sec. 4.3 (sizes from supp. D), message / aggregate / update kept apart.

    h_u^0 = f_init(x_u)
    h_u^t = f_update^t(h_u^{t-1}, sum_{uv in E_t} f_msg^t(h_u^{t-1}, h_v^{t-1}, h_u^0, h_v^0), h_u^0)
            with E_t = part edges for odd t, contact edges for even t          (Eq. message passing)
    h_u   = f_node(h_u^0, h_u^2, ..., h_u^T)                                   (Eq. node feature)
    h_G^t = sum_u f_project^t(h_u^t) * sigmoid(f_gate^t(h_u^t))                (Eq. graph readout)
    h_G   = f_graph(h_G^0, h_G^2, ..., h_G^T)                                  (Eq. graph feature)

Every MLP has its own weights per round; the skip connection to h^0 enters each update.  Ours, not the
paper's: the gate's sigmoid, a LayerNorm ending each update, and the hidden widths node_dim / graph_dim.
"""

from __future__ import annotations

import torch
from torch import nn

from ..errors import SpsmError
from .batch import GraphBatch
from .mlp import mlp

SLOT_FEATURES = 12


class SlotGraphEncoder(nn.Module):
    def __init__(self, rounds: int = 10, highlight: int = 0, node_dim: int = 64, graph_dim: int = 128):
        super().__init__()
        if rounds % 2:
            raise SpsmError(f"the encoder needs an even number of rounds (Sec. 4.3), got {rounds}.")
        self.rounds, self.highlight = rounds, highlight
        # Hidden widths are not in the paper: the node MLPs are node_dim wide, the graph MLPs graph_dim.
        n, g = node_dim, graph_dim
        self.f_init = mlp(SLOT_FEATURES + highlight, n, hidden=n)
        self.f_msg = nn.ModuleList(mlp(4 * n, n, hidden=n) for _ in range(rounds))
        self.f_update = nn.ModuleList(mlp(3 * n, n, hidden=n) for _ in range(rounds))
        # Not in the paper: a LayerNorm after each update keeps ten rounds of summed messages at
        # one scale (without it, node states grow by orders of magnitude and training stalls).
        self.norm = nn.ModuleList(nn.LayerNorm(n) for _ in range(rounds))
        readouts = rounds // 2 + 1  # rounds 0, 2, ..., T
        self.f_node = mlp(readouts * n, n, hidden=n)
        self.f_project = nn.ModuleList(mlp(n, g, hidden=g) for _ in range(readouts))
        self.f_gate = nn.ModuleList(mlp(n, g, hidden=g) for _ in range(readouts))
        self.f_graph = mlp(readouts * g, g, hidden=g)

    # -- message passing, one round -------------------------------------------------------------
    def message(self, t: int, h: torch.Tensor, h0: torch.Tensor, edges: torch.Tensor) -> torch.Tensor:
        """f_msg^t on every directed edge (u <- v): one message per edge.

        In training, when a batch has more directed edges than nodes, the first layer of f_msg (linear in
        its input [h_u, h_v, h0_u, h0_v]) is computed once per node, the u half and the v half, and
        gathered per edge: the same function (equal up to float rounding), fewer multiply-adds.  In eval
        mode the messages are computed per edge, so inference does not depend on the batch.
        """
        u, v = edges
        f = self.f_msg[t]
        if not self.training or u.numel() <= h.shape[0]:
            return f(torch.cat([h[u], h[v], h0[u], h0[v]], 1))
        n = h.shape[1]
        w = f[0].weight  # (hidden, 4n): columns for h_u, h_v, h0_u, h0_v
        hh = torch.cat([h, h0], 1)
        side_u = hh @ torch.cat([w[:, :n], w[:, 2 * n : 3 * n]], 1).T + f[0].bias
        side_v = hh @ torch.cat([w[:, n : 2 * n], w[:, 3 * n :]], 1).T
        return f[1:](side_u[u] + side_v[v])

    @staticmethod
    def aggregate(messages: torch.Tensor, edges: torch.Tensor, num_nodes: int) -> torch.Tensor:
        """Sum of the messages arriving at each node."""
        out = messages.new_zeros(num_nodes, messages.shape[1])
        return out.index_add_(0, edges[0], messages)

    def update(self, t: int, h: torch.Tensor, m: torch.Tensor, h0: torch.Tensor) -> torch.Tensor:
        return self.norm[t](self.f_update[t](torch.cat([h, m, h0], 1)))

    # -- readouts -------------------------------------------------------------------------------
    def gated(self, k: int, h: torch.Tensor) -> torch.Tensor:
        """f_project^t(h_u^t) * sigmoid(f_gate^t(h_u^t)) of every node: the terms of readout k."""
        return self.f_project[k](h) * torch.sigmoid(self.f_gate[k](h))

    @staticmethod
    def readout(z: torch.Tensor, graph: torch.Tensor, num_graphs: int, mask=None) -> torch.Tensor:
        """h_G^t: the sum of the gated terms ``z`` over the nodes of each graph (or over the masked subset)."""
        if mask is not None:
            z = z * mask.unsqueeze(1).to(z.dtype)
        return z.new_zeros(num_graphs, z.shape[1]).index_add_(0, graph, z)

    def forward(self, batch: GraphBatch, subset: torch.Tensor | None = None):
        """(node features (S, 64), graph features (B, 128), subset graph features or None).

        The batch (and ``subset``) are moved to the device of the encoder's weights when they lie elsewhere."""
        device = self.f_init[0].weight.device
        if batch.x.device != device:
            batch = batch.to(device)
        if subset is not None:
            subset = subset.to(device)
        h0 = self.f_init(batch.x)
        h, kept = h0, [h0]
        for t in range(self.rounds):
            edges = batch.part_edges if t % 2 == 0 else batch.contact_edges  # round t+1: odd -> part edges
            m = self.aggregate(self.message(t, h, h0, edges), edges, batch.num_nodes)
            h = self.update(t, h, m, h0)
            if t % 2 == 1:
                kept.append(h)
        nodes = self.f_node(torch.cat(kept, 1))
        terms = [self.gated(k, hk) for k, hk in enumerate(kept)]  # shared by the graph and subset readouts
        g = self.f_graph(torch.cat([self.readout(z, batch.graph, batch.num_graphs) for z in terms], 1))
        sub = None
        if subset is not None:
            sub = self.f_graph(torch.cat([self.readout(z, batch.graph, batch.num_graphs, subset) for z in terms], 1))
        return nodes, g, sub
