"""Every exercise accepts a correct answer written independently of spsm and rejects a plausible wrong one."""

import itertools

import numpy as np
import pytest
import torch

from spsm.course import EXERCISES, check, show_source
from spsm.errors import SpsmError


# -- correct answers, written from the paper's text, not from the package --------------------------
def adjacent(points_a, points_b, theta):
    radius = []
    for pts in (points_a, points_b):
        centre = (pts.min(0) + pts.max(0)) / 2
        radius.append(np.linalg.norm(pts - centre, axis=1).max())
    gaps = np.linalg.norm(points_a[:, None] - points_b[None], axis=2)
    return bool(gaps.min() < theta * (radius[0] + radius[1]) / 2)


def one_round(encoder, t, h, h0, edges):
    u, v = edges
    messages = encoder.f_msg[t](torch.cat([h[u], h[v], h0[u], h0[v]], 1))
    summed = torch.zeros_like(h).index_add_(0, u, messages)
    return encoder.norm[t](encoder.f_update[t](torch.cat([h, summed, h0], 1)))


def log_p(p_continue, p_next):
    return sum(np.log(c * n) for c, n in zip(p_continue, p_next)) + np.log(1 - p_continue[-1])


def nll(x, log_pi, mu, log_sigma):
    sigma = log_sigma.exp()
    density = torch.exp(-0.5 * ((x[:, None] - mu) / sigma) ** 2) / (sigma * np.sqrt(2 * np.pi))
    return -torch.log((log_pi.exp() * density.prod(-1)).sum(1))


def assign(p):
    best, best_pairs = -np.inf, None
    for cols in itertools.permutations(range(p.shape[1]), p.shape[0]):
        score = sum(np.log(p[r, c]) for r, c in enumerate(cols))
        if score > best:
            best, best_pairs = score, sorted(enumerate(cols))
    return best_pairs


def threshold(num_targets, num_clique_slots):
    return 1 / (max(num_targets + 1, num_clique_slots) + 0.5)


def residual(points, point_part, t, s, match, d_o):
    posed = points * s[point_part] + t[point_part]
    return (posed - posed[match]).norm(dim=1) - d_o


CORRECT = {
    "tau-adjacency": adjacent,
    "message-round": one_round,
    "where-log-likelihood": log_p,
    "mixture-nll": nll,
    "one-to-one": assign,
    "rule2-threshold": threshold,
    "assembly-residual": residual,
}

# -- plausible wrong answers ------------------------------------------------------------------------
WRONG = {
    "tau-adjacency": lambda a, b, theta: adjacent(a, b, 1.0),  # tau taken as r
    "message-round": lambda enc, t, h, h0, e: one_round(enc, t, h, h, e),  # h0 dropped for h
    "where-log-likelihood": lambda c, n: sum(np.log(x * y) for x, y in zip(c, n)),  # the stop factor forgotten
    "mixture-nll": lambda x, lp, mu, ls: (
        -(
            lp.exp()
            * torch.log(  # no log-sum-exp: E_k[log N]
                torch.exp(-0.5 * ((x[:, None] - mu) / ls.exp()) ** 2) / (ls.exp() * np.sqrt(2 * np.pi))
            ).sum(-1)
        ).sum(1)
    ),
    "one-to-one": lambda p: sorted((r, int(np.argmax(p[r]))) for r in range(p.shape[0])),  # greedy, columns may repeat
    "rule2-threshold": lambda v, c: 1 / (max(v, c) + 0.5),  # the + 1 forgotten
    "assembly-residual": lambda pts, pp, t, s, m, d: ((pts + t[pp]) - (pts + t[pp])[m]).norm(dim=1) - d,  # no scale
}


def test_every_exercise_has_a_correct_and_a_wrong_answer_here():
    assert set(CORRECT) == set(EXERCISES) == set(WRONG)


@pytest.mark.parametrize("exercise_id", sorted(EXERCISES))
def test_a_correct_answer_passes(exercise_id, capsys):
    assert check(exercise_id, CORRECT[exercise_id]) is True
    assert "agree with spsm" in capsys.readouterr().out


@pytest.mark.parametrize("exercise_id", sorted(EXERCISES))
def test_a_plausible_wrong_answer_is_rejected_with_its_inputs(exercise_id, capsys):
    assert check(exercise_id, WRONG[exercise_id]) is False
    out = capsys.readouterr().out
    assert "differs" in out and "inputs:" in out and "Hint:" in out


def test_the_cases_include_both_answers_of_a_yes_no_exercise():
    cases = EXERCISES["tau-adjacency"].cases(np.random.default_rng(0))
    answers = {EXERCISES["tau-adjacency"].reference(*c) for c in cases}
    assert answers == {True, False}


def test_unanswered_prints_the_hint_and_an_unknown_id_names_the_known_ones(capsys):
    assert check("mixture-nll", None) is False
    assert "Hint:" in capsys.readouterr().out
    with pytest.raises(ValueError, match="tau-adjacency"):
        check("no-such-exercise", None)


def test_an_answer_that_raises_is_reported_not_raised(capsys):
    def broken(*args):
        raise ZeroDivisionError("oops")

    assert check("rule2-threshold", broken) is False
    assert "ZeroDivisionError: oops" in capsys.readouterr().out
    with pytest.raises(SpsmError):
        check("rule2-threshold", 0.2)  # a value, not a function


def test_show_source_lists_the_package_lines_with_their_numbers():
    from spsm.nn.what import mixture_nll

    src = show_source(mixture_nll)
    assert src.file == "spsm/nn/what.py" and src.lines[0].startswith("def mixture_nll")
    text = repr(src)
    assert f"{src.first_line}  def mixture_nll" in text and "logsumexp" in text
    import inspect

    assert src.first_line == inspect.getsourcelines(mixture_nll)[1]
    part = show_source(mixture_nll, start="z =", stop="return")
    assert part.lines[0].strip().startswith("z =") and part.lines[-1].strip().startswith("return")
    assert "<span" in src._repr_html_() or "<pre>" in src._repr_html_()
    with pytest.raises(SpsmError):
        show_source(np.mean)  # not spsm's
    with pytest.raises(SpsmError):
        show_source(mixture_nll, start="no such line")
