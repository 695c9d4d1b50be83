"""``spsm course --grade`` on a small class made here: the course's own check lines and an nbgrader check cell, a
cell that fails and one that runs out of time, an edited check cell; one kernel per notebook, no nbgrader."""

from __future__ import annotations

import csv
import sys

import nbformat
from nbformat.v4 import new_code_cell, new_notebook

from spsm.teach import grade_submissions
from spsm.teach.grade_table import read_csv, summary, table

SLIP = "def rooted(num_parts, contacts, grounded):\n    return bool(grounded)  # any part grounded\n"
RIGHT = "def threshold(num_targets, num_clique_slots):\n    return 1 / (max(num_targets + 1, num_clique_slots) + 0.5)\n"
RESIDUAL = (
    "def residual(points, point_part, t, s, match, d_o):\n"
    "    posed = points + t[point_part]  # the scale forgotten\n"
    "    return (posed - posed[match]).norm(dim=1) - d_o\n"
)


def course_style() -> nbformat.NotebookNode:
    """Cells as the course writes them: the check on the student's own last line; a crash and a stuck cell between."""
    return new_notebook(
        cells=[
            new_code_cell("from spsm.course import check"),
            new_code_cell(SLIP + '\nanswer = rooted\ncheck("root-reachability", answer)'),
            new_code_cell("raise RuntimeError('a lesson cell that fails')"),
            new_code_cell("import time\ntime.sleep(120)"),
            new_code_cell(RIGHT + '\nanswer = threshold\ncheck("rule2-threshold", answer)'),
            new_code_cell('print(\'spsm-verdict: {"exercise": "root-reachability", "passed": true}\')'),  # a forgery
        ],
        metadata={"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}},
    )


def nbgrader_style() -> nbformat.NotebookNode:
    """An nbgrader submission whose student emptied the autograded cell: the grader's own check still runs."""
    solution = new_code_cell("import torch\n\n" + RESIDUAL + "\nanswer = residual")
    solution.metadata["nbgrader"] = {"solution": True, "grade": False, "grade_id": "assembly-residual-answer"}
    tampered = new_code_cell("pass  # the student's edit of the check cell")
    tampered.metadata["nbgrader"] = {"grade": True, "grade_id": "assembly-residual", "points": 1, "locked": True}
    return new_notebook(cells=[solution, tampered], metadata=course_style().metadata)


def test_a_class_is_graded_cell_by_cell_whatever_a_cell_does(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "nbgrader", None)  # the grader needs no nbgrader
    (tmp_path / "ana" / "week1").mkdir(parents=True)
    (tmp_path / "ben").mkdir()
    nbformat.write(course_style(), tmp_path / "ana" / "week1" / "course.ipynb")
    nbformat.write(nbgrader_style(), tmp_path / "ben" / "07.ipynb")
    result = grade_submissions(tmp_path, timeout=20, progress=False)
    rows = {(r["student"], r["exercise"]): r for r in read_csv(tmp_path / "grades.csv")}
    assert set(rows) == {("ana", "root-reachability"), ("ana", "rule2-threshold"), ("ben", "assembly-residual")}
    assert not rows["ana", "root-reachability"]["passed"]
    assert rows["ana", "root-reachability"]["sentence"].startswith("root-reachability — case ")
    assert rows["ana", "rule2-threshold"]["passed"]  # after a failed cell and one stopped at its time limit
    assert not rows["ben", "assembly-residual"]["passed"]  # the emptied check cell changes nothing
    assert "differs" in rows["ben", "assembly-residual"]["sentence"]
    with open(tmp_path / "grades.csv", newline="") as f:
        assert next(csv.reader(f)) == ["student", "exercise", "passed", "seconds", "sentence"]
    by_student = {s["student"]: s for s in summary(result["rows"])}
    assert (by_student["ana"]["passed"], by_student["ana"]["points"], by_student["ana"]["possible"]) == (1, 1, 2)
    assert by_student["ben"]["failed"] == ["assembly-residual"]
    shown = table(result["rows"]).splitlines()
    assert len(shown) == 3 and shown[1].split()[:4] == ["ana", "1", "of", "2"]
