"""The nbgrader course as written (no kernel runs here): every exercise covered, the answers only in the source
version, the released cells the course's own stubs; the autograded cell's sentence; refusals of bad input."""

from __future__ import annotations

import ast
import json
import re

import pytest

from spsm.cli import main
from spsm.course import check, exercises
from spsm.data.locate import packaged_notebooks
from spsm.teach import write_nbgrader_course
from spsm.teach.solution import solution_source
from spsm.teach.verdict import verdict

POINTS = {"function": 1, "module": 2, "step": 3}


def text(cell) -> str:
    return "".join(cell["source"]) if isinstance(cell["source"], list) else cell["source"]


def course_checks() -> dict[str, list[str]]:
    """notebook stem -> the exercise ids its code cells check, read with a plain regex."""
    found = {}
    for path in sorted(packaged_notebooks().glob("*.ipynb")):
        cells = json.loads(path.read_text())["cells"]
        ids = [
            m
            for c in cells
            if c["cell_type"] == "code"
            for m in re.findall(r'^check\("([\w-]+)", answer\)', text(c), re.M)
        ]
        if ids:
            found[path.stem] = ids
    return found


@pytest.fixture(scope="module")
def course(tmp_path_factory):
    folder = tmp_path_factory.mktemp("course")
    result = write_nbgrader_course(folder)
    return folder, result


def marked(nb, key):
    return {c["metadata"]["nbgrader"]["grade_id"]: c for c in nb["cells"] if c["metadata"].get("nbgrader", {}).get(key)}


def test_every_exercise_with_a_notebook_cell_is_an_assignment_cell(course):
    folder, result = course
    checked = course_checks()
    scopes = {e.id: e.scope for e in exercises()}
    covered = [i for ids in checked.values() for i in ids if i in scopes]
    assert covered, "no exercise found in the notebooks"
    assert result["exercises"] == len(covered)
    assert result["points"] == sum(POINTS[scopes[i]] for i in covered)
    for stem, ids in checked.items():
        nb = json.loads((folder / "source" / stem / f"{stem}.ipynb").read_text())
        tests, solutions = marked(nb, "grade"), marked(nb, "solution")
        for ex_id in ids:
            assert tests[ex_id]["metadata"]["nbgrader"]["points"] == POINTS[scopes[ex_id]]
            assert f"verdict({ex_id!r}, answer)" in text(tests[ex_id])
            assert "### BEGIN SOLUTION" in text(solutions[f"{ex_id}-answer"])
        lessons = [c for c in nb["cells"] if c["metadata"]["nbgrader"]["grade_id"].startswith("lesson-")]
        assert all(c["metadata"]["nbgrader"]["locked"] for c in lessons)
    assert result["assignments"] == list(checked)


def released(nb):
    """The student's version as nbgrader's own ClearSolutions makes it, with the course's code stub."""
    import nbformat
    from nbgrader.preprocessors import ClearSolutions

    stub = ClearSolutions(code_stub={"python": "...  # your code here"})
    out, _ = stub.preprocess(nbformat.reads(json.dumps(nb), as_version=4), {"language": "python"})
    return out


def test_the_release_holds_no_answer_and_the_students_stubs(course):
    folder, _ = course
    for path in sorted(packaged_notebooks().glob("*.ipynb")):
        target = folder / "source" / path.stem / f"{path.stem}.ipynb"
        if not target.exists():
            continue
        source = json.loads(target.read_text())
        release = released(source)
        whole = "\n".join(text(c) for c in release.cells)
        assert "BEGIN SOLUTION" not in whole and "<summary>Answer</summary>" not in whole
        assert "folded=" not in whole  # spsm's listing of an exercise's answer
        shown = [ln.strip() for ln in whole.splitlines() if ln.strip()]
        shown_pairs = set(zip(shown, shown[1:]))
        for ex_id, cell in marked(source, "solution").items():
            regions = re.findall(r"### BEGIN SOLUTION\n(.*?)### END SOLUTION", text(cell), re.S)
            for block in regions:  # no two lines of an answer one after the other anywhere in the release
                lines = [ln.strip() for ln in block.splitlines() if ln.strip()]
                leaked = [pair for pair in zip(lines, lines[1:]) if pair in shown_pairs]
                leaked += [line for line in lines[:1] if len(lines) == 1 and len(line) > 24 and line in shown]
                assert not leaked, f"{path.stem} {ex_id}: the release shows {leaked[0]}"
            student = text(next(c for c in release.cells if c.metadata.get("nbgrader", {}).get("grade_id") == ex_id))
            tree = ast.parse(student)  # the student's cell runs as it is, and defines what the course's stub does
            names = {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
            assert names and "answer = None" in student


def test_a_solution_region_keeps_the_stubs_own_lines():
    stub = "def f(x, y):\n    a, b = x  # a note\n    ...  # the rest\n\n\n"
    stub += 'answer = None  # answer = f, once written\ncheck("e", answer)\n'
    answer = "import math\n\ndef f(x, y):\n    a, b = x\n    return math.hypot(a, b) + y\n"
    got = solution_source(stub, answer)
    assert 'check("e"' not in got
    assert "    a, b = x  # a note\n    # the rest\n    ### BEGIN SOLUTION\n    return math.hypot(a, b) + y\n" in got
    assert got.index("import math") < got.index("def f")
    assert got.rstrip().endswith("### BEGIN SOLUTION\nanswer = f\n### END SOLUTION")
    scope = {}
    exec(got, scope)
    assert scope["answer"](((3, 4)), 1) == 6


def test_a_stub_that_does_not_match_its_answer_gets_the_whole_answer():
    stub = "from x import y\n\ndef g():\n    ...\n\nanswer = None\n"
    got = solution_source(stub, "def h():\n    return 1\n")
    assert got.startswith("from x import y\n") and "def g" not in got
    assert "### BEGIN SOLUTION\ndef h():\n    return 1\n### END SOLUTION" in got and "answer = h" in got


def test_the_autograded_cells_sentence_is_the_checks_first_line(capsys):
    def rooted(num_parts, contacts, grounded):  # a usual slip: any grounded part is enough
        return bool(grounded)

    passed, sentence = verdict("root-reachability", rooted)
    shown = capsys.readouterr().out
    assert not passed and not check("root-reachability", rooted, verbose=False)
    assert shown.splitlines()[0] == sentence and sentence.startswith("root-reachability — ")
    assert "Hint" in shown or len(shown.splitlines()) > 1  # the details stay above the sentence
    passed, sentence = verdict("root-reachability", None)
    assert not passed and "not answered" in sentence


def spsm(capsys, *argv) -> tuple[int, str, str]:
    """The command line in this process: (exit code, stdout, stderr)."""
    capsys.readouterr()
    code = main([*argv, "--quiet"])
    out = capsys.readouterr()
    return code, out.out, out.err


def test_bad_input_is_refused_before_anything_is_written(tmp_path, capsys):
    busy = tmp_path / "busy"
    busy.mkdir()
    (busy / "notes.txt").write_text("mine")
    code, _, err = spsm(capsys, "course", "--nbgrader", str(busy))
    assert code == 2 and "not empty" in err and sorted(p.name for p in busy.iterdir()) == ["notes.txt"]
    code, _, err = spsm(capsys, "course", "--nbgrader", str(tmp_path / "c"), "--notebooks", "42")
    assert code == 2 and "42" in err and not (tmp_path / "c").exists()
    code, _, err = spsm(capsys, "course", "--grade", str(tmp_path / "missing"))
    assert code == 2 and "missing" in err
    broken = tmp_path / "class" / "ana"
    broken.mkdir(parents=True)
    (broken / "00_tour.ipynb").write_text("{not json")
    code, _, err = spsm(capsys, "course", "--grade", str(tmp_path / "class"))
    assert code == 2 and "00_tour.ipynb" in err and not (tmp_path / "class" / "grades.csv").exists()
    code, _, err = spsm(capsys, "course", "--html", str(tmp_path / "s"), "--grade", str(tmp_path / "class"))
    assert code == 2 and "one of them" in err


def test_an_existing_course_is_rewritten_only_with_force(tmp_path, capsys):
    first = write_nbgrader_course(tmp_path / "c", notebooks=["08"])
    assert first["assignments"] == ["08_evaluation"]
    code, _, err = spsm(capsys, "course", "--nbgrader", str(tmp_path / "c"), "--notebooks", "08")
    assert code == 2 and "--force" in err
    code, out, _ = spsm(capsys, "course", "--nbgrader", str(tmp_path / "c"), "--notebooks", "08", "--force", "--json")
    again = json.loads(out.strip().splitlines()[-1])
    assert code == 0 and again["assignments"] == "08_evaluation" and again["points"] == 1
