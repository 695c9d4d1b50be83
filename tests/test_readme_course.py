"""The README's Start-here table: one row per notebook, and its exercise counts are the course's own."""

import re
from collections import Counter
from pathlib import Path

from spsm.course import exercises

ROOT = Path(__file__).resolve().parent.parent


def _rows() -> dict[str, list[str]]:
    readme = (ROOT / "README.md").read_text()
    rows = re.findall(r"^\| \[(\d\d)_[a-z_]+\]\(notebooks/[^)]+\) \| (.*) \|$", readme, re.M)
    return {nb: [c.strip() for c in rest.split(" | ")] for nb, rest in rows}


def test_every_notebook_has_a_row():
    notebooks = sorted(p.name[:2] for p in (ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))
    assert sorted(_rows()) == notebooks


def test_the_exercise_column_counts_the_course_exercises():
    counts, scopes = Counter(), {}
    for e in exercises():
        counts[e.notebook] += 1
        scopes.setdefault(e.notebook, set()).add(e.scope)
    for nb, cells in _rows().items():
        column = cells[3]  # what you learn, paper, min, checked exercises, live kernel
        if counts[nb] == 0:
            assert column == "–", f"notebook {nb} has no exercise, the README says {column!r}"
            continue
        number = int(column.split()[0])
        assert number == counts[nb], f"notebook {nb}: the README counts {number} exercises, the course has {counts[nb]}"
        named = set(re.findall(r"function|module|step", column)) or {"function"}
        assert named == scopes[nb], f"notebook {nb}: the README names scopes {named}, the course's are {scopes[nb]}"
