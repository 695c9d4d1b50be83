"""A run's record on disk: ``<out>/run.json`` = ``{"command", "argv", "files", "record"}``.

``files`` lists every file the run wrote, relative to ``<out>`` (``run.json`` itself last); ``record``
holds what the run knows of itself (options, checkpoints, per-shape details, seconds), with its paths
relative to ``<out>`` too, so a folder moved elsewhere still reads right.  Written atomically.
"""

from __future__ import annotations

import json
from pathlib import Path

from ..data.atomic import atomic_path

RUN_FILE = "run.json"


def relative(value, out: Path):
    """``value`` with every string that is a path inside ``out`` made relative to it (dicts and lists walked)."""
    if isinstance(value, dict):
        return {k: relative(v, out) for k, v in value.items()}
    if isinstance(value, list):
        return [relative(v, out) for v in value]
    if isinstance(value, str) and value.startswith(str(out) + "/"):
        return str(Path(value).relative_to(out))
    return value


def write_manifest(out, command: str, argv, files, record: dict) -> dict:
    """Write ``<out>/run.json`` and return its content."""
    out = Path(out)
    listed = [str(Path(f).relative_to(out)) for f in files]
    manifest = {
        "command": command,
        "argv": list(argv),
        "files": [*listed, RUN_FILE],
        "record": relative(record, out),
    }
    with atomic_path(out / RUN_FILE, suffix=".json") as tmp:
        Path(tmp).write_text(json.dumps(manifest, indent=1) + "\n")
    return manifest
