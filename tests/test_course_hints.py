"""Hints in three levels for every exercise, given only when asked; a failed check says how to ask."""

import numpy as np
import pytest
import torch

from spsm.course import check, exercises, hint
from spsm.errors import SpsmError


@pytest.mark.parametrize("exercise_id", [e.id for e in exercises()])
def test_every_exercise_has_three_levels(exercise_id):
    texts = [hint(exercise_id, level) for level in (1, 2, 3)]
    for level, text in enumerate(texts, 1):
        assert text.startswith(f"{exercise_id}, hint {level} of 3"), text
        assert len(text.splitlines()[1]) > 20  # something said after the heading
    assert len(set(texts)) == 3
    assert "def " in texts[2] or "class " in texts[2]  # the answer is code


@pytest.mark.parametrize("e", [e for e in exercises() if e.scope == "function"], ids=lambda e: e.id)
def test_the_third_level_answers_a_function_exercise(capsys, e):
    space = {"np": np, "torch": torch}
    exec(hint(e.id, 3).split("\n", 1)[1], space)
    name = e.task.split("(")[0]
    assert check(e.id, space[name]) is True, capsys.readouterr().out


def test_a_failed_check_points_at_the_hint_and_prints_none(capsys):
    assert check("rule2-threshold", lambda num_targets, num_clique_slots: 1 / (num_targets + 0.5)) is False
    out = capsys.readouterr().out
    assert "spsm.course.hint('rule2-threshold', 1) gives a hint" in out.splitlines()[0]
    for level in (1, 2, 3):
        assert hint("rule2-threshold", level).splitlines()[1] not in out
    assert "Hint:" not in out
    assert check("rule2-threshold", None) is False
    assert "spsm.course.hint('rule2-threshold', 1)" in capsys.readouterr().out


def test_bad_requests_are_one_sentence():
    with pytest.raises(SpsmError, match="no hints for exercise 'nope'"):
        hint("nope", 1)
    for level in (0, 4, 1.5, True, "1"):
        with pytest.raises(SpsmError, match="level is 1"):
            hint("where-module", level)
