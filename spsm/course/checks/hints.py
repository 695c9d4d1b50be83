"""Hints in three levels for every exercise of the course, given only when asked: ``spsm.course.hint(id, level)``.

Level 1 is the idea, level 2 the equation with the names of the arguments, level 3 the answer itself (a string the
student prints on purpose).  A failed check says what differs and how to ask (``ask_for_hint``); it never prints a
hint itself.
"""

from __future__ import annotations

import inspect
import numbers
from collections.abc import Callable

from ...errors import SpsmError

LEVELS = {1: "the idea", 2: "the equation, with the names of the arguments", 3: "the answer"}

# ------------------------------------------------------------------------------ function exercises
_ROOTED = """def rooted(num_parts, contacts, grounded):
    touching = {i: set() for i in range(num_parts)}
    for i, j in contacts:
        touching[i].add(j)
        touching[j].add(i)
    reached, todo = set(grounded), list(grounded)
    while todo:
        for k in touching[todo.pop()] - reached:
            reached.add(k)
            todo.append(k)
    return len(reached) == num_parts"""

_ADJACENT = """def adjacent(points_a, points_b, theta):
    radius = []
    for pts in (points_a, points_b):
        centre = (pts.min(0) + pts.max(0)) / 2
        radius.append(np.linalg.norm(pts - centre, axis=1).max())
    closest = np.linalg.norm(points_a[:, None] - points_b[None], axis=2).min()
    return bool(closest < theta * (radius[0] + radius[1]) / 2)"""

_ROUND = """def one_round(encoder, t, h, h0, edges):
    u, v = edges
    messages = encoder.f_msg[t](torch.cat([h[u], h[v], h0[u], h0[v]], 1))
    summed = torch.zeros_like(h).index_add_(0, u, messages)
    return encoder.norm[t](encoder.f_update[t](torch.cat([h, summed, h0], 1)))"""

_LOG_P = """def log_p(p_continue, p_next):
    picks = sum(np.log(c) + np.log(n) for c, n in zip(p_continue, p_next))
    return picks + np.log(1 - p_continue[-1])"""

_NLL = """def nll(x, log_pi, mu, log_sigma):
    z = (x[:, None, :] - mu) / torch.exp(log_sigma)
    log_normal = (-0.5 * z**2 - log_sigma - 0.5 * np.log(2 * np.pi)).sum(-1)
    return -torch.logsumexp(log_pi + log_normal, dim=1)"""

_ASSIGN = """from scipy.optimize import linear_sum_assignment

def assign(p):
    rows, cols = linear_sum_assignment(-np.log(np.clip(p, 1e-9, None)))
    return sorted((int(r), int(c)) for r, c in zip(rows, cols))"""

_THRESHOLD = """def threshold(num_targets, num_clique_slots):
    return 1 / (max(num_targets + 1, num_clique_slots) + 0.5)"""

_RESIDUAL = """def residual(points, point_part, t, s, match, d_o):
    posed = points * s[point_part] + t[point_part]
    return (posed - posed[match]).norm(dim=1) - d_o"""

_FD = """from scipy import linalg

def fd(features_a, features_b):
    mu_a, mu_b = features_a.mean(0), features_b.mean(0)
    s_a, s_b = np.cov(features_a, rowvar=False), np.cov(features_b, rowvar=False)
    root = np.real(linalg.sqrtm(s_a @ s_b))
    return float((mu_a - mu_b) @ (mu_a - mu_b) + np.trace(s_a + s_b - 2 * root))"""

HINTS: dict[str, tuple[str, str, str | Callable[[], str]]] = {
    "root-reachability": (
        "Start with every grounded part reached, then keep adding the parts that touch a reached part until none "
        "is new. A pair (i, j) joins both ways, and a part may be several contacts away from the ground.",
        "reached = set(grounded); while some pair (i, j) of contacts has one end in reached and the other not, add "
        "the other; return len(reached) == num_parts (a breadth- or depth-first search from all grounded parts).",
        _ROOTED,
    ),
    "tau-adjacency": (
        "Two parts are adjacent when their closest points are nearer than tau = theta * r_AB, r_AB the mean of the "
        "two parts' radii, each about its own box centre.",
        "r = max |p - c| over a part's points, c = (points.min(0) + points.max(0)) / 2; r_AB = (r_A + r_B) / 2; "
        "return min over pairs |a - b| < theta * r_AB, with a in points_a and b in points_b.",
        _ADJACENT,
    ),
    "message-round": (
        "A round sends one message along every directed edge, sums the messages each node receives, then updates "
        "every node from its state, its sum and its initial state.",
        "with (u, v) = edges: message = encoder.f_msg[t]([h[u], h[v], h0[u], h0[v]]); m = the sum of the messages "
        "at each receiver u (index_add_ into zeros); the new h = encoder.norm[t](encoder.f_update[t]([h, m, h0])).",
        _ROUND,
    ),
    "where-log-likelihood": (
        "The likelihood is a product of factors, one per pick and one for the stop: take logs and add them.",
        "log p = sum_i (log p_continue[i] + log p_next[i]) + log(1 - p_continue[-1]); p_continue has one more entry "
        "than p_next.",
        _LOG_P,
    ),
    "mixture-nll": (
        "The NLL of a mixture is minus the log of a sum of weighted densities: add log weights to log densities, "
        "then combine the components with a log-sum-exp.",
        "z = (x - mu_k) / exp(log_sigma_k); log N_k = sum over dimensions of (-0.5 z^2 - log_sigma_k - 0.5 log 2 pi); "
        "l(X) = -logsumexp_k(log_pi_k + log N_k), per row of x.",
        _NLL,
    ),
    "one-to-one": (
        "Each row gets a different column, and the product of the chosen probabilities is the largest: an "
        "assignment problem on -log p.",
        "scipy.optimize.linear_sum_assignment(cost) minimises the sum of cost[r, c] over a one-to-one choice; with "
        "cost = -log p it maximises the sum of log p. Return the (row, column) pairs, sorted.",
        _ASSIGN,
    ),
    "rule2-threshold": (
        "Rule 2 keeps an edge whose probability beats a uniform guess over the slots that could take it, with a "
        "little slack.",
        "threshold = 1 / (max(num_targets + 1, num_clique_slots) + 0.5).",
        _THRESHOLD,
    ),
    "assembly-residual": (
        "Pose every slot point with its own part's scale and translation, then measure how far it is from its posed "
        "partner, less the distance the original shape had there.",
        "posed = points * s[point_part] + t[point_part]; residual = |posed - posed[match]| (per row) - d_o.",
        _RESIDUAL,
    ),
    "frechet-distance": (
        "Fit a Gaussian (mean, covariance) to each feature set and take the Fréchet distance between the two "
        "Gaussians; the square root in it is a matrix square root.",
        "mu = x.mean(0), S = np.cov(x, rowvar=False) per set; FD = |mu_a - mu_b|^2 + Tr(S_a + S_b - 2 (S_a S_b)^(1/2)) "
        "with scipy.linalg.sqrtm and its real part; FD itself, not its square root.",
        _FD,
    ),
}


def _answer_key(name: str) -> Callable[[], str]:
    """The answer key's source of ``name`` (``answers.py``), read when asked for."""

    def source() -> str:
        from . import answers

        return inspect.getsource(getattr(answers, name)).rstrip()

    return source


HINTS |= {
    # ------------------------------------------------------------------------------ module exercises
    "encoder-module": (
        "One round: a message per directed edge from both ends' current and initial states, the messages summed at "
        "each receiver, the node updated from its state, its sum and its initial state. forward alternates part "
        "and contact edges and reads out the initial state and every second round through a gate.",
        "message: self.f_msg[t] on cat([h[u], h[v], h0[u], h0[v]], 1) with (u, v) = edges. aggregate: index_add "
        "of the messages at edges[0]. update: self.norm[t](self.f_update[t](cat([h, m, h0], 1))). gated: "
        "self.f_project[k](h) * sigmoid(self.f_gate[k](h)). readout: index_add of z (times the mask) by graph. "
        "forward: h0 = f_init(x); round t over part_edges for even t, contact_edges for odd t; keep h0 and the "
        "state after every second round; f_node on their concatenation; f_graph on the concatenated readouts.",
        _answer_key("MyEncoder"),
    ),
    "where-module": (
        "f_continue reads the graph and the chosen slots; f_next reads a slot and the chosen slots of its graph. A "
        "factor of the likelihood is the stop (1 - p_continue) or a pick (p_continue times p_next of the target), "
        "and its NLL is minus its log, from the logits.",
        "heads: cont = f_continue(cat([graph_feat, chosen_feat], 1)) per graph, nxt = f_next(cat([node_feat, "
        "chosen_feat[node_graph]], 1)) per slot, last dimension squeezed. factor_nll: the stop is "
        "-log(1 - sigmoid(cont)) = softplus(cont); a pick is softplus(-cont) - log_softmax(next_logits)[target].",
        _answer_key("MyWhere"),
    ),
    "what-module": (
        "The MDN's output is split into mixture weights, means and log sigmas; the NLL of a clique is that of a "
        "Gaussian mixture; the triplet loss pushes the target's NLL below every other clique's by a margin, counting "
        "only the pairs that still have a loss (semi-hard) and never the target's own clique.",
        "mixture_head: out = self.mdn(cat([g, g_target], 1)); log pi = log_softmax(out[:, :K]), mu = the next K * D "
        "columns as (B, K, D), log sigma = the rest as (B, K, D) clamped to [-3, 3]. nll: -logsumexp_k(log pi_k + "
        "log N(x | mu_k, sigma_k^2)). negatives_loss: losses = max(margin + nll_pos[:, None] - nll_neg, 0); "
        "use='all': the mean over the pairs with losses > 0 and not same; use='mean': over every pair not same.",
        _answer_key("MyWhat"),
    ),
    "how-module": (
        "f_edge scores one (target slot, clique slot) pair from their two features; the loss is a binary "
        "cross-entropy per pair, each case weighing the same; MAP edges are the one-to-one choice with the largest "
        "product of probabilities.",
        "edge_logits: self.f_edge(cat([h_target, h_clique], 1)), last dimension squeezed. edge_loss: "
        "binary_cross_entropy_with_logits(logits, labels) per pair, the mean within each case (case == c), then the "
        "mean over the num_cases cases. assign: linear_sum_assignment on -log p.",
        _answer_key("MyHow"),
    ),
    # ------------------------------------------------------------------------------ step exercises
    "where-training-step": (
        "One step: compute the loss, clear the old gradient, backpropagate, limit the gradient's total norm, "
        "let the optimiser move the weights, and hand back the loss as a number.",
        "zero the old gradient, backpropagate the loss, clip the gradient's total norm to 5.0 "
        "(torch.nn.utils.clip_grad_norm_) before the optimiser's step, return loss.item().",
        _answer_key("train_step"),
    ),
    "generation-step": (
        "Where: pick free slots one by one, the best logit first, while p_continue stays at or above one half. What: "
        "try the bank entries whose NLL is within the margin of the best, best first. How: keep the first entry "
        "whose one-to-one edges are all strong enough (rule 2); none kept ends the attempt (rule 3).",
        "Rule 1: p_continue < 0.5 before any pick ends the attempt (rules.WHERE_STOP); after a pick, p_continue < "
        "0.5 stops picking. Never pick a chosen slot. Window: nll <= nll.min() + 60 (rules.within_margin), in NLL "
        "order, ties in bank order. Skip an entry with fewer slots than |V_target|; a 1x1 join has p = [[1]]; else "
        "p = tools.how(graph, v, entry) and pairs = one_to_one(p); keep it when every chosen p reaches "
        "1 / (max(|V_target| + 1, |C|) + 0.5); none kept: rules.ALL_CANDIDATES_REJECTED.",
        _answer_key("generation_step"),
    ),
    "attempt-loop": (
        "Start a graph from a random part of the bank, then let the step add parts until no slot is left open or "
        "the step ends the attempt; too many parts ends it too; a complete graph is then judged by the OCSVM.",
        "the start is the rng's first draw, rng.integers(tools.bank_size); a step's edges pair a target slot of G' "
        "with a slot index of the new clique; rule 4 rejects more than tools.max_parts parts, checked after each "
        "part is added; a complete graph is an outlier when its score is below 0, and unseen when there is no "
        "score.",
        _answer_key("attempt"),
    ),
    "assembly-loop": (
        "Two optimisers, one for the translations and one for the scales; at every iteration the matches are found "
        "again, the loss is the objective plus the scale prior, and only the phase's optimiser steps; the scales "
        "never go below their minimum.",
        "opt_t = Adam([t]), opt_s = Adam([s]) at config.learning_rate; for it in range(total_iterations(config)): "
        "matches = reference_matches(graph, t, s); loss = reference_objective(graph, t, s, matches) + "
        "scale_prior(s, config.scale_prior_weight).sum(); the optimiser phase(it, config) names: zero_grad, "
        "backward, step; then s.clamp_(min=config.min_scale) under torch.no_grad().",
        _answer_key("optimize"),
    ),
}


def ask_for_hint(exercise_id: str) -> str:
    """The end of a failed check's sentence: how to ask for a hint."""
    return f" — spsm.course.hint({exercise_id!r}, 1) gives a hint"


def hint(exercise_id: str, level: int = 1) -> str:
    """The hint of ``level`` (1 the idea, 2 the equation, 3 the answer) for exercise ``exercise_id``, as a string:
    ``print(spsm.course.hint("where-module", 2))``."""
    if not isinstance(exercise_id, str) or exercise_id not in HINTS:
        known = ", ".join(HINTS)
        raise SpsmError(f"no hints for exercise {exercise_id!r}; the exercises are: {known}.")
    if isinstance(level, bool) or not isinstance(level, numbers.Integral) or int(level) not in LEVELS:
        raise SpsmError(f"a hint's level is 1 (the idea), 2 (the equation) or 3 (the answer), got {level!r}.")
    text = HINTS[exercise_id][int(level) - 1]
    text = text() if callable(text) else text
    return f"{exercise_id}, hint {int(level)} of 3 ({LEVELS[int(level)]}):\n{text}"
