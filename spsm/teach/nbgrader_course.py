"""``spsm course --nbgrader DIR``: the course as an nbgrader course directory, one assignment per notebook.

Each notebook with checked exercises becomes ``source/<notebook>/<notebook>.ipynb``: the student's cell of each
exercise is a solution cell (the answer inside ``### BEGIN SOLUTION`` regions, ``solution.py``), followed by an
autograded cell that runs the course's check and asserts it, worth 1, 2 or 3 points for a function, module or step
exercise; every lesson cell is read-only.  The release leaves out the answers: the markdown's Answer blocks, and the
listings of spsm's code that a notebook folds as an exercise's answer (their imports stay).  The packaged notebooks
are read, never changed.  nbgrader itself is not needed to write the course, only to run it.
"""

from __future__ import annotations

import ast
import copy
import json
import shutil
from pathlib import Path

import nbformat

from ..data.atomic import atomic_path
from ..data.locate import packaged_notebooks
from ..errors import SpsmError
from .cells import exercise_cells, source_of, without_answers
from .solution import solution_source

SCHEMA = 3
CODE_STUB = "...  # your code here"
TEST_CELL = """from spsm.teach.verdict import verdict

passed, sentence = verdict({id!r}, answer)
assert passed, sentence
"""
CONFIG = f'''"""nbgrader's settings for the spsm course, as ``spsm course --nbgrader`` writes them."""

c = get_config()  # noqa: F821 (nbgrader defines it)
c.CourseDirectory.course_id = "spsm"
# where a solution region was, the student sees the course's own stub
c.ClearSolutions.code_stub = {{"python": {CODE_STUB!r}}}
# a lesson cell may train a module for a minute beside other work: a generous limit per cell (seconds)
c.Execute.timeout = 600
'''


def nbgrader_meta(grade_id: str, solution=False, grade=False, locked=False, points=None) -> dict:
    meta = {"grade": grade, "grade_id": grade_id, "locked": locked, "schema_version": SCHEMA, "solution": solution}
    if points is not None:
        meta["points"] = points
    return meta


def code_cell(cell_id: str, source: str, nbgrader: dict) -> dict:
    return {
        "cell_type": "code",
        "execution_count": None,
        "id": cell_id[:64],
        "metadata": {"nbgrader": nbgrader},
        "outputs": [],
        "source": source,
    }


def folded_listing(code: str) -> bool:
    """A cell showing spsm's own lines folded as an exercise's answer (``show_source(..., folded=...)``)."""
    return "show_source(" in code and "folded=" in code


def imports_of(code: str) -> str:
    try:
        tree = ast.parse(code)
    except SyntaxError:
        return ""
    return "\n".join(ast.unparse(n) for n in tree.body if isinstance(n, (ast.Import, ast.ImportFrom)))


def assignment_notebook(nb: dict, name: str) -> tuple[dict, list]:
    """The nbgrader source version of one course notebook (a JSON dict) and its exercises."""
    found = {e.cell: e for e in exercise_cells(nb)}
    cells = []
    for k, cell in enumerate(nb["cells"]):
        text = source_of(cell)
        if k in found:
            ex = found[k]
            if ex.answer_code is None:
                raise SpsmError(
                    f"{name}: exercise {ex.id} has no answer code (no Answer block above it, no class of that "
                    "name in spsm.course.answers), so its solution cell cannot be written."
                )
            solution = solution_source(text, ex.answer_code)
            cells.append(code_cell(f"{ex.id}-answer", solution, nbgrader_meta(f"{ex.id}-answer", solution=True)))
            test = nbgrader_meta(ex.id, grade=True, locked=True, points=ex.points)
            cells.append(code_cell(f"{ex.id}-check", TEST_CELL.format(id=ex.id), test))
            continue
        lesson = copy.deepcopy(cell)
        lesson.setdefault("metadata", {})["nbgrader"] = nbgrader_meta(f"lesson-{k}", locked=True)
        if cell["cell_type"] == "markdown":
            lesson["source"] = without_answers(text)
        elif cell["cell_type"] == "code":
            if folded_listing(text):
                lesson["source"] = imports_of(text)
                if not lesson["source"]:
                    continue
            lesson["outputs"], lesson["execution_count"] = [], None
        cells.append(lesson)
    out = {key: copy.deepcopy(value) for key, value in nb.items() if key != "cells"}
    out["metadata"].pop("widgets", None)
    out["cells"] = cells
    return out, list(found.values())


def _chosen(notebooks, names) -> list[Path]:
    if not names:
        return notebooks
    picked = [p for p in notebooks if any(p.stem == n or p.stem.startswith(f"{n}_") for n in names)]
    unknown = [n for n in names if not any(p.stem == n or p.stem.startswith(f"{n}_") for p in notebooks)]
    if unknown:
        raise SpsmError(f"--notebooks: no course notebook {', '.join(unknown)}; the notebooks are 00 to 09.")
    return picked


def write_nbgrader_course(folder, notebooks: list[str] | None = None, force: bool = False) -> dict:
    """Write the nbgrader course into ``folder``; returns the assignments, exercises and points written."""
    folder = Path(folder)
    source = packaged_notebooks()
    chosen = _chosen(sorted(source.glob("*.ipynb")), notebooks)
    if folder.exists() and not folder.is_dir():
        raise SpsmError(f"cannot write the nbgrader course into {folder}: it is a file, not a folder.")
    if (folder / "nbgrader_config.py").exists() and not force:
        raise SpsmError(
            f"{folder} already holds an nbgrader course; pass --force to rewrite its nbgrader_config.py and "
            "source/ (its gradebook and submissions stay), or choose another folder."
        )
    if folder.is_dir() and any(folder.iterdir()) and not (folder / "nbgrader_config.py").exists():
        raise SpsmError(f"{folder} is not empty and holds no nbgrader course; choose an empty or new folder.")
    built, skipped = {}, []
    for path in chosen:  # every notebook built before any file is written
        try:
            nb = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError) as exc:
            raise SpsmError(f"cannot read the course notebook {path}: {exc}.") from None
        notebook, found = assignment_notebook(nb, path.stem)
        if found:
            built[path.stem] = (notebook, found)
        else:
            skipped.append(path.stem)
    for name, (notebook, _) in built.items():
        target = folder / "source" / name / f"{name}.ipynb"
        with atomic_path(target) as tmp:
            nbformat.write(nbformat.reads(json.dumps(notebook), as_version=4), tmp)
        glossary = source / "glossary.md"  # the lessons link to it
        if glossary.is_file():
            with atomic_path(target.parent / glossary.name) as tmp:
                shutil.copyfile(glossary, tmp)
    with atomic_path(folder / "nbgrader_config.py") as tmp:
        tmp.write_text(CONFIG, encoding="utf-8")
    exercises = [e for _, found in built.values() for e in found]
    first = next(iter(built), "<assignment>")
    return {
        "folder": str(folder),
        "assignments": list(built),
        "exercises": len(exercises),
        "points": sum(e.points for e in exercises),
        "without_exercises": skipped,
        "next": f"cd {folder} && nbgrader generate_assignment {first}",
    }
