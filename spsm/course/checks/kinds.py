"""The three kinds of exercise (a function, a module, a step of a loop) and the rows ``exercises()`` lists."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np


@dataclass(frozen=True)
class Exercise:
    id: str
    notebook: str
    task: str  # what to write, one sentence
    hint: str
    reference: Callable  # spsm's own answer, same signature as the student's
    cases: Callable[[np.random.Generator], list]  # seeded argument tuples
    judge: Callable  # (yours, spsm's, args, tolerance) -> None if they agree, else why not; raises _Refused
    tolerance: float = 1e-5
    scope: str = "function"  # what the student writes: one function, compared with spsm's case by case


class ExerciseInfo(NamedTuple):
    id: str
    notebook: str
    scope: str
    task: str


@dataclass(frozen=True)
class ModuleExercise:
    id: str
    notebook: str
    module: str  # "where", "what" or "how"
    task: str
    hint: str
    scope: str = "module"


@dataclass(frozen=True)
class StepExercise:
    id: str
    notebook: str
    task: str
    hint: str
    replay: Callable  # (student's function, seed, say) -> bool
    scope: str = "step"
