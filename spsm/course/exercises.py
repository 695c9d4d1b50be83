"""The course's build-it-yourself exercises: each compares a student's function with spsm's own.

``check(exercise_id, answer)`` runs the student's function and the package's on the same seeded
random cases and says what differs: the inputs of the first case where they disagree, both answers,
or the exception the student's function raised.  ``answer=None`` prints the hint and returns False,
so an unanswered exercise never stops a notebook.  Every reference below is the package's own code,
so an exercise and the lesson's ``show_source`` listing are the same lines.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import torch

from ..errors import SpsmError


@dataclass(frozen=True)
class Exercise:
    id: str
    notebook: str
    task: str  # what to write, one sentence
    hint: str
    reference: Callable  # spsm's own answer, same signature as the student's
    cases: Callable[[np.random.Generator], list]  # seeded argument tuples
    tolerance: float = 1e-5


# ------------------------------------------------------------------------------ 01: tau = theta * r
def _adjacent_reference(points_a, points_b, theta):
    from scipy.spatial import cKDTree

    from ..geometry import bounding_sphere_radius
    from ..slots.adjacency import pair_radius, smallest_distances
    from ..slots.symmetry import PartCloud

    clouds, bounds = [], []
    for pts in (np.asarray(points_a, float), np.asarray(points_b, float)):
        box = np.stack([pts.min(0), pts.max(0)])
        centre = box.mean(0)
        clouds.append(PartCloud(pts, cKDTree(pts), centre, box[1] - box[0], bounding_sphere_radius(pts, centre), pts))
        bounds.append(box)
    d = smallest_distances(clouds, bounds, theta).get((0, 1))
    return d is not None and d < theta * pair_radius(clouds[0], clouds[1])


def _adjacent_cases(rng):
    cases = []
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
    from ..nn.encoder import SlotGraphEncoder

    torch.manual_seed(int(rng.integers(1 << 30)))
    cases = []
    for _ in range(5):
        encoder = SlotGraphEncoder(rounds=2, node_dim=8, graph_dim=8).eval()
        n = int(rng.integers(3, 9))
        pairs = rng.integers(0, n, (2, int(rng.integers(2, 12))))
        edges = torch.as_tensor(np.concatenate([pairs, pairs[::-1]], 1), dtype=torch.long)  # both directions
        h0, h = torch.randn(n, 8), torch.randn(n, 8)
        cases.append((encoder, int(rng.integers(0, 2)), h, h0, edges))
    return cases


# ------------------------------------------------------------------------------ 03: the where factorisation
def _where_reference(p_continue, p_next):
    from ..nn.where import sequence_log_prob

    return sequence_log_prob(p_continue, p_next)


def _where_cases(rng):
    cases = []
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
    from ..nn.what import mixture_nll

    return mixture_nll(x, log_pi, mu, log_sigma)


def _nll_cases(rng):
    cases = []
    for _ in range(10):
        b, k, d = int(rng.integers(1, 5)), int(rng.integers(1, 6)), int(rng.integers(1, 9))
        g = torch.Generator().manual_seed(int(rng.integers(1 << 30)))
        log_pi = torch.log_softmax(torch.randn(b, k, generator=g), 1)
        cases.append(
            (
                torch.randn(b, d, generator=g) * 2,
                log_pi,
                torch.randn(b, k, d, generator=g),
                torch.randn(b, k, d, generator=g).clamp(-2, 2),
            )
        )
    return cases


# ------------------------------------------------------------------------------ 05: one-to-one edges
def _assign_reference(p):
    from ..nn.how import one_to_one

    return sorted(one_to_one(p))


def _assign_cases(rng):
    cases = []
    for _ in range(20):
        rows = int(rng.integers(1, 5))
        cases.append((rng.uniform(0.01, 1.0, (rows, rows + int(rng.integers(0, 3)))).round(3),))
    return cases


# ------------------------------------------------------------------------------ 06: rule 2's threshold
def _threshold_reference(num_targets, num_clique_slots):
    from ..generate.rules import edge_threshold

    return edge_threshold(num_targets, num_clique_slots)


def _threshold_cases(rng):
    return [(int(v), int(c)) for v, c in rng.integers(1, 9, (30, 2))]


# ------------------------------------------------------------------------------ 07: the assembly residual
def _residual_reference(points, point_part, t, s, match, d_o):
    from types import SimpleNamespace

    from ..assembly.objective import residuals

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
                torch.randn(parts, 3, generator=g),
                torch.rand(parts, 3, generator=g) + 0.5,
                torch.as_tensor(rng.integers(0, n, n), dtype=torch.long),
                torch.rand(n, generator=g) * 0.1,
            )
        )
    return cases


EXERCISES = {
    e.id: e
    for e in [
        Exercise(
            "tau-adjacency",
            "01",
            "adjacent(points_a, points_b, theta) -> bool: are two parts adjacent (supp. A)?",
            "Two parts are adjacent when their closest points are nearer than tau = theta * r, where r is the "
            "average of the two parts' bounding-sphere radii (each about its own box centre), not r alone.",
            _adjacent_reference,
            _adjacent_cases,
        ),
        Exercise(
            "message-round",
            "02",
            "one_round(encoder, t, h, h0, edges) -> the node states after round t (Sec. 4.3)",
            "A message on edge u <- v reads h[u], h[v], h0[u], h0[v] (in that order) through encoder.f_msg[t]; sum "
            "the messages at each receiver edges[0] (index_add_); the update reads h, the sum and h0 through "
            "encoder.f_update[t], then encoder.norm[t].",
            _round_reference,
            _round_cases,
        ),
        Exercise(
            "where-log-likelihood",
            "03",
            "log_p(p_continue, p_next) -> log p(V_target | G') (Sec. 5)",
            "Each pick i contributes log p_continue[i] + log p_next[i]; the stop after the last pick contributes "
            "log(1 - p_continue[-1]). p_continue has one more entry than p_next.",
            _where_reference,
            _where_cases,
        ),
        Exercise(
            "mixture-nll",
            "04",
            "nll(x, log_pi, mu, log_sigma) -> l(X) per row (supp. B)",
            "l(X) = -log sum_k pi_k N(x | mu_k, diag sigma_k^2): per component, log pi_k plus the diagonal Gaussian's "
            "log density (-0.5 z^2 - log sigma - 0.5 log 2 pi, summed over dimensions), then torch.logsumexp over k "
            "(not a sum or a max of per-component NLLs).",
            _nll_reference,
            _nll_cases,
        ),
        Exercise(
            "one-to-one",
            "05",
            "assign(p) -> sorted list of (row, column): MAP edges from a probability matrix",
            "Each row (a slot of V_target) gets a different column (a slot of C_target) and the chosen pairs "
            "maximise the sum of log p; scipy.optimize.linear_sum_assignment minimises a cost.",
            _assign_reference,
            _assign_cases,
        ),
        Exercise(
            "rule2-threshold",
            "06",
            "threshold(num_targets, num_clique_slots) -> the weakest edge rule 2 keeps (supp. C)",
            "1 / (max(|V_target| + 1, |C_target|) + 0.5): mind the + 1 on |V_target|.",
            _threshold_reference,
            _threshold_cases,
        ),
        Exercise(
            "assembly-residual",
            "07",
            "residual(points, point_part, t, s, match, d_o) -> per point |T_i p - T_j q*| - d_o(p) (Sec. 6)",
            "Pose every point with its own part's scale and translation (T_i p = s_i * p + t_i, "
            "per axis), subtract the posed point it is matched to (match[k] is an index into the same points), take "
            "the length and subtract d_o.",
            _residual_reference,
            _residual_cases,
        ),
    ]
}


def _describe(value) -> str:
    if isinstance(value, torch.nn.Module):
        return f"<{type(value).__name__}>"
    if isinstance(value, torch.Tensor):
        value = value.detach().numpy()
    if isinstance(value, np.ndarray):
        if value.size > 12:  # big inputs by shape and first row: the case is seeded anyway
            return f"array{value.shape} starting {np.array2string(value.reshape(-1)[:4], precision=3)}"
        return np.array2string(value, precision=4, suppress_small=True)
    return repr(value)


def _difference(got, want, tolerance: float) -> str | None:
    """None when the answers agree, else why not."""
    if isinstance(want, (torch.Tensor, np.ndarray)):
        got_a = got.detach().numpy() if isinstance(got, torch.Tensor) else np.asarray(got, dtype=float)
        want_a = want.detach().numpy() if isinstance(want, torch.Tensor) else np.asarray(want)
        if got_a.shape != want_a.shape:
            return f"shape {got_a.shape}, expected {want_a.shape}"
        worst = float(np.max(np.abs(got_a - want_a))) if want_a.size else 0.0
        return (
            None if worst <= tolerance * (1 + float(np.max(np.abs(want_a), initial=0))) else f"off by up to {worst:.3g}"
        )
    if isinstance(want, (bool, np.bool_)):
        return None if bool(got) == bool(want) and isinstance(got, (bool, np.bool_)) else "a different yes / no"
    if isinstance(want, float):
        try:
            return (
                None
                if abs(float(got) - want) <= tolerance * (1 + abs(want))
                else f"off by {abs(float(got) - want):.3g}"
            )
        except (TypeError, ValueError):
            return f"not a number: {type(got).__name__}"
    return None if got == want else "a different answer"


def exercise(exercise_id: str) -> Exercise:
    if exercise_id not in EXERCISES:
        raise SpsmError(f"unknown exercise {exercise_id!r}; the exercises are: {', '.join(EXERCISES)}.")
    return EXERCISES[exercise_id]


def check(exercise_id: str, answer, seed: int = 0, verbose: bool = True) -> bool:
    """Compare ``answer`` (the student's function) with spsm's on seeded random cases; True if all agree."""
    ex = exercise(exercise_id)
    say = print if verbose else (lambda *a: None)
    if answer is None:
        say(f"{exercise_id} — not answered yet. Task: {ex.task}\nHint: {ex.hint}")
        return False
    if not callable(answer):
        raise SpsmError(f"check({exercise_id!r}, ...) takes your function, got a {type(answer).__name__}.")
    cases = ex.cases(np.random.default_rng(seed))
    for k, args in enumerate(cases):
        want = ex.reference(*args)
        try:
            got = answer(*args)
        except Exception as exc:  # the student's code: report it, never raise
            say(
                f"{exercise_id} — case {k + 1} of {len(cases)}: your function raised "
                f"{type(exc).__name__}: {exc}\ninputs: {', '.join(_describe(a) for a in args)}\nHint: {ex.hint}"
            )
            return False
        why = _difference(got, want, ex.tolerance)
        if why is not None:
            say(
                f"{exercise_id} — case {k + 1} of {len(cases)} differs ({why}).\n"
                f"inputs: {', '.join(_describe(a) for a in args)}\nyours:  {_describe(got)}\nspsm's: {_describe(want)}"
                f"\nHint: {ex.hint}"
            )
            return False
    say(f"{exercise_id} — all {len(cases)} cases agree with spsm.")
    return True
