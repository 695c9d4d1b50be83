"""``spsm course DIR``: copy the packaged notebooks (with their outputs), their
glossary and ``sanitize.cfg`` into DIR.

A copy a student may have edited is never overwritten without ``force``; a file that is byte for
byte the packaged one is left as it is.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from ..data.atomic import atomic_path
from ..data.locate import packaged_notebooks
from ..errors import SpsmError

DEFAULT_DIR = Path("spsm-course")
FIRST = "00_tour.ipynb"


class CourseExists(SpsmError):
    """A course file in the target folder differs from the packaged one and ``force`` was not given."""


def course_files() -> list[Path]:
    """The packaged notebooks, in course order, then the glossary they link to and ``sanitize.cfg``."""
    source = packaged_notebooks()
    files = sorted(source.glob("*.ipynb")) + [source / "glossary.md", source / "sanitize.cfg"]
    missing = [f.name for f in files if not f.is_file()]
    if not any(f.suffix == ".ipynb" for f in files) or missing:
        raise SpsmError(
            f"the packaged notebooks in {source} are incomplete (missing: "
            f"{', '.join(missing) or 'every notebook'}); reinstall spsm."
        )
    return files


def install_course(folder=DEFAULT_DIR, force: bool = False) -> dict:
    """Copy the course into ``folder``; returns the folder, the files copied and kept, and the open command."""
    folder = Path(folder)
    files = course_files()
    if folder.exists() and not folder.is_dir():
        raise SpsmError(f"cannot put the course in {folder}: it is a file, not a folder.")
    # check every file before writing any, so a refusal leaves the folder as it was
    for f in files:
        target = folder / f.name
        if target.exists() and not force and target.read_bytes() != f.read_bytes():
            raise CourseExists(
                f"{target} differs from the packaged {f.name} (an edited copy?); "
                "pass --force to overwrite it, or choose another folder."
            )
    copied, kept = [], []
    for f in files:
        target = folder / f.name
        if target.exists() and target.read_bytes() == f.read_bytes():
            kept.append(str(target))
            continue
        with atomic_path(target, suffix=f.suffix) as tmp:
            shutil.copyfile(f, tmp)
        copied.append(str(target))
    return {"folder": str(folder), "copied": copied, "unchanged": kept, "open": open_command(folder)}


def open_command(folder) -> str:
    """The one line that opens the course in JupyterLab."""
    return f"jupyter lab {Path(folder) / FIRST}"
