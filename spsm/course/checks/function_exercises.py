"""The function exercises: each one equation of the paper, spsm's own lines as the reference, seeded cases.

Each exercise's cases start with a few small hand-made ones that separate its usual slips, then seeded random
ones.  Every reference below is the package's own code, so an exercise and the lesson's ``show_source``
listing are the same lines.
"""

from __future__ import annotations

import numpy as np
import torch

from .judges import same_assignment, same_bool, same_distance, same_number, same_rooted, same_tensor
from .kinds import Exercise


# ------------------------------------------------------------------------------ 00: Root from contacts
def _rooted_reference(num_parts, contacts, grounded):
    """``root_check``'s own lines (spsm/evaluation/root.py) on a shape whose contacts and grounded parts are given.

    Each part stands in as a unit box, the grounded ones on the floor y = 0 and the others far above it,
    so that exactly ``grounded`` lie within the contact tolerance of the floor; ``contact_pairs`` (the
    geometry) is replaced by the given pairs, and root_check's search from the ground decides."""
    from types import SimpleNamespace
    from unittest import mock

    from ...evaluation import root

    on_floor = {int(i) for i in grounded}
    boxes = []
    for i in range(num_parts):
        low = 0.0 if i in on_floor else 100.0  # the tolerance is 2 % of a diagonal of about 100
        corners = np.array([[i, low, 0.0], [i + 1.0, low + 1.0, 1.0]])
        boxes.append(SimpleNamespace(vertices=corners, bounds=corners))
    pairs = [(int(i), int(j)) for i, j in contacts]
    with mock.patch.object(root, "contact_pairs", lambda meshes, config, tol: pairs):
        return root.root_check(boxes, ground=0.0).rooted


def _rooted_cases(rng):
    cases = [
        (1, [], [0]),  # one part on the ground
        (2, [], [0]),  # part 1 floats: some part on the ground is not enough
        (2, [], [0, 1]),  # two parts side by side on the ground, no contact between them
        (3, [(0, 1), (1, 2)], [0]),  # a chain: part 2 touches the ground through part 1
        (3, [(0, 2), (1, 2)], [2]),  # contacts work both ways: i < j in a pair, the ground is at j
        (4, [(0, 1), (2, 3)], [0]),  # parts 2 and 3 touch each other, not the ground
        (5, [(0, 1), (1, 2), (2, 3), (3, 4)], [4]),  # a chain read from its far end
        (5, [(0, 3), (1, 3), (1, 4), (2, 4)], [0, 2]),  # every part reached, some only two contacts away
    ]
    for _ in range(30):
        n = int(rng.integers(2, 10))
        pairs = [(i, j) for i in range(n) for j in range(i + 1, n) if rng.random() < rng.choice([0.15, 0.3, 0.5])]
        grounded = sorted({int(g) for g in rng.integers(0, n, int(rng.integers(1, 4)))})
        cases.append((n, pairs, grounded))
    return cases


# ------------------------------------------------------------------------------ 08: FD from two feature sets
def _fd_reference(features_a, features_b):
    from ...evaluation.frechet import frechet_distance

    return frechet_distance(features_a, features_b)


def _fd_cases(rng):
    cases = [
        (  # two small 2-d sets, shown in full: each slip of the formula gives another number
            np.array([[0.0, 0.0], [1.0, 2.0], [2.0, 1.0], [3.0, 4.0], [4.0, 3.0]]),
            np.array([[0.0, 1.0], [1.0, 0.0], [2.0, 3.0], [3.0, 1.0]]),
        ),
        (  # the same mean, covariances of opposite correlation: the means alone give 0
            np.array([[-1.0, -1.0], [1.0, 1.0], [-2.0, -2.5], [2.0, 2.5], [0.0, 0.5], [0.0, -0.5]]),
            np.array([[-1.0, 1.0], [1.0, -1.0], [-2.0, 2.5], [2.0, -2.5], [0.0, 0.5], [0.0, -0.5]]),
        ),
        (  # a shifted copy: the covariances cancel and FD is the squared shift, 0.5^2 + 2^2
            np.array([[0.0, 0.0], [1.0, 2.0], [2.0, 1.0], [3.0, 4.0], [4.0, 3.0]]),
            np.array([[0.5, 2.0], [1.5, 4.0], [2.5, 3.0], [3.5, 6.0], [4.5, 5.0]]),
        ),
    ]
    for _ in range(20):
        d = int(rng.integers(2, 7))
        n, m = (int(k) for k in rng.integers(d + 3, 40, 2))
        a = rng.normal(size=(n, d)) @ rng.normal(size=(d, d)) + rng.normal(size=d)
        b = rng.normal(size=(m, d)) @ rng.normal(size=(d, d)) + rng.normal(size=d)
        cases.append((a.round(3), b.round(3)))
    return cases


# ------------------------------------------------------------------------------ 01: tau = theta * r
def _adjacent_reference(points_a, points_b, theta):
    from scipy.spatial import cKDTree

    from ...geometry import bounding_sphere_radius
    from ...slots.adjacency import pair_radius, smallest_distances
    from ...slots.symmetry import PartCloud

    clouds, bounds = [], []
    for pts in (np.asarray(points_a, float), np.asarray(points_b, float)):
        box = np.stack([pts.min(0), pts.max(0)])
        centre = box.mean(0)
        clouds.append(PartCloud(pts, cKDTree(pts), centre, box[1] - box[0], bounding_sphere_radius(pts, centre), pts))
        bounds.append(box)
    d = smallest_distances(clouds, bounds, theta).get((0, 1))
    return bool(d is not None and d < theta * pair_radius(clouds[0], clouds[1]))


def _adjacent_cases(rng):
    shift = np.array([1.0, 0.0, 0.0])
    corners = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1]], float)  # r = 0.866
    # r 0.505 about the box centre, 0.676 about the mean of the points
    skewed = np.array([[0, 0, 0], [0.1, 0.1, 0], [0.2, 0, 0.1], [1, 0, 0]])
    diamond = np.array([[0, 0.5, 0], [1, 0.5, 0], [0.5, 0, 0], [0.5, 1, 0]])  # r 0.5, half its box diagonal 0.707
    short, long = np.array([[-1.0, 0, 0], [0, 0, 0]]), np.array([[0.0, 0, 0], [2, 0, 0]])  # r 0.5 and 1, mean 0.75
    cases = [
        (corners, corners + 1.2 * shift, 0.1),  # d 0.2: below r, above tau
        (skewed, skewed + 1.06 * shift, 0.1),  # d 0.06: tau 0.0505 (box centre), 0.0676 (mean of the points)
        (diamond, diamond + 1.06 * shift, 0.1),  # d 0.06: tau 0.05, 0.0707 with the half diagonal
        (short, long + 0.06 * shift, 0.1),  # d 0.06 < tau 0.075, above A's own 0.05
        (short, long + 0.09 * shift, 0.1),  # d 0.09 > tau 0.075, below B's own 0.1 and the sum's 0.15
    ]
    for _ in range(40):
        a = rng.uniform(-0.5, 0.5, (60, 3)) * rng.uniform(0.2, 1.0, 3)
        gap = rng.choice([rng.uniform(0.0, 0.15), rng.uniform(0.15, 0.6)])
        b = a + np.array([a[:, 0].max() - a[:, 0].min() + gap, 0, 0]) * rng.uniform(0.8, 1.2)
        cases.append((a, b, float(rng.choice([0.05, 0.1, 0.3]))))
    return cases


# ------------------------------------------------------------------------------ 02: one message-passing round
def _round_reference(encoder, t, h, h0, edges):
    m = encoder.aggregate(encoder.message(t, h, h0, edges), edges, h.shape[0])
    return encoder.update(t, h, m, h0)


def _round_cases(rng):
    from ...nn.encoder import SlotGraphEncoder

    cases = []
    with torch.random.fork_rng(devices=[]):  # the encoders' seeded weights leave the student's RNG alone
        torch.manual_seed(int(rng.integers(1 << 30)))
        for k in range(6):
            encoder = SlotGraphEncoder(rounds=2, node_dim=8, graph_dim=8).eval()
            n = int(rng.integers(3, 9))
            pairs = rng.integers(0, n, (2, int(rng.integers(2, 12))))
            edges = torch.as_tensor(np.concatenate([pairs, pairs[::-1]], 1), dtype=torch.long)  # both directions
            h0, h = torch.randn(n, 8), torch.randn(n, 8)
            cases.append((encoder, k % 2, h, h0, edges))  # both rounds t, so f_msg[0] for f_msg[t] shows
    return cases


# ------------------------------------------------------------------------------ 03: the where factorisation
def _where_reference(p_continue, p_next):
    from ...nn.where import sequence_log_prob

    return sequence_log_prob(p_continue, p_next)


def _where_cases(rng):
    cases = [([0.3], []), ([0.8, 0.2], [0.5])]  # no pick at all; one pick
    for _ in range(20):
        k = int(rng.integers(1, 5))
        cases.append(
            (
                [float(c) for c in rng.uniform(0.5, 1.0, k).round(3)] + [round(float(rng.uniform(0.0, 0.5)), 3)],
                [float(c) for c in rng.uniform(0.05, 1.0, k).round(3)],
            )
        )
    return cases


# ------------------------------------------------------------------------------ 04: the mixture NLL
def _nll_reference(x, log_pi, mu, log_sigma):
    from ...nn.what import mixture_nll

    return mixture_nll(x, log_pi, mu, log_sigma)


def _nll_cases(rng):
    cases = []
    for _ in range(10):
        b, k, d = int(rng.integers(1, 5)), int(rng.integers(1, 6)), int(rng.integers(1, 9))
        g = torch.Generator().manual_seed(int(rng.integers(1 << 30)))
        log_pi = torch.log_softmax(torch.randn(b, k, generator=g), 1)
        args = (
            torch.randn(b, d, generator=g) * 2,
            log_pi,
            torch.randn(b, k, d, generator=g),
            torch.randn(b, k, d, generator=g).clamp(-2, 2),
        )
        cases.append(tuple(a.requires_grad_() for a in args))  # as in training, where l(X) is differentiated
    return cases


# ------------------------------------------------------------------------------ 05: one-to-one edges
def _assign_reference(p):
    from ...nn.how import one_to_one

    return sorted(one_to_one(p))


def _assign_cases(rng):
    cases = [
        (np.array([[0.9, 0.1], [0.8, 0.01]]),),  # the sum of p picks the diagonal, the sum of log p the other one
        (np.array([[0.1, 0.9, 0.1], [0.1, 0.1, 0.9], [0.9, 0.1, 0.1]]),),  # a cycle: (column, row) pairs differ
        (np.array([[0.9, 0.8, 0.1], [0.9, 0.1, 0.2]]),),  # both rows' best column is 0
    ]
    for _ in range(20):
        rows = int(rng.integers(1, 5))
        cases.append((rng.uniform(0.01, 1.0, (rows, rows + int(rng.integers(0, 3)))).round(3),))
    return cases


# ------------------------------------------------------------------------------ 06: rule 2's threshold
def _threshold_reference(num_targets, num_clique_slots):
    from ...generate.rules import edge_threshold

    return edge_threshold(num_targets, num_clique_slots)


def _threshold_cases(rng):
    return [(int(v), int(c)) for v, c in rng.integers(1, 9, (30, 2))]


# ------------------------------------------------------------------------------ 07: the assembly residual
def _residual_reference(points, point_part, t, s, match, d_o):
    from types import SimpleNamespace

    from ...assembly.objective import residuals

    return residuals(SimpleNamespace(points=points, point_part=point_part, d_o=d_o), t, s, match)[1]


def _residual_cases(rng):
    cases = []
    for _ in range(10):
        parts, n = int(rng.integers(2, 5)), int(rng.integers(6, 20))
        g = torch.Generator().manual_seed(int(rng.integers(1 << 30)))
        point_part = torch.as_tensor(rng.integers(0, parts, n), dtype=torch.long)
        cases.append(
            (
                torch.randn(n, 3, generator=g),
                point_part,
                torch.randn(parts, 3, generator=g).requires_grad_(),  # the optimizer's variables
                (torch.rand(parts, 3, generator=g) + 0.5).requires_grad_(),
                torch.as_tensor(rng.integers(0, n, n), dtype=torch.long),
                torch.rand(n, generator=g) * 0.1,
            )
        )
    return cases


EXERCISES = {
    e.id: e
    for e in [
        Exercise(
            "root-reachability",
            "00",
            "rooted(num_parts, contacts, grounded) -> bool: is every part reached from the ground through "
            "touching parts (Table 1's Root)? num_parts an int (parts 0 .. num_parts - 1), contacts a list of (i, j) "
            "int pairs of touching parts, i < j, grounded a list of the part ids standing on the ground",
            "The grounded parts are reached; so is every part that touches a reached part, in either order of a "
            "pair (i, j), again and again (a breadth- or depth-first search from all grounded parts at once). The "
            "shape is rooted when all parts 0 .. num_parts - 1 are reached: touching a grounded part directly is "
            "not required.",
            _rooted_reference,
            _rooted_cases,
            same_rooted,
        ),
        Exercise(
            "tau-adjacency",
            "01",
            "adjacent(points_a, points_b, theta) -> bool: are two parts adjacent (supp. A)? points_a (n, 3) and "
            "points_b (m, 3) numpy float arrays, each part's surface samples; theta a float, tau's factor",
            "Two parts are adjacent when their closest points are nearer than tau = theta * r, where r is the "
            "average of the two parts' bounding-sphere radii (each about its own box centre), not r alone.",
            _adjacent_reference,
            _adjacent_cases,
            same_bool,
        ),
        Exercise(
            "message-round",
            "02",
            "one_round(encoder, t, h, h0, edges) -> the node states after round t (Sec. 4.3), an (N, d) torch "
            "tensor. encoder a SlotGraphEncoder (its f_msg[t], f_update[t], norm[t]), t an int, h and h0 (N, d) "
            "float torch tensors (the current and initial node states), edges a (2, E) long tensor of (receiver, "
            "sender)",
            "A message on edge u <- v reads h[u], h[v], h0[u], h0[v] (in that order) through encoder.f_msg[t]; sum "
            "the messages at each receiver edges[0] (index_add_); the update reads h, the sum and h0 through "
            "encoder.f_update[t], then encoder.norm[t].",
            _round_reference,
            _round_cases,
            same_tensor(
                "training backpropagates through every round into f_msg and f_update, so a round must return "
                "a torch tensor carrying autograd"
            ),
        ),
        Exercise(
            "where-log-likelihood",
            "03",
            "log_p(p_continue, p_next) -> log p(V_target | G') (Sec. 5), a float. p_continue a list of floats, "
            "p_continue before each pick and, last, after the final pick; p_next a list of floats, p_next of each "
            "pick (one fewer)",
            "Each pick i contributes log p_continue[i] + log p_next[i]; the stop after the last pick contributes "
            "log(1 - p_continue[-1]). p_continue has one more entry than p_next.",
            _where_reference,
            _where_cases,
            same_number,
        ),
        Exercise(
            "mixture-nll",
            "04",
            "nll(x, log_pi, mu, log_sigma) -> l(X) per row (supp. B), a (B,) torch tensor. x (B, D) torch tensor of "
            "clique embeddings, log_pi (B, K) the mixture's log weights, mu and log_sigma (B, K, D) its means and log "
            "standard deviations, all torch tensors",
            "l(X) = -log sum_k pi_k N(x | mu_k, diag sigma_k^2): per component, log pi_k plus the diagonal Gaussian's "
            "log density (-0.5 z^2 - log sigma - 0.5 log 2 pi, summed over dimensions), then torch.logsumexp over k "
            "(not a sum or a max of per-component NLLs).",
            _nll_reference,
            _nll_cases,
            same_tensor(
                "the what module's triplet loss backpropagates through l(X) into the mixture and the embedding, "
                "so nll must return a torch tensor carrying autograd"
            ),
        ),
        Exercise(
            "one-to-one",
            "05",
            "assign(p) -> sorted list of (row, column) int pairs: MAP edges from a probability matrix. p an (R, C) "
            "numpy float array, rows the slots of V_target, columns those of C_target",
            "Each row (a slot of V_target) gets a different column (a slot of C_target) and the chosen pairs "
            "maximise the sum of log p; scipy.optimize.linear_sum_assignment minimises a cost.",
            _assign_reference,
            _assign_cases,
            same_assignment,
        ),
        Exercise(
            "rule2-threshold",
            "06",
            "threshold(num_targets, num_clique_slots) -> the weakest edge probability rule 2 keeps (supp. C), a "
            "float. num_targets |V_target| and num_clique_slots |C_target|, ints",
            "1 / (max(|V_target| + 1, |C_target|) + 0.5): mind the + 1 on |V_target|.",
            _threshold_reference,
            _threshold_cases,
            same_number,
        ),
        Exercise(
            "assembly-residual",
            "07",
            "residual(points, point_part, t, s, match, d_o) -> per point |T_i p - T_j q*| - d_o(p) (Sec. 6), an (N,) "
            "torch tensor. points (N, 3) float torch tensor of slot points in their parts' frames, point_part (N,) "
            "long (each point's part), t and s (P, 3) float (translations, scales), match (N,) long (the index of "
            "each point's matched point q* among the same points), d_o (N,) float",
            "Pose every point with its own part's scale and translation (T_i p = s_i * p + t_i, "
            "per axis), subtract the posed point it is matched to (match[k] is an index into the same points), take "
            "the length and subtract d_o.",
            _residual_reference,
            _residual_cases,
            same_tensor(
                "the assembly residual must be a torch tensor carrying autograd (a numpy residual breaks the "
                "optimizer's backward pass)"
            ),
        ),
        Exercise(
            "frechet-distance",
            "08",
            "fd(features_a, features_b) -> the Fréchet distance between Gaussians fitted to two feature sets "
            "(Table 1's FD), a float. features_a (N_a, D) and features_b (N_b, D) numpy float arrays, one row per "
            "shape",
            "Per set, the mean over rows and the covariance np.cov(x, rowvar=False) (rows are shapes, N - 1 in the "
            "denominator); then |mu_a - mu_b|^2 + Tr(S_a) + Tr(S_b) - 2 Tr((S_a S_b)^(1/2)), where the square root is "
            "the matrix one, scipy.linalg.sqrtm of the product (np.sqrt works element by element), real part kept. "
            "The result is FD itself, not its square root.",
            _fd_reference,
            _fd_cases,
            same_distance,
        ),
    ]
}
