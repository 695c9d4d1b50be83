"""The course's exercises in one registry, and ``check``: a student's answer compared with spsm's own.

``check(exercise_id, answer)`` runs the student's function and the package's on the same seeded
cases and says what differs: the inputs of the first case where they disagree, both answers, or the
exception the student's function raised.  It always returns True or False with one sentence first,
whatever the answer is, so a notebook never stops on it; ``answer=None`` prints the task.
``case(exercise_id, k)`` rebuilds the k-th case, and ``exercises()`` lists the course's exercises.
Function exercises live in ``function_exercises.py``, module exercises in ``module_checks.py``, step
exercises in one file each (``training_step.py``, ``generation_step.py``, ``attempt_loop.py``,
``assembly_loop.py``).
"""

from __future__ import annotations

import copy
import inspect
import numbers

import numpy as np

from ...errors import SpsmError
from .assembly_loop import ASSEMBLY_LOOP
from .attempt_loop import ATTEMPT_LOOP
from .function_exercises import EXERCISES
from .generation_step import GENERATION_STEP
from .hints import ask_for_hint
from .kinds import Exercise, ExerciseInfo
from .module_checks import MODULE_EXERCISES, check_module
from .training_step import TRAINING_STEP
from .values import Refused, describe, kind_of

STEP_EXERCISES = {e.id: e for e in (TRAINING_STEP, GENERATION_STEP, ATTEMPT_LOOP, ASSEMBLY_LOOP)}


def _all_exercises() -> dict:
    """Function, module and step exercises, in notebook order."""
    both = {**EXERCISES, **MODULE_EXERCISES, **STEP_EXERCISES}
    return dict(sorted(both.items(), key=lambda kv: kv[1].notebook))  # stable: a notebook's own order kept


def exercise(exercise_id: str):
    known = _all_exercises()
    if not isinstance(exercise_id, str) or exercise_id not in known:
        raise SpsmError(f"unknown exercise {exercise_id!r}; the exercises are: {', '.join(known)}.")
    return known[exercise_id]


def exercises() -> list[ExerciseInfo]:
    """Every exercise of the course in notebook order: its id, notebook, scope and task."""
    return [ExerciseInfo(e.id, e.notebook, e.scope, e.task) for e in _all_exercises().values()]


def case(exercise_id: str, k: int, seed: int = 0) -> tuple:
    """The argument tuple of case ``k`` (1-based, as ``check`` numbers them) for the same ``seed``."""
    ex = exercise(exercise_id)
    if ex.scope != "function":
        raise SpsmError(f"{exercise_id} is a {ex.scope} exercise: its check loads the shipped weights, no cases.")
    cases = ex.cases(np.random.default_rng(seed))
    if isinstance(k, bool) or not isinstance(k, numbers.Integral) or not 1 <= k <= len(cases):
        raise SpsmError(f"{exercise_id} has cases 1 to {len(cases)}, got {k!r}.")
    return tuple(cases[int(k) - 1])


def _verdict(ex: Exercise, got, want, args) -> str | None:
    """None when ``got`` agrees with spsm's answer, else the end of the message's first sentence."""
    if got is None:
        return ": your function returned None (is its return line missing?)."
    try:
        why = ex.judge(got, want, args, ex.tolerance)
    except Refused as refused:
        return f": your function returned {refused}."
    except Exception as exc:  # an answer no judge foresaw still gets a sentence, never a traceback
        return f": your function returned {kind_of(got)}, which cannot be compared ({type(exc).__name__}: {exc})."
    return None if why is None else f" differs ({why})."


def check(exercise_id: str, answer, seed: int = 0, verbose: bool = True) -> bool:
    """Compare ``answer`` (the student's function) with spsm's on seeded cases; True if all agree.

    Any answer gets True or False and a message whose first line says why; only an unknown
    ``exercise_id`` raises (``SpsmError``, a ``ValueError``)."""
    ex = exercise(exercise_id)
    say = print if verbose else (lambda *a: None)
    if answer is None:
        say(f"{exercise_id} — not answered yet. Task: {ex.task}{ask_for_hint(exercise_id)}.")
        return False
    if ex.scope == "module":
        return bool(check_module(ex, answer, seed, say))
    if ex.scope == "step":
        if not callable(answer):
            say(f"{exercise_id} — check takes your function itself, not {kind_of(answer)}: pass its name.")
            return False
        said: list[str] = []
        ok = bool(ex.replay(answer, seed, said.append))
        if not ok and said:  # the replay's sentence, then how to ask for a hint
            said[-1] = said[-1].rstrip(".") + ask_for_hint(exercise_id) + "."
        for line in said:
            say(line)
        return ok
    if not callable(answer):
        say(
            f"{exercise_id} — check takes your function itself, not {kind_of(answer)}: "
            "pass its name, without calling it."
        )
        return False
    cases = ex.cases(np.random.default_rng(seed))
    names = list(inspect.signature(ex.reference).parameters)
    rebuild = f"spsm.course.case({exercise_id!r}, {{k}}{'' if seed == 0 else f', seed={seed}'})"
    for k, args in enumerate(cases, 1):
        want = ex.reference(*args)
        shown = [f"inputs: {', '.join(f'{n} = {describe(a)}' for n, a in zip(names, args))}"]
        try:
            got = answer(*copy.deepcopy(args))  # a copy: the student's code may write into its inputs
        except Exception as exc:  # the student's code: report it, never raise
            why = f": your function raised {type(exc).__name__}: {exc}"
        else:
            why = _verdict(ex, got, want, args)
            shown += [f"yours:  {describe(got)}", f"spsm's: {describe(want)}"]
        if why is not None:
            shown.append(f"rebuild it with {rebuild.format(k=k)}")
            first = f"{exercise_id} — case {k} of {len(cases)}{why}".rstrip(".") + ask_for_hint(exercise_id) + "."
            say(first + "\n" + "\n".join(shown))
            return False
    say(f"{exercise_id} — all {len(cases)} cases agree with spsm.")
    return True
