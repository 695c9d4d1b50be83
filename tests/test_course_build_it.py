"""Notebook 09's method: the student's parts run as one, the key standing in for a missing or failing part, and a
tracer that counts which of their lines ran."""

import numpy as np
import pytest
import torch
import torch.nn.functional as F

from spsm.course import build_it
from spsm.course.checks import answers
from spsm.course.lines_ran import LinesRan


def _branchy(x):
    y = x + 1
    if y > 10:
        y = 0
        y += 1
    return y


class _Small:
    def method(self):
        return 1

    def unused(self):
        z = 2
        return z


def test_the_tracer_counts_the_lines_that_ran_and_no_others():
    counter = LinesRan({"f": _branchy, "c": _Small})
    with counter:
        _branchy(1)  # y = x + 1, the if, return: 3 of 5 statements
        _Small().method()
    assert counter.ran("f") == (3, 5)
    assert counter.ran("c") == (1, 3)
    with counter:
        _branchy(20)
    assert counter.ran("f") == (5, 5)


def test_the_tracer_leaves_no_trace_function_behind():
    import sys

    before = sys.gettrace()
    with LinesRan({"f": _branchy}):
        pass
    assert sys.gettrace() is before


def test_an_unknown_part_is_refused_in_one_sentence():
    with pytest.raises(ValueError, match="unknown parts"):
        build_it.Method(decoder=answers.MyEncoder)


class DetachedWhere(answers.MyWhere):  # the where slip that trains to nothing: no pick reaches f_continue
    def factor_nll(self, cont, next_logits, target):
        if target is None:
            return -F.logsigmoid(-cont)
        return -F.logsigmoid(cont.detach()) - torch.log_softmax(next_logits, dim=0)[target]


def test_a_part_that_fails_its_check_is_replaced_by_the_key_and_the_table_says_so(capsys):
    method = build_it.Method(where=DetachedWhere, attempt=answers.attempt)
    checked = method.check()
    out = capsys.readouterr().out
    assert checked["where"] is False and method.use["where"] is answers.MyWhere
    assert checked["attempt"] is True and method.use["attempt"] is answers.attempt
    assert "where module: yours fails check('where-module')" in out
    table = method.table()
    assert "the key's (yours failed)  failed" in table
    assert "attempt loop     yours" in table


def test_the_students_encoder_goes_inside_every_module():
    class Mine(answers.MyEncoder):
        pass

    method = build_it.Method(encoder=Mine)
    for name in ("where", "what", "how"):
        cls = method.module_class(name)
        assert issubclass(cls, answers.__dict__[{"where": "MyWhere", "what": "MyWhat", "how": "MyHow"}[name]])
        module = cls()
        assert isinstance(module.encoder, Mine)
        if hasattr(module, "clique_encoder"):
            assert isinstance(module.clique_encoder, Mine)


@pytest.fixture(scope="module")
def shipped_chair_modules():
    import spsm

    return dict(spsm.load_pretrained("chair").modules)


def test_the_key_generates_and_assembles_a_shape_with_its_verdict(shipped_chair_modules):
    method = build_it.Method()
    made = method.generate(shipped_chair_modules, "chair", seed=0, budget=8)
    assert sum(made.ends.values()) == made.attempts <= 8
    assert made.builder is not None and made.builder.complete() and made.ends["complete"] == 1
    shape = method.assemble(made, seed=0)
    assert shape.translations.shape == (made.builder.num_parts, 3) and np.isfinite(shape.loss)
    assert float(np.min([m.bounds[0, 1] for m in shape.part_meshes])) == pytest.approx(0.0, abs=1e-9)  # on the floor
    said = build_it.verdict(shape)
    assert said["phrase"].split("-part")[0].endswith(str(made.builder.num_parts))
    ran = dict((kw, method.lines.ran(kw)) for kw in ("generation_step", "attempt", "optimize"))
    assert all(0 < r <= w for r, w in ran.values()), ran


def test_a_budget_with_no_accepted_graph_is_said_as_such(shipped_chair_modules):
    method = build_it.Method(attempt=lambda tools, rng, step: (tools.new_graph(), "outlier"))
    made = method.generate(shipped_chair_modules, "chair", seed=0, budget=3)
    assert made.builder is None and made.attempts == 3 and made.ends == {"outlier": 3}
    assert method.assemble(made) is None
