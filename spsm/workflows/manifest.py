"""One run per folder: the manifest ``run.json`` names the files a run made and what made them.

Its shape::

    {"format": 1,
     "command": "generate",                  # the spsm command that ran
     "argv": ["spsm", "generate", "-n", "4"],  # the command line, as typed
     "files": ["chair/chair-gen-000.json", ...],  # every file the run made, relative to the folder
     "record": {...}}                        # what the run measured: its rows and their ``run`` provenance

Every reader of a run folder (``spsm compare``, ``run_files``) goes by the manifest, never by what else lies in
the folder.  Before a run writes, ``claim_folder`` refuses a folder that holds another run's files, or files no
run lists; with ``force`` it first removes the files the earlier run's manifest lists (never unlisted files).
"""

from __future__ import annotations

import json
from pathlib import Path

from ..data.atomic import atomic_path, read_json
from ..errors import SpsmError

MANIFEST = "run.json"
FORMAT = 1


def _present(folder: Path) -> list[Path]:
    return sorted(p for p in folder.rglob("*") if p.is_file()) if folder.is_dir() else []


def claim_folder(folder, force: bool = False, replaces: str | None = None) -> Path:
    """Make sure a run may write into ``folder``: empty, absent, or (with ``force``) holding an earlier run's
    files, which are then removed.  Refused in one sentence otherwise, before any work.  ``replaces``: a command
    whose own earlier run the folder may hold and that is replaced without ``force`` (``spsm demo`` into its
    default folder, again and again)."""
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise SpsmError(f"--out {folder} is a file, not a folder.")
    present = _present(folder)
    if not present:
        return folder
    manifest = folder / MANIFEST
    if not manifest.exists():
        raise SpsmError(
            f"--out {folder} holds files of no spsm run (e.g. {present[0].relative_to(folder)}); "
            f"name a new folder or empty it."
        )
    earlier = read_manifest(manifest)
    force = force or (replaces is not None and earlier["command"] == replaces)
    if not force:
        raise SpsmError(
            f"--out {folder} holds the files of an earlier `spsm {earlier['command']}` run; name a new folder, "
            f"or pass --force to remove them first."
        )
    listed = {(folder / f).resolve() for f in earlier["files"]} | {manifest.resolve()}
    unlisted = [p for p in present if p.resolve() not in listed]
    if unlisted:
        raise SpsmError(
            f"--out {folder} holds files its run.json does not list (e.g. {unlisted[0].relative_to(folder)}); "
            f"--force removes only a run's own files: move them or name a new folder."
        )
    for path in present:
        path.unlink()
    for sub in sorted((p for p in folder.rglob("*") if p.is_dir()), key=lambda p: -len(p.parts)):
        if not any(sub.iterdir()):
            sub.rmdir()
    return folder


def relative(value, out: Path):
    """``value`` with every string that is a path inside ``out`` made relative to it (dicts and lists walked), so
    that a record still reads right in a folder moved elsewhere."""
    if isinstance(value, dict):
        return {k: relative(v, out) for k, v in value.items()}
    if isinstance(value, list):
        return [relative(v, out) for v in value]
    if isinstance(value, str) and value.startswith(str(out) + "/"):
        return str(Path(value).relative_to(out))
    return value


def write_manifest(folder, command: str, argv: list[str], files, record: dict) -> Path:
    """Write ``folder/run.json`` (atomically) listing ``files`` (paths inside ``folder``)."""
    folder = Path(folder)
    relative = sorted({str(Path(f).resolve().relative_to(folder.resolve())) for f in files if f is not None})
    relative = [f for f in relative if f != MANIFEST]
    manifest = {"format": FORMAT, "command": command, "argv": list(argv), "files": relative, "record": record}
    with atomic_path(folder / MANIFEST, suffix=".json") as tmp:
        Path(tmp).write_text(json.dumps(manifest, indent=1) + "\n")
    return folder / MANIFEST


def read_manifest(path) -> dict:
    """The manifest of a run folder (or of its ``run.json``), checked for its keys."""
    path = Path(path)
    path = path / MANIFEST if path.is_dir() else path
    manifest = read_json(path, missing=": the folder holds no spsm run")
    missing = [k for k in ("command", "argv", "files", "record") if not isinstance(manifest, dict) or k not in manifest]
    if missing:
        raise SpsmError(f"{path} is not a run manifest (it lacks {', '.join(missing)}).")
    return manifest


def run_files(path, suffix: str | None = None) -> list[Path]:
    """The files a run made (those of ``suffix``, e.g. ".json" for its shapes), as its manifest lists them."""
    path = Path(path)
    folder = path if path.is_dir() else path.parent
    files = [folder / f for f in read_manifest(path)["files"]]
    return [f for f in files if suffix is None or (f.suffix == suffix and f.name != MANIFEST)]
