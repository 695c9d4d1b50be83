"""What a generation run used, recorded beside what it made: the options, the checkpoint and the data.

Every JSON that ``spsm generate``, ``evaluate`` and ``demo`` print, and every written shape's graph
file, carries this record, so a figure can be traced to the exact rules (``GenerationOptions``, the
paper's numbers unless set), the checkpoint file (path and SHA-256 of its bytes) and the data folder.
"""

from __future__ import annotations

import hashlib
from dataclasses import asdict, fields, replace
from pathlib import Path

from .._version import __version__
from ..data.locate import data_dir
from ..errors import SpsmError
from .options import GenerationOptions


def generation_options(options: GenerationOptions | None = None, **changes) -> GenerationOptions:
    """``options`` (default: the paper's) with ``changes`` applied, refused in one sentence if unknown or bad."""
    known = [f.name for f in fields(GenerationOptions)]
    unknown = sorted(set(changes) - set(known))
    if unknown:
        raise SpsmError(f"unknown generation option {unknown[0]!r}; the options are {', '.join(known)}.")
    if options is not None and not isinstance(options, GenerationOptions):
        raise SpsmError(f"options must be a GenerationOptions, got {type(options).__name__}.")
    try:
        return replace(options or GenerationOptions(), **changes)
    except ValueError as exc:
        raise SpsmError(str(exc)) from None


def file_sha256(path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def checkpoint_record(model) -> dict:
    """The checkpoint a model was loaded from: path and content hash (computed once per model)."""
    if model.checkpoint is None:
        return {"path": None, "sha256": None}
    if getattr(model, "_checkpoint_sha256", None) is None:
        model._checkpoint_sha256 = file_sha256(model.checkpoint)
    return {"path": str(Path(model.checkpoint).resolve()), "sha256": model._checkpoint_sha256}


def data_record(data, category: str | None = None) -> dict:
    """The data folder whose training graphs are the bank, how it was chosen, and with ``category`` the SHA-256
    of the category's files in it (``graphs/<category>.npz``, ``<category>.npz``; None for a missing one)."""
    folder, how = data_dir(data)
    record = {"folder": str(Path(folder).resolve()), "chosen_by": how}
    if category is not None:
        record["files"] = {
            name: file_sha256(folder / name) if (folder / name).exists() else None
            for name in (f"graphs/{category}.npz", f"{category}.npz")
        }
    return record


def versions() -> dict:
    """The versions of spsm, torch, numpy and Python a run used (read from the installed metadata)."""
    import platform
    from importlib.metadata import PackageNotFoundError, version

    def installed(name):
        try:
            return version(name)
        except PackageNotFoundError:
            return None

    return {
        "spsm": __version__,
        "torch": installed("torch"),
        "numpy": installed("numpy"),
        "python": platform.python_version(),
    }


def run_provenance(
    model, options: GenerationOptions, seed: int, assembly, n: int | None = None, max_attempts: int | None = None
) -> dict:
    """The record of one run (see the module docstring): ``n`` asked for and the ``max_attempts`` it ran with."""
    return {
        "category": model.category,
        "seed": int(seed),
        "n": None if n is None else int(n),
        "max_attempts": None if max_attempts is None else int(max_attempts),
        "options": asdict(options),
        "assembly": None if assembly is None else asdict(assembly),
        "checkpoint": checkpoint_record(model),
        "data": data_record(model.data, model.category),
        "spsm": __version__,
        "versions": versions(),
    }
