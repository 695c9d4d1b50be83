"""The course around the notebooks: ``show_source`` (the package's own lines beside an equation), ``check``
(build-it-yourself exercises) and ``install_course`` (the notebooks copied out of the installed package)."""

from .exercises import EXERCISES, check
from .install import install_course
from .source import show_source

__all__ = ["EXERCISES", "check", "install_course", "show_source"]
