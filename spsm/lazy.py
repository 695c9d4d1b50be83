"""A package's public names imported on first use (PEP 562), so that importing the package stays light.

_LAZY = {"GraphBatch": ".batch", ...}          # name -> the submodule that defines it
__getattr__ = lazy_names(__name__, _LAZY, globals())
"""

from __future__ import annotations

import importlib


def lazy_names(package: str, table: dict[str, str], namespace: dict):
    """A module-level ``__getattr__`` for ``package`` that imports ``table[name]`` (relative to the package) when
    ``name`` is first read and keeps it in ``namespace``, so the next read is an ordinary attribute."""

    def __getattr__(name: str):
        if name not in table:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(table[name], package), name)
        namespace[name] = value
        return value

    return __getattr__
