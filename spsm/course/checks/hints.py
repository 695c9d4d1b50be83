"""Hints in three levels for every exercise of the course, given only when asked: ``spsm.course.hint(id, level)``.

Level 1 is the idea, level 2 the equation with the names of the arguments, level 3 the answer itself (a string the
student prints on purpose).  A failed check says what differs and how to ask (``ask_for_hint``); it never prints a
hint itself.
"""

from __future__ import annotations

import numbers

from ...errors import SpsmError

LEVELS = {1: "the idea", 2: "the equation, with the names of the arguments", 3: "the answer"}

HINTS: dict[str, tuple[str, str, str]] = {}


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
    return f"{exercise_id}, hint {int(level)} of 3 ({LEVELS[int(level)]}):\n{text}"
