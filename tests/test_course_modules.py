"""Module-scope exercises: a student's where / what / how module checked against the package's.

The right answers here are the course's answer key (``spsm.course.answers``, written from the equations,
not from ``spsm/nn/``) and the key each notebook shows in its collapsed answer; the wrong ones are the
slips a student makes.  Every wrong one must fail with a sentence, never an exception.
"""

import json
import re
from pathlib import Path

import pytest
import torch
import torch.nn.functional as F

from spsm.course import HowScaffold, WhatScaffold, WhereScaffold, check, exercises
from spsm.course.checks.answers import MyHow, MyWhat, MyWhere

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"


def _verdict(capsys, exercise_id, answer):
    ok = check(exercise_id, answer)
    return ok, capsys.readouterr().out


@pytest.mark.parametrize(
    "exercise_id, answer", [("where-module", MyWhere), ("what-module", MyWhat), ("how-module", MyHow)]
)
def test_the_answer_key_passes(capsys, exercise_id, answer):
    ok, out = _verdict(capsys, exercise_id, answer)
    assert ok is True, out
    assert "agrees with spsm's on all" in out


@pytest.mark.parametrize(
    "notebook, exercise_id, name",
    [
        ("03_where_to_attach", "where-module", "MyWhere"),
        ("04_what_to_attach", "what-module", "MyWhat"),
        ("05_how_to_attach", "how-module", "MyHow"),
    ],
)
def test_the_notebooks_collapsed_answer_passes(capsys, notebook, exercise_id, name):
    nb = json.loads((NOTEBOOKS / f"{notebook}.ipynb").read_text())
    cell = next(
        "".join(c["source"])
        for c in nb["cells"]
        if c["cell_type"] == "markdown" and f"class {name}(" in "".join(c["source"])
    )
    code = re.search(r"```python\n(.*?)```", cell[cell.index("<summary>Answer") :], re.S).group(1)
    space = {}
    exec(
        "import torch\nimport torch.nn.functional as F\nfrom scipy.optimize import linear_sum_assignment\n"
        "from spsm.course import HowScaffold, WhatScaffold, WhereScaffold\n" + code,
        space,
    )
    assert _verdict(capsys, exercise_id, space[name])[0] is True


# ------------------------------------------------------------------------------ where: the slips
class StopAsContinue(MyWhere):  # the stop scored as -log p_continue instead of -log(1 - p_continue)
    def factor_nll(self, cont, next_logits, target):
        if target is None:
            return -F.logsigmoid(cont)
        return super().factor_nll(cont, next_logits, target)


class NoContinueFactor(MyWhere):  # a pick scored by p_next alone
    def factor_nll(self, cont, next_logits, target):
        if target is None:
            return -F.logsigmoid(-cont)
        return -torch.log_softmax(next_logits, 0)[target]


class NextWithoutChosen(MyWhere):  # f_next given the graph feature where it reads the chosen-slot readout
    def heads(self, node_feat, graph_feat, chosen_feat, node_graph):
        cont = self.f_continue(torch.cat([graph_feat, chosen_feat], 1))[:, 0]
        nxt = self.f_next(torch.cat([node_feat, graph_feat[node_graph]], 1))[:, 0]
        return cont, nxt


class ContinueSwapped(MyWhere):  # f_continue's inputs in the other order
    def heads(self, node_feat, graph_feat, chosen_feat, node_graph):
        cont = self.f_continue(torch.cat([chosen_feat, graph_feat], 1))[:, 0]
        return cont, super().heads(node_feat, graph_feat, chosen_feat, node_graph)[1]


class NumpyFactor(MyWhere):  # the factor computed outside autograd
    def factor_nll(self, cont, next_logits, target):
        return torch.tensor(float(super().factor_nll(cont, next_logits, target)))


@pytest.mark.parametrize("wrong", [StopAsContinue, NoContinueFactor, NextWithoutChosen, ContinueSwapped, NumpyFactor])
def test_where_slips_fail(capsys, wrong):
    ok, out = _verdict(capsys, "where-module", wrong)
    assert ok is False and "where-module —" in out


def test_a_loss_without_gradient_is_named(capsys):
    assert "carries no gradient" in _verdict(capsys, "where-module", NumpyFactor)[1]


# ------------------------------------------------------------------------------ what: the slips
class RawMixtureLogits(MyWhat):  # pi from the raw logits, no log_softmax
    def mixture_head(self, g, g_target):
        log_pi, mu, log_sigma = super().mixture_head(g, g_target)
        out = self.mdn(torch.cat([g, g_target], 1))
        return out[:, : self.k], mu, log_sigma


class SumOfComponentNlls(MyWhat):  # a sum of per-component NLLs instead of the mixture's
    def nll(self, mixture, x):
        log_pi, mu, log_sigma = mixture
        z = (x[:, None, :] - mu) / torch.exp(log_sigma)
        log_normal = (-0.5 * z**2 - log_sigma - 0.5 * torch.log(torch.tensor(2 * torch.pi))).sum(-1)
        return -(log_pi + log_normal).sum(1)


class OwnCliqueCounted(MyWhat):  # the step's own clique counted as a negative
    def negatives_loss(self, nll_pos, nll_neg, same, rng, use="all"):
        losses = torch.clamp(self.margin + nll_pos[:, None] - nll_neg, min=0.0)
        keep = losses.detach() > 0 if use == "all" else torch.ones_like(losses, dtype=torch.bool)
        return losses[keep].mean()


class EveryNegativeInTraining(MyWhat):  # use="all" averaged over every negative, not the semi-hard ones
    def negatives_loss(self, nll_pos, nll_neg, same, rng, use="all"):
        return super().negatives_loss(nll_pos, nll_neg, same, rng, "mean")


@pytest.mark.parametrize("wrong", [RawMixtureLogits, SumOfComponentNlls, OwnCliqueCounted, EveryNegativeInTraining])
def test_what_slips_fail(capsys, wrong):
    ok, out = _verdict(capsys, "what-module", wrong)
    assert ok is False and "what-module —" in out


# ------------------------------------------------------------------------------ how: the slips
class EdgeInputsSwapped(MyHow):
    def edge_logits(self, h_target, h_clique):
        return self.f_edge(torch.cat([h_clique, h_target], 1))[:, 0]


class MeanOverAllPairs(MyHow):  # one mean over every pair: a step with many pairs weighs more
    def edge_loss(self, logits, labels, case, num_cases):
        return F.binary_cross_entropy_with_logits(logits, labels)


class SumOfP(MyHow):  # maximise the sum of p, not of log p
    def assign(self, p):
        from scipy.optimize import linear_sum_assignment

        rows, cols = linear_sum_assignment(-torch.as_tensor(p).numpy())
        return [(int(r), int(c)) for r, c in zip(rows, cols)]


class GreedyRows(MyHow):  # each row's best column: two rows may share one
    def assign(self, p):
        return [(r, int(c)) for r, c in enumerate(torch.as_tensor(p).argmax(1))]


@pytest.mark.parametrize("wrong", [EdgeInputsSwapped, MeanOverAllPairs, SumOfP, GreedyRows])
def test_how_slips_fail(capsys, wrong):
    ok, out = _verdict(capsys, "how-module", wrong)
    assert ok is False and "how-module —" in out


# ------------------------------------------------------------------------------ answers of the wrong form
class Unwritten(WhereScaffold):
    def heads(self, node_feat, graph_feat, chosen_feat, node_graph):
        return MyWhere.heads(self, node_feat, graph_feat, chosen_feat, node_graph)


class ExtraParameter(MyHow):
    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.bias = torch.nn.Parameter(torch.zeros(1))


def test_answers_of_the_wrong_form_get_a_sentence(capsys):
    assert _verdict(capsys, "where-module", MyWhere())[1].startswith("where-module — check takes your class")
    assert "build your class on spsm.course.WhatScaffold" in _verdict(capsys, "what-module", MyWhere)[1]
    assert "does not write factor_nll yet" in _verdict(capsys, "where-module", Unwritten)[1]
    assert "the shipped weights do not load" in _verdict(capsys, "how-module", ExtraParameter)[1]
    ok, out = _verdict(capsys, "how-module", None)
    assert ok is False and "not answered yet" in out


def test_the_course_lists_its_module_exercises():
    scopes = {e.id: e.scope for e in exercises()}
    assert {k: scopes[k] for k in ("where-module", "what-module", "how-module")} == dict.fromkeys(
        ("where-module", "what-module", "how-module"), "module"
    )
    notebooks = [e.notebook for e in exercises()]
    assert notebooks == sorted(notebooks)  # notebook order
    assert issubclass(MyHow, HowScaffold) and issubclass(MyWhat, WhatScaffold)
