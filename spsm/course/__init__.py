"""The course's helpers: ``show_source`` (the package's own lines beside an equation) and ``check`` (exercises)."""

from .exercises import EXERCISES, check
from .source import show_source

__all__ = ["EXERCISES", "check", "show_source"]
