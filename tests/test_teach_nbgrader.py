"""The real nbgrader end to end on the generated course: generate_assignment, three submissions made here (the
answer key filled in, typical slips, untouched), autograde, the scores read from nbgrader's gradebook; then
``spsm course --grade`` on the same submissions gives the same verdicts.

One light notebook is graded (03: its exercises are of every scope, and its lessons train for seconds); notebook 09
and the slower ones stay out.  The slow part, nbgrader and the grader on three notebooks each, is one fixture.
"""

from __future__ import annotations

import csv
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest

from spsm.course import exercises
from spsm.data.locate import packaged_notebooks
from spsm.teach import write_nbgrader_course

LIGHT = ["03"]
# the slips submission: these exercises get a usual slip, every other one the answer key (exercise: right, slip)
SLIPS = {
    "where-log-likelihood": ("return picks + np.log(1 - p_continue[-1])", "return picks"),  # the stop forgotten
    "where-module": ("return -F.logsigmoid(-cont)", "return -F.logsigmoid(cont)"),  # the stop's sign flipped
}
STUDENTS = ("keen", "slips", "idle")


def text(cell) -> str:
    return "".join(cell["source"]) if isinstance(cell["source"], list) else cell["source"]


def nbgrader_marks(cell) -> dict:
    return cell.get("metadata", {}).get("nbgrader", {})


def submission(source: dict, release: dict, student: str) -> dict:
    """The release notebook as a student hands it in: untouched, the answer key typed in, or with slips."""
    key = {nbgrader_marks(c)["grade_id"]: text(c) for c in source["cells"] if nbgrader_marks(c).get("solution")}
    nb = json.loads(json.dumps(release))
    for cell in nb["cells"]:
        marks = nbgrader_marks(cell)
        if student == "idle" or not marks.get("solution"):
            continue
        code = key[marks["grade_id"]]
        right, slip = SLIPS.get(marks["grade_id"].removesuffix("-answer"), (None, None))
        if student == "slips" and right:
            assert right in code, f"the answer key of {marks['grade_id']} changed: no {right!r}"
            code = code.replace(right, slip)
        cell["source"] = code
    return nb


def run(argv, cwd, env, timings, label):
    start = time.perf_counter()
    out = subprocess.run(argv, cwd=cwd, env=env, capture_output=True, text=True)
    timings[label] = time.perf_counter() - start
    assert out.returncode == 0, f"{label} failed:\n{out.stdout[-3000:]}\n{out.stderr[-3000:]}"
    return out


@pytest.fixture(scope="module")
def graded(tmp_path_factory):
    from nbgrader.api import Gradebook

    root = tmp_path_factory.mktemp("nbgrader")
    course = root / "course"
    written = write_nbgrader_course(course, notebooks=LIGHT)
    bin_dir = str(Path(sys.executable).parent)  # nbgrader runs alembic from PATH
    env = {
        **os.environ,
        "PATH": bin_dir + os.pathsep + os.environ.get("PATH", ""),
        "JUPYTER_CONFIG_DIR": str(root / "jupyter-config"),  # no teacher's own nbgrader_config.py
        "OMP_NUM_THREADS": "1",
    }
    nbgrader = [sys.executable, "-m", "nbgrader"]
    timings = {}
    for name in written["assignments"]:
        run([*nbgrader, "generate_assignment", name], course, env, timings, f"generate_assignment {name}")
        source = json.loads((course / "source" / name / f"{name}.ipynb").read_text())
        release = json.loads((course / "release" / name / f"{name}.ipynb").read_text())
        for student in STUDENTS:
            target = course / "submitted" / student / name / f"{name}.ipynb"
            target.parent.mkdir(parents=True)
            target.write_text(json.dumps(submission(source, release, student)))
        run([*nbgrader, "autograde", name], course, env, timings, f"autograde {name}")
    scores = {}
    with Gradebook(f"sqlite:///{course / 'gradebook.db'}") as gb:
        for name in written["assignments"]:
            for student in STUDENTS:
                for grade in gb.find_submission_notebook(name, name, student).grades:
                    scores[student, grade.name] = (grade.score, grade.max_score)
    grade = [sys.executable, "-m", "spsm", "course", "--grade", str(course / "submitted"), "--json", "--quiet"]
    out = run(grade, root, env, timings, "spsm course --grade")
    with open(course / "submitted" / "grades.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    print("seconds:", json.dumps(timings))  # shown with pytest -s
    return {"course": course, "written": written, "scores": scores, "rows": rows, "grade_json": out.stdout}


def graded_exercises(written) -> dict[str, str]:
    scopes = {e.id: e.scope for e in exercises()}
    return {e.id: scopes[e.id] for e in exercises() if any(e.notebook == n for n in LIGHT)}


def test_the_light_notebooks_hold_every_scope(graded):
    assert set(graded_exercises(graded["written"]).values()) == {"function", "module", "step"}
    assert set(SLIPS) < set(graded_exercises(graded["written"]))


def test_the_gradebook_gives_full_marks_the_right_answers_points_and_zero(graded):
    scores, ids = graded["scores"], graded_exercises(graded["written"])
    assert {ex for _, ex in scores} == set(ids)
    for ex in ids:
        score, most = scores["keen", ex]
        assert most > 0 and score == most, ex
        assert scores["slips", ex][0] == (0 if ex in SLIPS else most), ex
        assert scores["idle", ex][0] == 0, ex
    total = sum(most for (student, _), (_, most) in scores.items() if student == "keen")
    right = sum(s for (student, ex), (s, _) in scores.items() if student == "slips")
    assert 0 < right < total


def test_grade_gives_the_gradebooks_verdicts(graded):
    rows = graded["rows"]
    got = {(r["student"], r["exercise"]): r["passed"] == "True" for r in rows}
    want = {key: score == most for key, (score, most) in graded["scores"].items()}
    assert got == want
    assert all(float(r["seconds"]) > 0 and r["sentence"].startswith(f"{r['exercise']} — ") for r in rows)
    summary = json.loads(graded["grade_json"].strip().splitlines()[-1])
    assert summary["rows"] == len(rows) and summary["passed"] == sum(want.values())


def test_a_failed_autograded_cell_shows_the_checks_sentence(graded):
    sentences = {(r["student"], r["exercise"]): r["sentence"] for r in graded["rows"]}
    for name in graded["written"]["assignments"]:
        nb = json.loads((graded["course"] / "autograded" / "slips" / name / f"{name}.ipynb").read_text())
        for cell in nb["cells"]:
            ex = nbgrader_marks(cell).get("grade_id")
            if not nbgrader_marks(cell).get("grade") or ex not in SLIPS:
                continue
            errors = [o for o in cell["outputs"] if o["output_type"] == "error"]
            printed = "".join(text({"source": o["text"]}) for o in cell["outputs"] if o["output_type"] == "stream")
            assert errors and errors[0]["ename"] == "AssertionError"
            assert errors[0]["evalue"] == printed.splitlines()[0] == sentences["slips", ex]
            # the whole sentence, which ends by saying how to ask for a hint
            assert errors[0]["evalue"].startswith(f"{ex} — ") and f"spsm.course.hint({ex!r}, 1)" in printed


def test_the_release_is_the_course_without_its_answers(graded):
    course = graded["course"]
    for name in graded["written"]["assignments"]:
        source = json.loads((course / "source" / name / f"{name}.ipynb").read_text())
        release = json.loads((course / "release" / name / f"{name}.ipynb").read_text())
        lesson = json.loads((packaged_notebooks() / f"{name}.ipynb").read_text())
        whole = "\n".join(text(c) for c in release["cells"])
        assert "SOLUTION" not in whole and "<summary>Answer</summary>" not in whole
        stubs = {
            c["metadata"]["nbgrader"]["grade_id"]: text(c)
            for c in release["cells"]
            if nbgrader_marks(c).get("solution")
        }
        for cell in source["cells"]:
            marks = nbgrader_marks(cell)
            if not marks.get("solution"):
                continue
            answer = [
                ln.strip() for ln in text(cell).split("### BEGIN SOLUTION")[1].split("### END SOLUTION")[0].splitlines()
            ]
            assert not [ln for ln in answer if len(ln) > 24 and ln in whole], marks["grade_id"]
            ex = marks["grade_id"].removesuffix("-answer")
            course_cell = next(
                text(c) for c in lesson["cells"] if f'check("{ex}", answer)' in text(c) and "if " not in text(c)
            )
            mine = [ln for ln in stubs[marks["grade_id"]].splitlines() if ln.strip()]
            for ln in course_cell.splitlines():  # the course's own stub, line for line (its `...` notes as comments)
                if ln.strip() and not ln.startswith("check(") and ln.strip() not in ("...",):
                    assert any(ln.split("...")[-1].strip() in m for m in mine), (ex, ln)
