"""The course around the notebooks: ``show_source`` (the package's own lines beside an equation), ``check``
(build-it-yourself exercises, with ``case`` to rebuild a case, ``hint`` to ask for a hint in three levels and
``exercises`` to list them), ``train_live`` (a module trained from scratch in a lesson), ``install_course`` (the
notebooks copied out of the installed package) and ``build_site`` (the course as a static site to read without
Python).

Two rooms: ``checks/`` (the exercises, their checks, scaffolds and answer key) and ``site/`` (the static build);
the lesson helpers are files of their own (``source.py``, ``live_training.py``, ``install.py``)."""

from .checks import EXERCISES, answers, case, check, exercises, hint
from .checks.scaffolds import EncoderScaffold, HowScaffold, WhatScaffold, WhereScaffold
from .install import install_course
from .live_training import LIVE_STEPS, LiveRun, shipped_curves, train_live
from .site import build_site
from .source import show_source

__all__ = [
    "EXERCISES",
    "EncoderScaffold",
    "HowScaffold",
    "LIVE_STEPS",
    "LiveRun",
    "WhatScaffold",
    "WhereScaffold",
    "answers",
    "build_site",
    "case",
    "check",
    "exercises",
    "hint",
    "install_course",
    "shipped_curves",
    "show_source",
    "train_live",
]
