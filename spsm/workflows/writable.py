"""Output folders checked before any work, and a place for trained weights when writing still fails.

``check_writable`` proves a folder can be written by making (and removing) a file in it, or in the deepest
folder of its path that exists, so that a command refuses a file in the way, a read-only folder or a path
that cannot be made in one sentence before it trains or generates anything.  ``rescue_path`` is where
training's result goes when its own folder fails after all (the disk filled, a permission changed).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from ..errors import SpsmError


def check_writable(folder, flag: str = "--out") -> Path:
    """``folder`` as a Path, or ``SpsmError`` in one sentence naming ``flag`` and why it cannot be written.

    Nothing is left behind: the folder itself is not made (the command makes it when it writes)."""
    folder = Path(folder)
    existing = folder
    while not existing.exists() and existing.parent != existing:  # the deepest part of the path that exists
        existing = existing.parent
    if not existing.is_dir():
        if existing == folder:
            raise SpsmError(f"{flag} {folder} is a file, not a folder; name a folder to write into.")
        raise SpsmError(f"{flag} {folder} cannot be made: {existing} is a file, not a folder.")
    try:
        fd, probe = tempfile.mkstemp(prefix=".spsm-write-test-", dir=existing)
        os.close(fd)
        os.remove(probe)
    except OSError as exc:
        where = "" if existing == folder else f" (its nearest existing folder {existing} is not writable)"
        raise SpsmError(f"{flag} {folder} cannot be written{where}: {exc.strerror or exc}.") from None
    return folder


def rescue_path(name: str) -> Path:
    """A new file ``name`` in the working directory if it can be written there, else in the temp folder
    (a number is added before the suffix when the name is taken)."""
    for base in (Path.cwd(), Path(tempfile.gettempdir())):
        try:
            check_writable(base)
        except SpsmError:
            continue
        path = base / name
        k = 1
        while path.exists():
            path = base / f"{Path(name).stem}-{k}{Path(name).suffix}"
            k += 1
        return path
    raise SpsmError("neither the working directory nor the temp folder can be written.")
