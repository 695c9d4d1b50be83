"""``spsm course --html DIR`` / ``build_site(DIR)``: the course as a static site, to read without Python.

Every notebook is executed afresh (a copy in a scratch folder: the packaged notebooks are only read) with
its widget state kept, and written as one page with its outputs; the glossary and an index (the
README's Start-here table) are pages too, and the notebooks' links to each other and to the glossary
become links between the pages.  The 3D views are three.js scenes drawn from the saved state: they
turn and zoom with the mouse, and controls whose effect needs Python say so under the view
(``widgets.py``).  Every script and style is in ``DIR/static`` (``assets.py``): reading makes no
network request.  The site is built in a temporary folder beside DIR and moved into place whole.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import time
from datetime import UTC, datetime
from pathlib import Path

from ...errors import SpsmError, UnknownNameError
from ..install import course_files

MARK = ".spsm-site"  # in every built site: a folder holding it may be replaced by a new build
BANNER = (
    "A page of the spsm course, executed when this site was built: the outputs are that run's. "
    "The 3D views turn (drag) and zoom (scroll); controls that need Python say so."
)


class SiteExists(SpsmError):
    """The target folder holds something other than an spsm course site and ``force`` was not given."""


def choose(names, available: list[Path]) -> list[Path]:
    """The notebooks named (``"01"``, ``"01_toy_data_and_slots"`` or its file name), in course order; all for None."""
    if names is None:
        return available
    chosen = set()
    for name in names:
        name = str(name).strip().removesuffix(".ipynb").removesuffix(".html")
        hits = [p for p in available if p.stem == name or p.stem.split("_", 1)[0] == name]
        if len(hits) != 1:
            raise UnknownNameError(
                f"no course notebook {name!r}; choose from {', '.join(p.stem for p in available)} (or their numbers)."
            )
        chosen.add(hits[0])
    return [p for p in available if p in chosen]


def _check_target(folder: Path, force: bool) -> None:
    if folder.exists() and not folder.is_dir():
        raise SpsmError(f"cannot build the course site in {folder}: it is a file, not a folder.")
    if folder.is_dir() and any(folder.iterdir()) and not (folder / MARK).is_file() and not force:
        raise SiteExists(
            f"{folder} is not empty and holds no spsm course site; choose another folder or pass --force to replace it."
        )


def _move_into_place(build: Path, folder: Path) -> None:
    """``build`` becomes ``folder``; an older site there is removed only once the new one is in place."""
    if not folder.exists():
        os.replace(build, folder)
        return
    old = Path(tempfile.mkdtemp(prefix=f".{folder.name}.old.", dir=folder.parent))
    os.replace(folder, old / "site")
    try:
        os.replace(build, folder)
    except BaseException:
        os.replace(old / "site", folder)
        raise
    finally:
        shutil.rmtree(old, ignore_errors=True)


def _size(folder: Path) -> int:
    return sum(p.stat().st_size for p in folder.rglob("*") if p.is_file())


def build_site(folder, notebooks=None, force: bool = False, jobs: int | None = None, progress: bool = True) -> dict:
    """Build the course site in ``folder`` (``notebooks``: a subset by name or number; None: all).

    Returns the folder, its pages, the 3D views drawn from saved state, the notes on controls that need
    Python, the site's size in MB and the seconds the build took.
    """
    import nbformat
    from tqdm.auto import tqdm

    from . import index as site_index
    from . import widgets as site_widgets
    from .assets import write_assets
    from .execute import execute_all
    from .render import exporter, render_page

    start = time.perf_counter()
    folder = Path(folder)
    files = course_files()
    chosen = choose(notebooks, [f for f in files if f.suffix == ".ipynb"])
    glossary = next(f for f in files if f.name == "glossary.md")
    _check_target(folder, force)
    jobs = jobs or min(2, os.cpu_count() or 1)
    try:
        folder.absolute().parent.mkdir(parents=True, exist_ok=True)
        build = Path(tempfile.mkdtemp(prefix=f".{folder.name}.build.", dir=folder.absolute().parent))
    except OSError as exc:
        raise SpsmError(f"cannot write the course site beside {folder}: {exc.strerror or exc}.") from None
    try:
        with tempfile.TemporaryDirectory(prefix="spsm-site-run.") as scratch:
            for f in files:  # the whole course, so a notebook finds whatever its neighbours would
                shutil.copyfile(f, Path(scratch) / f.name)
            ran = execute_all([Path(scratch) / p.name for p in chosen], jobs, progress)
            executed = {name: nbformat.read(path, as_version=4) for name, path in ran.items()}

        write_assets(build / "static")
        stems = [p.stem for p in chosen]
        pages = {f"{s}.html" for s in stems} | {"index.html", "glossary.html"}
        titles = {p.stem: site_index.title(executed[p.name], p.stem) for p in chosen}
        html = exporter()
        counts = {"views": 0, "views_3d": 0, "notes": 0}
        unlinked = 0
        for i, stem in enumerate(tqdm(stems, desc="writing pages", unit="page", disable=not progress)):
            nb = executed[f"{stem}.ipynb"]
            for key, value in site_widgets.prepare(nb).items():
                if key in counts:
                    counts[key] += value
            site = {
                "previous": {"href": f"{stems[i - 1]}.html", "title": titles[stems[i - 1]]} if i else None,
                "next": {"href": f"{stems[i + 1]}.html", "title": titles[stems[i + 1]]} if i + 1 < len(stems) else None,
                "banner": BANNER,
            }
            text, lost = render_page(html, nb, titles[stem], site, pages)
            (build / f"{stem}.html").write_text(text, encoding="utf-8")
            unlinked += lost
        built = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC")
        table = site_index.start_here(site_index.readme_text())
        index = site_index.index_notebook([(s, titles[s]) for s in stems], table, built)
        plain = {"previous": None, "next": None, "banner": ""}
        for name, nb in (("index.html", index), ("glossary.html", site_index.glossary_notebook(glossary))):
            text, lost = render_page(html, nb, nb.metadata["title"], plain, pages)
            (build / name).write_text(text, encoding="utf-8")
            unlinked += lost
        (build / MARK).write_text(f"spsm course site, built {built}\n", encoding="utf-8")
        _move_into_place(build, folder)
    except BaseException:
        shutil.rmtree(build, ignore_errors=True)
        raise
    return {
        "folder": str(folder),
        "open": str(folder / "index.html"),
        "pages": sorted(pages),
        "views_3d": counts["views_3d"],
        "notes": counts["notes"],
        "unlinked": unlinked,
        "megabytes": round(_size(folder) / 1e6, 1),
        "seconds": round(time.perf_counter() - start, 1),
    }
