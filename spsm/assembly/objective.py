"""The assembly objective of Sec. 6, vectorised, and the per-contact reference loop.

Part i is posed by T_i p = s_i * p + t_i (translation and anisotropic scale about the part's box
centre, Sec. 6 "Optimization Process").  The objective (Sec. 6, "Objective Function") is

    f(T_1 .. T_N) = sum over slots u_ij, sum over p in S_ij of ( min_{q in S_ji} |T_i p - T_j q| - d_o(p) )^2

to which we add the scale prior  w * sum_i sum_axes (1 - s_i)^4  (the official code's term, which it
computes but never adds; without it free-ended parts drift in length).
"""

from __future__ import annotations

import torch

from ..slots.graph import SlotGraph
from .matching import NearestMatcher
from .problem import Problem, check_graph


def pose_points(problem: Problem, t: torch.Tensor, s: torch.Tensor) -> torch.Tensor:
    """T_i p for every slot point: (N, 3)."""
    return problem.points * s[problem.point_part] + t[problem.point_part]


def safe_norm(v: torch.Tensor) -> torch.Tensor:
    """|v| along the last axis with gradient 0 (not NaN) where v = 0 (coincident points)."""
    sq = (v * v).sum(-1)
    positive = sq > 0
    return torch.where(positive, torch.where(positive, sq, torch.ones_like(sq)).sqrt(), torch.zeros_like(sq))


def scale_prior(s: torch.Tensor, weight: float) -> torch.Tensor:
    """(P,) prior per part: weight * sum over axes of (1 - s)^4 (not in the paper, see module docstring)."""
    return weight * ((1 - s) ** 4).sum(-1)


def residuals(problem: Problem, t, s, match) -> tuple[torch.Tensor, torch.Tensor]:
    """Per point: the offset T_i p - T_j q* to its matched point q*, and the residual |.| - d_o(p) (Sec. 6)."""
    world = pose_points(problem, t, s)
    offset = world - world[match]
    return offset, safe_norm(offset) - problem.d_o


def per_shape(problem: Problem, point_values: torch.Tensor) -> torch.Tensor:
    """Sum a per-point quantity over the points of each graph: (B,)."""
    out = torch.zeros(problem.num_shapes, dtype=point_values.dtype, device=point_values.device)
    return out.index_add(0, problem.point_shape, point_values)


def objective(problem: Problem, t, s, match=None) -> torch.Tensor:
    """Sec. 6 objective of every graph in the batch, (B,); exact nearest neighbours unless ``match`` is given."""
    if match is None:
        match = NearestMatcher(problem)(pose_points(problem, t, s))
    _, r = residuals(problem, t, s, match)
    return per_shape(problem, r * r)


def loss_and_grad(problem: Problem, t, s, match, prior_weight: float, matched=None):
    """Per-graph loss (objective + scale prior) and its analytic gradients for fixed matches.

    With q* fixed at the current nearest point, d/dT of min_q |T_i p - T_j q| is the derivative of
    |T_i p - T_j q*| (the min is attained there), so these are the gradients of the Sec. 6 objective.
    Point p of slot u_ij pulls on part i with g = 2 r (T_i p - T_j q*) / |.| and on part j with -g;
    since every point of a slot has the same two parts, the sums run per slot (one sparse product).
    ``matched`` may hold ``problem.points[match]`` (it changes only when matches are searched).
    """
    pp = problem.point_part
    world = torch.addcmul(t.index_select(0, pp), problem.points, s.index_select(0, pp))
    q = problem.points.index_select(0, match) if matched is None else matched
    offset = world - world.index_select(0, match)
    dist = torch.linalg.vector_norm(offset, dim=1)
    r = dist - problem.d_o
    weight = torch.where(dist > 0, 2 * r / dist.clamp_min(torch.finfo(dist.dtype).tiny), torch.zeros_like(r))
    terms = torch.empty(r.shape[0], 10, dtype=r.dtype, device=r.device)  # per point: g, g p, g q*, r^2
    g = torch.mul(offset, weight[:, None], out=terms[:, :3])  # d loss / d (T_i p), per point
    torch.mul(g, problem.points, out=terms[:, 3:6])
    torch.mul(g, q, out=terms[:, 6:9])
    torch.mul(r, r, out=terms[:, 9])
    per_slot = problem.slot_sum @ terms
    part = torch.zeros(t.shape[0], 6, dtype=t.dtype, device=t.device)
    part.index_add_(0, problem.slot_part, per_slot[:, :6])
    part[:, :3].index_add_(0, problem.slot_other, per_slot[:, :3], alpha=-1)  # ... and q* pulls back
    part[:, 3:6].index_add_(0, problem.slot_other, per_slot[:, 6:9], alpha=-1)
    u = torch.rsub(s, 1)  # 1 - s; method calls here skip torch's Python operator wrappers
    part_s = part[:, 3:6] - 4 * prior_weight * u.pow(3)
    loss = torch.zeros(problem.num_shapes, dtype=t.dtype, device=t.device)
    loss.index_add_(0, problem.slot_shape, per_slot[:, 9])
    loss.index_add_(0, problem.part_shape, prior_weight * u.pow(4).sum(1))
    return loss, part[:, :3], part_s


def reference_objective(graph: SlotGraph, t: torch.Tensor, s: torch.Tensor, matches=None) -> torch.Tensor:
    """The Sec. 6 objective written as the plain loop over contacts (for tests and the benchmark).

    ``t`` and ``s`` are (N, 3) tensors (they may require grad); returns a scalar tensor.  With
    ``matches`` (slot -> index of each point's partner point, from ``reference_matches``) the min
    over q is taken at those points instead of searched.
    """
    check_graph(graph)
    total = t.new_zeros(())
    for a, b in graph.contact_edges:
        for u, v in ((a, b), (b, a)):  # both slots u_ij and u_ji of the contact
            i, j = int(graph.slot_part[u]), int(graph.slot_part[v])
            p = torch.as_tensor(graph.slot_points[u], dtype=t.dtype) * s[i] + t[i]
            q = torch.as_tensor(graph.slot_points[v], dtype=t.dtype) * s[j] + t[j]
            d_o = torch.as_tensor(graph.slot_dists[u], dtype=t.dtype)
            if matches is None:
                nearest = torch.cdist(p, q).min(1).values  # cdist's gradient is 0 at distance 0
            else:
                nearest = safe_norm(p - q[matches[u]])
            total = total + ((nearest - d_o) ** 2).sum()
    return total


@torch.no_grad()
def reference_matches(graph: SlotGraph, t: torch.Tensor, s: torch.Tensor) -> dict:
    """Slot -> (k,) index of the nearest partner point of each of its points, by brute force."""
    out = {}
    for a, b in graph.contact_edges:
        for u, v in ((a, b), (b, a)):
            i, j = int(graph.slot_part[u]), int(graph.slot_part[v])
            p = torch.as_tensor(graph.slot_points[u], dtype=t.dtype) * s[i] + t[i]
            q = torch.as_tensor(graph.slot_points[v], dtype=t.dtype) * s[j] + t[j]
            out[u] = torch.cdist(p, q, compute_mode="donot_use_mm_for_euclid_dist").argmin(1)
    return out
