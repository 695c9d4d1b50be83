"""Every exercise accepts correct answers written independently of spsm, in the containers a student may use,
and rejects the usual slips; ``check`` answers any answer with True or False and one sentence, never a traceback."""

import copy
import inspect
import itertools
import json
import math
import re

import numpy as np
import pytest
import torch
from scipy import linalg
from scipy.optimize import linear_sum_assignment
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import breadth_first_order

from spsm.course import EXERCISES, case, check, exercises, show_source
from spsm.course.checks.values import describe as _describe
from spsm.data.locate import packaged_notebooks
from spsm.errors import SpsmError


# -- correct answers, written from the paper's text, not from the package --------------------------
def rooted(num_parts, contacts, grounded):  # a Python bool, breadth-first from every grounded part
    touching = {i: set() for i in range(num_parts)}
    for i, j in contacts:
        touching[i].add(j)
        touching[j].add(i)
    reached, todo = set(grounded), list(grounded)
    while todo:
        for k in touching[todo.pop(0)] - reached:
            reached.add(k)
            todo.append(k)
    return len(reached) == num_parts


def rooted_scipy(num_parts, contacts, grounded):  # a numpy bool: one ground node joined to the grounded parts
    ground = num_parts
    edges = list(contacts) + [(g, ground) for g in grounded]
    rows = [i for i, _ in edges] + [j for _, j in edges]
    cols = [j for _, j in edges] + [i for i, _ in edges]
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(num_parts + 1, num_parts + 1)).tocsr()
    return np.bool_(len(breadth_first_order(graph, ground, directed=False, return_predecessors=False)) == ground + 1)


def rooted_union_find(num_parts, contacts, grounded):  # a 0-d torch bool: union-find with the ground as a part
    parent = list(range(num_parts + 1))

    def top(x):
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    for i, j in list(contacts) + [(g, num_parts) for g in grounded]:
        parent[top(i)] = top(j)
    return torch.tensor([top(i) == top(num_parts) for i in range(num_parts)]).all()


def fd(features_a, features_b):  # a Python float, scipy's matrix square root
    mu_a, mu_b = features_a.mean(0), features_b.mean(0)
    s_a, s_b = np.cov(features_a.T), np.cov(features_b.T)
    return float(((mu_a - mu_b) ** 2).sum() + np.trace(s_a + s_b - 2 * np.real(linalg.sqrtm(s_a @ s_b))))


def fd_torch(features_a, features_b):  # a 0-d tensor: Tr (S_a S_b)^(1/2) = Tr (S_a^(1/2) S_b S_a^(1/2))^(1/2)
    a, b = torch.as_tensor(features_a, dtype=torch.float64), torch.as_tensor(features_b, dtype=torch.float64)
    s_a, s_b = torch.cov(a.T), torch.cov(b.T)
    w, v = torch.linalg.eigh(s_a)
    root_a = v @ torch.diag(w.clamp_min(0).sqrt()) @ v.T
    middle = torch.linalg.eigvalsh(root_a @ s_b @ root_a).clamp_min(0).sqrt().sum()
    return (a.mean(0) - b.mean(0)).square().sum() + s_a.trace() + s_b.trace() - 2 * middle


def fd_numpy(features_a, features_b):  # a numpy float: the eigenvalues of S_a S_b, covariances by hand
    def stats(x):
        centred = x - x.mean(0)
        return x.mean(0), centred.T @ centred / (len(x) - 1)

    (mu_a, s_a), (mu_b, s_b) = stats(features_a), stats(features_b)
    root_trace = np.sqrt(np.clip(np.linalg.eigvals(s_a @ s_b).real, 0, None)).sum()
    return np.float64(np.dot(mu_a - mu_b, mu_a - mu_b) + np.trace(s_a) + np.trace(s_b) - 2 * root_trace)


def adjacent(points_a, points_b, theta):
    radius = []
    for pts in (points_a, points_b):
        centre = (pts.min(0) + pts.max(0)) / 2
        radius.append(np.linalg.norm(pts - centre, axis=1).max())
    gaps = np.linalg.norm(points_a[:, None] - points_b[None], axis=2)
    return bool(gaps.min() < theta * (radius[0] + radius[1]) / 2)


def adjacent_torch(points_a, points_b, theta):  # a 0-d torch bool
    a, b = torch.as_tensor(points_a), torch.as_tensor(points_b)
    r = [(p - (p.amin(0) + p.amax(0)) / 2).norm(dim=1).max() for p in (a, b)]
    return torch.cdist(a, b).min() < theta * (r[0] + r[1]) / 2


def one_round(encoder, t, h, h0, edges):
    u, v = edges
    messages = encoder.f_msg[t](torch.cat([h[u], h[v], h0[u], h0[v]], 1))
    summed = torch.zeros_like(h).index_add_(0, u, messages)
    return encoder.norm[t](encoder.f_update[t](torch.cat([h, summed, h0], 1)))


def one_round_by_node(encoder, t, h, h0, edges):  # a loop over receivers, in float64
    rows, n = [], h.shape[1]
    for x in range(h.shape[0]):
        senders = edges[1][edges[0] == x]
        own = torch.cat([h[x], h0[x]]).expand(len(senders), -1)
        pair = torch.cat([own[:, :n], h[senders], own[:, n:], h0[senders]], 1)
        rows.append(encoder.f_msg[t](pair).sum(0) if len(senders) else torch.zeros(h.shape[1]))
    out = encoder.norm[t](encoder.f_update[t](torch.cat([h, torch.stack(rows), h0], 1)))
    return out.double()


def log_p(p_continue, p_next):  # a Python or numpy float
    return sum(np.log(c * n) for c, n in zip(p_continue, p_next)) + np.log(1 - p_continue[-1])


def log_p_torch(p_continue, p_next):  # a 0-d tensor
    c, n = torch.tensor(p_continue, dtype=torch.float64), torch.tensor(p_next, dtype=torch.float64)
    return c[:-1].log().sum() + n.log().sum() + torch.log1p(-c[-1])


def nll(x, log_pi, mu, log_sigma):
    sigma = log_sigma.exp()
    density = torch.exp(-0.5 * ((x[:, None] - mu) / sigma) ** 2) / (sigma * np.sqrt(2 * np.pi))
    return -torch.log((log_pi.exp() * density.prod(-1)).sum(1))


def nll_double(x, log_pi, mu, log_sigma):  # log densities in float64, torch.distributions
    normal = torch.distributions.Normal(mu.double(), log_sigma.double().exp())
    return -(log_pi.double() + normal.log_prob(x.double()[:, None]).sum(-1)).logsumexp(1)


def assign(p):  # a sorted list of tuples, every permutation tried
    best, best_pairs = -np.inf, None
    for cols in itertools.permutations(range(p.shape[1]), p.shape[0]):
        score = sum(np.log(p[r, c]) for r, c in enumerate(cols))
        if score > best:
            best, best_pairs = score, sorted(enumerate(cols))
    return best_pairs


def assign_array(p):  # an (n, 2) array
    return np.array(assign(p))


def assign_lists(p):  # a list of lists, last row first
    return [list(pair) for pair in reversed(assign(p))]


def threshold(num_targets, num_clique_slots):
    return 1 / (max(num_targets + 1, num_clique_slots) + 0.5)


def threshold_numpy(num_targets, num_clique_slots):
    return np.reciprocal(np.maximum(num_targets + 1.0, num_clique_slots) + 0.5)


def threshold_torch(num_targets, num_clique_slots):
    return 1 / (torch.tensor([num_targets + 1, num_clique_slots]).max() + 0.5)


def residual(points, point_part, t, s, match, d_o):
    posed = points * s[point_part] + t[point_part]
    return (posed - posed[match]).norm(dim=1) - d_o


def residual_double(points, point_part, t, s, match, d_o):
    posed = torch.addcmul(t.double()[point_part], points.double(), s.double()[point_part])
    return torch.linalg.vector_norm(posed - posed.index_select(0, match), dim=1) - d_o.double()


CORRECT = {
    "root-reachability": [rooted, rooted_scipy, rooted_union_find],
    "tau-adjacency": [adjacent, adjacent_torch, lambda a, b, theta: np.bool_(adjacent(a, b, theta))],
    "message-round": [one_round, one_round_by_node],
    "where-log-likelihood": [log_p, log_p_torch, lambda c, n: float(log_p(c, n))],
    "mixture-nll": [nll, nll_double],
    "one-to-one": [assign, assign_array, assign_lists, lambda p: tuple(assign(p))],
    "rule2-threshold": [threshold, threshold_numpy, threshold_torch],
    "assembly-residual": [residual, residual_double],
    "frechet-distance": [fd, fd_torch, fd_numpy],
}


# -- plausible wrong answers ------------------------------------------------------------------------
def _box_radius(pts):
    return np.linalg.norm(pts - (pts.min(0) + pts.max(0)) / 2, axis=1).max()


def _closest(points_a, points_b):
    return np.linalg.norm(points_a[:, None] - points_b[None], axis=2).min()


def _adjacent_with(radius=_box_radius, pair=lambda ra, rb: (ra + rb) / 2, distance=_closest):
    """adjacent() with one of its parts written another way."""

    def answer(points_a, points_b, theta):
        return bool(distance(points_a, points_b) < theta * pair(radius(points_a), radius(points_b)))

    return answer


def _one_round(message_order=(0, 1), receivers=0, mean=False, norm=True, h0=True, t_fixed=None):
    def answer(encoder, t, h, h0_, edges):
        t = t if t_fixed is None else t_fixed
        h0_ = h0_ if h0 else h
        a, b = edges[message_order[0]], edges[message_order[1]]
        messages = encoder.f_msg[t](torch.cat([h[a], h[b], h0_[a], h0_[b]], 1))
        at = edges[receivers]
        summed = torch.zeros_like(h).index_add_(0, at, messages)
        if mean:
            summed = summed / torch.bincount(at, minlength=h.shape[0]).clamp_min(1)[:, None]
        out = encoder.f_update[t](torch.cat([h, summed, h0_], 1))
        return encoder.norm[t](out) if norm else out

    return answer


def _log_n(x, mu, log_sigma, sigma=None):
    sigma = log_sigma.exp() if sigma is None else sigma
    z = (x[:, None] - mu) / sigma
    return -0.5 * (z**2).sum(-1) - sigma.log().sum(-1) - 0.5 * x.shape[-1] * math.log(2 * math.pi)


def _lsa(cost, swap=False, **kw):
    rows, cols = linear_sum_assignment(cost, **kw)
    return sorted((int(c), int(r)) if swap else (int(r), int(c)) for r, c in zip(rows, cols))


def _reached_by(num_parts, contacts, grounded, both_ways=True, rounds=None, start_from_neighbours=False):
    """The parts a search from the ground reaches, with one of its steps written another way."""
    reached = set() if start_from_neighbours else set(grounded)
    frontier, k = set(grounded), 0
    while frontier and (rounds is None or k < rounds):
        new = {j for i, j in contacts if i in frontier}
        if both_ways:
            new |= {i for i, j in contacts if j in frontier}
        frontier, k = new - reached, k + 1
        reached |= new
    return reached


def _rooted_with(**slip):
    return lambda n, contacts, grounded: len(_reached_by(n, contacts, grounded, **slip)) == n


def _fd_with(root=lambda s_a, s_b: np.real(linalg.sqrtm(s_a @ s_b)), ddof=1, means_only=False, then=lambda v: v):
    """fd() with one of its parts written another way."""

    def answer(features_a, features_b):
        mu_a, mu_b = features_a.mean(0), features_b.mean(0)
        s_a, s_b = np.cov(features_a, rowvar=False, ddof=ddof), np.cov(features_b, rowvar=False, ddof=ddof)
        value = (mu_a - mu_b) @ (mu_a - mu_b)
        if not means_only:
            value += np.trace(s_a) + np.trace(s_b) - 2 * np.trace(root(s_a, s_b))
        return then(float(value))

    return answer


WRONG = {
    "root-reachability": {
        "some part on the ground is enough": lambda n, contacts, grounded: len(grounded) > 0,
        "direct contacts with a grounded part only": _rooted_with(rounds=1),
        "contacts followed one way, from i to j": _rooted_with(both_ways=False),
        "every part touches something or the ground": lambda n, contacts, grounded: (
            {i for pair in contacts for i in pair} | set(grounded) == set(range(n))
        ),
        "the grounded parts themselves not counted": _rooted_with(start_from_neighbours=True),
        "one connected contact graph, ground ignored": lambda n, contacts, grounded: (
            len(_reached_by(n, contacts, [0])) == n
        ),
    },
    "tau-adjacency": {
        "tau taken as r (theta forgotten)": lambda a, b, theta: adjacent(a, b, 1.0),
        "radius about the mean of the points": _adjacent_with(lambda p: np.linalg.norm(p - p.mean(0), axis=1).max()),
        "radius as half the box diagonal": _adjacent_with(lambda p: np.linalg.norm(p.max(0) - p.min(0)) / 2),
        "the radii summed, not averaged": _adjacent_with(pair=lambda ra, rb: ra + rb),
        "the larger radius": _adjacent_with(pair=max),
        "the first part's radius only": _adjacent_with(pair=lambda ra, rb: ra),
        "distance between the box centres": _adjacent_with(
            distance=lambda a, b: np.linalg.norm((a.min(0) + a.max(0) - b.min(0) - b.max(0)) / 2)
        ),
    },
    "message-round": {
        "h0 dropped for h": _one_round(h0=False),
        "h[v] before h[u] in the message": _one_round(message_order=(1, 0)),
        "summed at the senders edges[1]": _one_round(receivers=1),
        "the mean of the messages": _one_round(mean=True),
        "norm[t] forgotten": _one_round(norm=False),
        "f_msg[0] in every round": _one_round(t_fixed=0),
    },
    "where-log-likelihood": {
        "the stop factor forgotten": lambda c, n: sum(np.log(x * y) for x, y in zip(c, n)),
        "log(p_continue[-1]) for the stop": lambda c, n: sum(np.log(x * y) for x, y in zip(c, n)) + np.log(c[-1]),
        "the probabilities summed, not their logs": lambda c, n: sum(x + y for x, y in zip(c, n)) + (1 - c[-1]),
        "the probability, not its log": lambda c, n: np.prod([x * y for x, y in zip(c, n)]) * (1 - c[-1]),
        "log(1 - p) of the first entry": lambda c, n: sum(np.log(x * y) for x, y in zip(c, n)) + np.log(1 - c[0]),
    },
    "mixture-nll": {
        "E_k[log N], no log-sum-exp": lambda x, lp, mu, ls: -(lp.exp() * _log_n(x, mu, ls)).sum(1),
        "max over k instead of logsumexp": lambda x, lp, mu, ls: -(lp + _log_n(x, mu, ls)).max(1).values,
        "sum of the per-component NLLs": lambda x, lp, mu, ls: -(lp + _log_n(x, mu, ls)).sum(1),
        "log pi forgotten": lambda x, lp, mu, ls: -torch.logsumexp(_log_n(x, mu, ls), 1),
        "log_sigma taken as sigma": lambda x, lp, mu, ls: -torch.logsumexp(lp + _log_n(x, mu, ls, sigma=ls.abs()), 1),
        "the 2 pi term forgotten": lambda x, lp, mu, ls: (
            -torch.logsumexp(lp + _log_n(x, mu, ls), 1) - 0.5 * x.shape[-1] * math.log(2 * math.pi)
        ),
    },
    "one-to-one": {
        "sum of p via linear_sum_assignment(-p)": lambda p: _lsa(-p),
        "sum of p via maximize=True": lambda p: _lsa(p, maximize=True),
        "each row's best column (columns repeat)": lambda p: [(r, int(np.argmax(p[r]))) for r in range(p.shape[0])],
        "rows and columns swapped: (column, row) pairs": lambda p: _lsa(-np.log(p), swap=True),
        "log p minimised (the minus forgotten)": lambda p: _lsa(np.log(p)),
        "exp(p) as the score, not log p": lambda p: _lsa(-np.exp(p)),
    },
    "rule2-threshold": {
        "the + 1 forgotten": lambda v, c: 1 / (max(v, c) + 0.5),
        "the + 1 on the clique": lambda v, c: 1 / (max(v, c + 1) + 0.5),
        "the + 0.5 forgotten": lambda v, c: 1 / max(v + 1, c),
        "the clique ignored": lambda v, c: 1 / (v + 1.5),
        "integer division": lambda v, c: 1 // (max(v + 1, c) + 0.5),
    },
    "assembly-residual": {
        "no scale": lambda pts, pp, t, s, m, d: ((pts + t[pp]) - (pts + t[pp])[m]).norm(dim=1) - d,
        "translated before scaling": lambda pts, pp, t, s, m, d: (
            ((pts + t[pp]) * s[pp] - ((pts + t[pp]) * s[pp])[m]).norm(dim=1) - d
        ),
        "q posed with p's part": lambda pts, pp, t, s, m, d: (
            (pts * s[pp] + t[pp] - (pts[m] * s[pp] + t[pp])).norm(dim=1) - d
        ),
        "the matched point not posed": lambda pts, pp, t, s, m, d: (pts * s[pp] + t[pp] - pts[m]).norm(dim=1) - d,
        "d_o forgotten": lambda pts, pp, t, s, m, d: residual(pts, pp, t, s, m, torch.zeros_like(d)),
        "squared length": lambda pts, pp, t, s, m, d: ((residual(pts, pp, t, s, m, d) + d) ** 2) - d,
    },
    "frechet-distance": {
        "no square root: Tr(S_a + S_b - 2 S_a S_b)": _fd_with(root=lambda s_a, s_b: s_a @ s_b),
        "np.sqrt of S_a * S_b, element by element": _fd_with(root=lambda s_a, s_b: np.sqrt(np.abs(s_a * s_b))),
        "np.sqrt of S_a @ S_b, element by element": _fd_with(root=lambda s_a, s_b: np.sqrt(np.abs(s_a @ s_b))),
        "sqrtm(S_a) sqrtm(S_b)": _fd_with(root=lambda s_a, s_b: np.real(linalg.sqrtm(s_a) @ linalg.sqrtm(s_b))),
        "the means only": _fd_with(means_only=True),
        "covariances over N, not N - 1": _fd_with(ddof=0),
        "the square root of FD": _fd_with(then=math.sqrt),
    },
}
ALL_CORRECT = [(e, i) for e, answers in CORRECT.items() for i in range(len(answers))]
ALL_WRONG = [(e, name) for e, slips in WRONG.items() for name in slips]


def test_every_exercise_has_correct_and_wrong_answers_here():
    assert set(CORRECT) == set(EXERCISES) == set(WRONG)
    assert all(len(CORRECT[e]) >= 2 and len(WRONG[e]) >= 3 for e in EXERCISES)


@pytest.mark.parametrize("exercise_id, i", ALL_CORRECT)
def test_a_correct_answer_passes_in_any_container(exercise_id, i, capsys):
    assert check(exercise_id, CORRECT[exercise_id][i]) is True
    assert "agree with spsm" in capsys.readouterr().out


@pytest.mark.parametrize("exercise_id, slip", ALL_WRONG)
def test_a_plausible_wrong_answer_is_rejected_with_its_inputs(exercise_id, slip, capsys):
    assert check(exercise_id, WRONG[exercise_id][slip]) is False
    out = capsys.readouterr().out
    first = out.splitlines()[0]
    assert "differs" in first and f"spsm.course.hint({exercise_id!r}, 1)" in first and "inputs:" in out


def test_the_sum_of_p_fails_on_the_first_case_and_says_so(capsys):
    assert check("one-to-one", WRONG["one-to-one"]["sum of p via linear_sum_assignment(-p)"]) is False
    first = capsys.readouterr().out.splitlines()
    assert first[0].startswith("one-to-one — case 1 of") and "larger sum of p" in first[0]
    assert first[1] == "inputs: p = [[0.9 , 0.1 ], [0.8 , 0.01]]"  # small inputs in full


def test_the_cases_include_both_answers_of_a_yes_no_exercise():
    cases = EXERCISES["tau-adjacency"].cases(np.random.default_rng(0))
    answers = {EXERCISES["tau-adjacency"].reference(*c) for c in cases}
    assert answers == {True, False}


def test_ties_and_order_do_not_matter_in_the_assignment():
    def any_best(p):  # another optimum on a tie, listed in reverse
        return assign(p)[::-1]

    assert check("one-to-one", any_best, verbose=False) is True
    flat = np.full((2, 2), 0.5)
    assert EXERCISES["one-to-one"].judge([(0, 1), (1, 0)], assign(flat), (flat,), 1e-5) is None


@pytest.mark.parametrize(
    "exercise_id, answer, reason",
    [
        ("assembly-residual", lambda *a: residual(*a).detach().numpy(), "a numpy residual breaks the optimizer"),
        ("assembly-residual", lambda *a: residual(*a).detach(), "without autograd"),
        ("mixture-nll", lambda *a: nll(*a).detach().numpy(), "triplet loss backpropagates"),
        ("message-round", lambda *a: one_round(*a).detach().numpy(), "training backpropagates through every round"),
        ("message-round", lambda *a: one_round(*a).tolist(), "not a torch tensor"),
        ("tau-adjacency", lambda a, b, theta: float(adjacent(a, b, theta)), "not True or False"),
        ("where-log-likelihood", lambda c, n: [log_p(c, n)] * 2, "not one number"),
        ("one-to-one", lambda p: linear_sum_assignment(-np.log(p)), "not one (row, column) pair"),
        ("root-reachability", lambda n, c, g: len(_reached_by(n, c, g)), "whether every part is reached"),
        ("frechet-distance", lambda a, b: complex(fd(a, b)), "keep the real part"),
        ("frechet-distance", lambda a, b: np.array([fd(a, b)] * 2), "not one number"),
    ],
)
def test_a_right_value_in_a_container_the_package_cannot_use_is_refused_with_the_reason(
    exercise_id, answer, reason, capsys
):
    assert check(exercise_id, answer) is False
    first = capsys.readouterr().out.splitlines()[0]
    assert "your function returned" in first and reason in first


ODD_RETURNS = {
    "None": None,
    "a string": "yes",
    "an object": object(),
    "NaN": float("nan"),
    "a NaN tensor": torch.tensor(float("nan")),
    "an empty list": [],
    "a ragged list": [[1, 2], [3]],
    "a wrong shape": np.zeros((3, 3)),
    "a complex number": 1j,
    "a bool tensor of many": torch.ones(5, dtype=torch.bool),
    "a dict": {"a": 1},
}


@pytest.mark.parametrize("exercise_id", sorted(EXERCISES))
@pytest.mark.parametrize("odd", sorted(ODD_RETURNS))
def test_any_returned_value_gets_a_plain_false_and_a_sentence(exercise_id, odd, capsys):
    result = check(exercise_id, lambda *args: ODD_RETURNS[odd])
    assert result is False
    first = capsys.readouterr().out.splitlines()[0]
    assert first.startswith(f"{exercise_id} — case 1 of ") and first.endswith((".", ")"))


@pytest.mark.parametrize("answer", [0.2, "adjacent", [adjacent], np.float64(1.0), torch.tensor(True)])
def test_a_value_instead_of_a_function_gets_one_sentence(answer, capsys):
    assert check("tau-adjacency", answer) is False
    out = capsys.readouterr().out.strip()
    assert len(out.splitlines()) == 1 and "takes your function itself" in out and out.endswith(".")


def test_an_answer_that_raises_is_reported_not_raised(capsys):
    def broken(*args):
        raise ZeroDivisionError("oops")

    assert check("rule2-threshold", broken) is False
    out = capsys.readouterr().out
    assert "ZeroDivisionError: oops" in out.splitlines()[0] and "rebuild it with" in out
    assert check("rule2-threshold", lambda: 0.2) is False  # the wrong signature
    assert "TypeError" in capsys.readouterr().out


def test_an_answer_that_writes_into_its_inputs_leaves_the_case_alone(capsys):
    def clipping(p):
        p[:] = 1.0  # a student's in-place edit
        return []

    assert check("one-to-one", clipping) is False
    assert "inputs: p = [[0.9 , 0.1 ], [0.8 , 0.01]]" in capsys.readouterr().out


@pytest.mark.parametrize("exercise_id", sorted(EXERCISES))
def test_the_failing_case_is_rebuilt_by_case(exercise_id, capsys):
    slip = next(iter(WRONG[exercise_id].values()))
    assert check(exercise_id, slip, seed=3) is False
    out = capsys.readouterr().out
    k = int(re.search(r"case (\d+) of", out).group(1))
    assert f"rebuild it with spsm.course.case('{exercise_id}', {k}, seed=3)" in out
    args = case(exercise_id, k, seed=3)
    names = inspect.signature(EXERCISES[exercise_id].reference).parameters
    shown = ", ".join(f"{n} = {_describe(a)}" for n, a in zip(names, args))
    assert f"inputs: {shown}\n" in out
    ex = EXERCISES[exercise_id]
    assert ex.judge(slip(*args), ex.reference(*args), args, ex.tolerance) is not None
    assert ex.judge(CORRECT[exercise_id][0](*args), ex.reference(*args), args, ex.tolerance) is None


def test_case_numbers_from_one_as_the_messages_do():
    assert np.array_equal(case("one-to-one", 1)[0], [[0.9, 0.1], [0.8, 0.01]])
    assert case("rule2-threshold", 30) == EXERCISES["rule2-threshold"].cases(np.random.default_rng(0))[29]
    for bad in (0, 31, 1.5, "1"):
        with pytest.raises(SpsmError, match="cases 1 to 30"):
            case("rule2-threshold", bad)
    with pytest.raises(ValueError, match="tau-adjacency"):
        case("no-such-exercise", 1)


def test_case_leaves_the_global_torch_seed_alone():
    torch.manual_seed(7)
    expected = torch.rand(3)
    torch.manual_seed(7)
    case("message-round", 1)
    assert torch.equal(torch.rand(3), expected)


def test_exercises_lists_the_function_exercises_in_notebook_order():
    listed = exercises()
    functions = [e for e in listed if e.scope == "function"]
    assert [e.id for e in functions] == list(EXERCISES) and len(functions) == 9
    assert [e.notebook for e in functions] == ["00", "01", "02", "03", "04", "05", "06", "07", "08"]
    assert [e.notebook for e in listed] == sorted(e.notebook for e in listed)
    assert ("root-reachability", "00", "function") in {(e.id, e.notebook, e.scope) for e in listed}
    assert ("frechet-distance", "08", "function") in {(e.id, e.notebook, e.scope) for e in listed}
    assert all(e.task == EXERCISES[e.id].task for e in functions)


def test_unanswered_prints_exactly_what_the_notebooks_saved(capsys):
    saved = {}
    for path in packaged_notebooks().glob("*.ipynb"):
        for cell in json.loads(path.read_text())["cells"]:
            found = re.search(r'check\("([\w-]+)", answer\)', "".join(cell["source"]))
            if cell["cell_type"] == "code" and found:
                saved[found.group(1)] = (path.name[:2], cell["outputs"])
    assert set(EXERCISES) <= set(saved) <= {e.id for e in exercises()}
    for exercise_id in EXERCISES:
        notebook, outputs = saved[exercise_id]
        assert notebook == EXERCISES[exercise_id].notebook
        assert check(exercise_id, None) is False
        assert capsys.readouterr().out == "".join(outputs[0]["text"])
        assert outputs[1]["data"]["text/plain"] == ["False"]
    for unknown in ("no-such-exercise", ["one-to-one"]):
        with pytest.raises(ValueError, match="tau-adjacency"):
            check(unknown, None)


def test_the_root_cases_separate_the_slips_before_the_random_ones():
    hand_made = 8
    for slip in WRONG["root-reachability"].values():
        assert check("root-reachability", slip, verbose=False) is False
        cases = EXERCISES["root-reachability"].cases(np.random.default_rng(0))[:hand_made]
        assert any(bool(slip(*c)) != rooted(*c) for c in cases)


def test_the_root_reference_is_root_check_on_a_real_shape():
    from spsm import load_toy
    from spsm.evaluation import root_check

    chair = load_toy("chair", "test")[0]
    meshes = [m.copy() for m in chair.meshes]
    meshes[-1].apply_translation([0.0, 0.5, 0.0])  # the last part lifted clear of the others
    for shape in (chair.meshes, meshes):
        found = root_check(shape)
        assert EXERCISES["root-reachability"].reference(len(shape), found.contacts, found.grounded) is found.rooted
        assert rooted(len(shape), found.contacts, found.grounded) is found.rooted


def test_the_hand_made_fd_cases_separate_every_slip_clearly():
    hand_made = [case("frechet-distance", k) for k in (1, 2, 3)]
    for name, slip in WRONG["frechet-distance"].items():
        offs = []
        for args in hand_made:
            want = EXERCISES["frechet-distance"].reference(*args)
            assert abs(fd(*args) - want) < 1e-9
            offs.append(abs(slip(*copy.deepcopy(args)) - want) / (1 + want))
        assert max(offs) > 0.01, name  # a thousand times the tolerance


def test_show_source_lists_the_package_lines_with_their_numbers():
    from spsm.nn.what import mixture_nll

    src = show_source(mixture_nll)
    assert src.file == "spsm/nn/what.py" and src.lines[0].startswith("def mixture_nll")
    text = repr(src)
    assert f"{src.first_line}  def mixture_nll" in text and "logsumexp" in text
    assert src.first_line == inspect.getsourcelines(mixture_nll)[1]
    part = show_source(mixture_nll, start="z =", stop="return")
    assert part.lines[0].strip().startswith("z =") and part.lines[-1].strip().startswith("return")
    assert "<span" in src._repr_html_() or "<pre>" in src._repr_html_()
    with pytest.raises(SpsmError):
        show_source(np.mean)  # not spsm's
    with pytest.raises(SpsmError):
        show_source(mixture_nll, start="no such line")
