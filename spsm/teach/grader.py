"""``spsm course --grade SUBMISSIONS_DIR``: a class's notebooks graded by the course's checks, without nbgrader.

``SUBMISSIONS_DIR`` holds one folder per student (nbgrader's ``submitted/`` has that layout), each with notebooks at
any depth.  Every notebook runs in a fresh kernel, cell after cell, each cell with a time limit; a cell that fails or
runs out of time does not stop the others.  In place of each exercise's check (the course's own
``check("<id>", answer)`` line, or the autograded cell of an nbgrader notebook) the grader runs the check itself and
reads back its verdict, so an edited check cell changes nothing.  The rows go to ``grades.csv`` in the folder.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

from ..errors import SpsmError
from .cells import CHECK_LINE, exercise_cells, source_of
from .grade_table import points_of, write_csv
from .verdict import MARK

RECORD_CELL = 'from spsm.teach.verdict import record as _spsm_record\n\n_spsm_record({id!r}, globals().get("answer"))\n'
RECORD_KEY = "spsm_grader"
VERDICT_LINE = re.compile("^" + re.escape(MARK) + r"(\{.*\})$", re.MULTILINE)


def submissions(folder) -> list[tuple[str, Path]]:
    """(student, notebook) for every notebook under ``folder/<student>/``, in order; checked before any runs."""
    folder = Path(folder)
    if not folder.is_dir():
        raise SpsmError(f"--grade: {folder} is not a folder of submissions (one folder per student).")
    found = [
        (student.name, nb)
        for student in sorted(p for p in folder.iterdir() if p.is_dir() and not p.name.startswith("."))
        for nb in sorted(student.rglob("*.ipynb"))
        if ".ipynb_checkpoints" not in nb.parts
    ]
    if not found:
        raise SpsmError(f"--grade: no notebook in {folder}/<student>/ (one folder per student, notebooks inside).")
    return found


def read_notebook(path: Path):
    import nbformat

    try:
        return nbformat.read(path, as_version=4)
    except Exception as exc:  # not JSON, not a notebook: one sentence naming the file
        raise SpsmError(f"--grade: {path} is not a readable notebook ({type(exc).__name__}: {exc}).") from None


def with_record_cells(nb) -> tuple[object, list[str]]:
    """The notebook with the grader's check after each exercise; the exercise ids in order."""
    import nbformat

    ids, cells, points = [], [], points_of()
    known = {e.cell: e.id for e in exercise_cells(nb)}
    for k, cell in enumerate(nb.cells):
        marks = cell.get("metadata", {}).get("nbgrader", {})
        if cell.cell_type == "code" and marks.get("grade") and marks.get("grade_id") in points:
            ex_id, keep = marks["grade_id"], False  # an nbgrader check cell: the grader's check replaces it
        elif k in known:
            ex_id, keep = known[k], True
            cell.source = CHECK_LINE.sub("", source_of(cell)).rstrip() + "\n"
        else:
            cells.append(cell)
            continue
        if keep:
            cells.append(cell)
        record = nbformat.v4.new_code_cell(RECORD_CELL.format(id=ex_id))
        record.metadata[RECORD_KEY] = ex_id  # only these cells' output is read back: a student's print is not
        cells.append(record)
        ids.append(ex_id)
    nb.cells = cells
    return nb, ids


def verdicts(nb) -> dict:
    """The verdicts the grader's own cells printed, by exercise id."""
    found = {}
    for cell in nb.cells:
        ex_id = cell.get("metadata", {}).get(RECORD_KEY)
        printed = "".join(
            out.get("text", "")
            for out in cell.get("outputs", [])
            if out.get("output_type") == "stream" and out.get("name") == "stdout"
        )
        rows = [json.loads(line) for line in VERDICT_LINE.findall(printed)] if ex_id else []
        if rows and rows[-1].get("exercise") == ex_id:
            found[ex_id] = rows[-1]
    return found


def grade_notebook(path: Path, timeout: float) -> list[dict]:
    """Run one notebook in a fresh kernel with the grader's checks; one row per exercise it holds."""
    from nbclient import NotebookClient
    from nbclient.exceptions import DeadKernelError

    nb, ids = with_record_cells(read_notebook(path))
    if not ids:
        return []
    client = NotebookClient(
        nb,
        timeout=timeout,
        allow_errors=True,
        interrupt_on_timeout=True,
        resources={"metadata": {"path": str(path.parent)}},
    )
    stopped = None
    try:
        client.execute()
    except DeadKernelError:
        stopped = "the kernel died before its check ran (a cell above crashed it)."
    except Exception as exc:  # a kernel that cannot start or answer: every exercise of the notebook says so
        stopped = f"the notebook could not be run ({type(exc).__name__}: {exc})."
    got = verdicts(nb)
    missing = stopped or "its check did not run (a cell above it ran out of time)."
    return [
        got.get(ex_id, {"exercise": ex_id, "passed": False, "seconds": 0.0, "sentence": f"{ex_id} — {missing}"})
        for ex_id in ids
    ]


def grade_submissions(folder, timeout: float = 600.0, progress: bool = True) -> dict:
    """Grade every student's notebooks; writes ``folder/grades.csv`` and returns the rows and where they went."""
    if not timeout > 0:
        raise SpsmError(f"--timeout must be a positive number of seconds, got {timeout}.")
    found = submissions(folder)
    for _, path in found:  # every file read before any runs: a bad one is refused first
        read_notebook(path)
    rows = []
    for student, path in found:
        if progress:
            print(f"grading {student}: {path.name}", flush=True)
        for row in grade_notebook(path, timeout):
            rows.append({"student": student, "notebook": path.stem, **row})
    target = Path(folder) / "grades.csv"
    write_csv(rows, target)
    return {"grades": str(target), "rows": rows}
