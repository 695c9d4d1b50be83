"""The ``spsm`` command line: ``main.py`` builds the parser, one file per group of commands."""

from .main import build_parser, main, run

__all__ = ["build_parser", "main", "run"]
