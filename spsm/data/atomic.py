"""Atomic file writes: write to a temporary file beside the target, then rename over it.

An interrupted write leaves the old file (or no file) in place, never half of a new one.  ``read_json`` reads
such a file back, a missing or broken one refused in one sentence.
"""

from __future__ import annotations

import json
import os
import tempfile
from contextlib import contextmanager
from pathlib import Path

from ..errors import SpsmError


@contextmanager
def atomic_path(path, suffix: str = ""):
    """Yield a temporary path; on success it replaces ``path``, on failure it is removed."""
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=suffix or path.suffix, dir=path.parent)
    except OSError as exc:
        raise SpsmError(f"cannot write {path}: {exc.strerror or exc}.") from None
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes 0600 files; give the usual permissions
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def read_json(path: Path, what: str = "", missing: str = "", error: type = SpsmError):
    """The JSON held by ``path``; a missing file or one that is not JSON raises ``error`` with one sentence,
    ``what`` before the path (``"generated graph "``) and ``missing`` after "does not exist" (a reason)."""
    try:
        return json.loads(Path(path).read_text())
    except FileNotFoundError:
        raise error(f"{what}{path} does not exist{missing}.") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise error(f"{what}{path} is not valid JSON ({exc}).") from None
