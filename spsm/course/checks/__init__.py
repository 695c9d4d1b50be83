"""The course's checked exercises: ``check`` compares a student's answer with spsm's own and names what differs.

Three kinds (``kinds.py``): a *function* (one equation; ``function_exercises.py``, judged by ``judges.py``), a
*module* (the student's ``nn.Module`` on a scaffold, ``scaffolds.py``, with the shipped weights loaded;
``module_checks.py`` with its probes in ``module_probes.py``, ``encoder_checks.py`` and ``gradients.py``) and a
*step* of a loop replayed beside the package's (``training_step.py``, ``generation_step.py``, ``attempt_loop.py``,
``assembly_loop.py``).  ``registry.py`` lists them all; ``hints.py`` holds every exercise's hints in three levels;
``answers.py`` is the answer key of the module and step exercises; ``values.py`` reads answers in whatever
container they come.
"""

from . import answers
from .function_exercises import EXERCISES
from .hints import hint
from .registry import case, check, exercise, exercises
from .scaffolds import HowScaffold, WhatScaffold, WhereScaffold

__all__ = [
    "EXERCISES",
    "HowScaffold",
    "WhatScaffold",
    "WhereScaffold",
    "answers",
    "case",
    "check",
    "exercise",
    "exercises",
    "hint",
]
