"""The course's exercises as its notebooks hold them, read by the course's own convention.

An exercise is a markdown cell opening ``### Exercise: …`` (its hint and its answer in ``<details>`` blocks), then,
a few cells on, the code cell where the student writes and ends on ``check("<exercise-id>", answer)``.  This file
finds those cells and the answer code: the Answer block's Python, or else the answer key's classes
(``spsm.course.answers``) that the student's cell names.
"""

from __future__ import annotations

import ast
import inspect
import re
from dataclasses import dataclass

from ..course import answers as answer_key
from ..course import exercises

# the student's last line: check("<id>", answer) (also with the answer spelt as another name)
CHECK_LINE = re.compile(r"""^check\(\s*["']([\w-]+)["']\s*,\s*answer\s*\)\s*$""", re.MULTILINE)
ANSWER_BLOCK = re.compile(r"<details>\s*<summary>\s*Answer\s*</summary>(.*?)</details>", re.DOTALL | re.IGNORECASE)
PYTHON_FENCE = re.compile(r"```python\n(.*?)```", re.DOTALL)
EXERCISE_HEADING = re.compile(r"^#+\s*Exercise\b", re.MULTILINE)
# points per scope: a function is one equation, a module several, a step a whole loop (not in the paper)
POINTS = {"function": 1, "module": 2, "step": 3}


@dataclass(frozen=True)
class ExerciseCell:
    """One exercise of a notebook: its id and scope, its code cell and heading cell (indices), the answer code."""

    id: str
    scope: str
    cell: int
    heading: int | None
    answer_code: str | None  # None: neither the notebook nor the answer key holds code for it

    @property
    def points(self) -> int:
        return POINTS[self.scope]


def source_of(cell) -> str:
    src = cell["source"]
    return "".join(src) if isinstance(src, list) else src


def checked_id(code: str) -> str | None:
    """The exercise a code cell checks, if it ends on the course's ``check("<id>", answer)``."""
    found = CHECK_LINE.findall(code)
    return found[-1] if found else None


def answer_blocks(markdown: str) -> list[str]:
    """The Python of a markdown cell's Answer blocks."""
    return [code for block in ANSWER_BLOCK.findall(markdown) for code in PYTHON_FENCE.findall(block)]


def without_answers(markdown: str) -> str:
    """The markdown with its Answer blocks taken out (the hints stay)."""
    return ANSWER_BLOCK.sub("", markdown)


def defined_names(code: str) -> set[str]:
    """The top-level functions and classes a piece of code defines (none if it does not parse)."""
    try:
        tree = ast.parse(code)
    except SyntaxError:
        return set()
    return {n.name for n in tree.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}


def key_code(names: set[str]) -> str | None:
    """The answer key's classes of these names, after the key's own imports, as one piece of code."""
    classes = [obj for name, obj in vars(answer_key).items() if name in names and inspect.isclass(obj)]
    if not classes:
        return None
    tree = ast.parse(inspect.getsource(answer_key))
    imports = [
        ast.unparse(n)
        for n in tree.body
        if isinstance(n, (ast.Import, ast.ImportFrom)) and not (isinstance(n, ast.ImportFrom) and n.level)
        if not (isinstance(n, ast.ImportFrom) and n.module == "__future__")
    ]
    return "\n".join(imports) + "\n\n\n" + "\n\n".join(inspect.getsource(c) for c in classes)


def answer_code_for(stub: str, markdown: list[str]) -> str | None:
    """The answer to a stub: the last Answer block above it that defines what the stub defines, else the key's."""
    wanted = defined_names(stub)
    for text in reversed(markdown):
        for code in answer_blocks(text):
            if wanted and wanted <= defined_names(code):
                return code
    return key_code(wanted)


def exercise_cells(nb) -> list[ExerciseCell]:
    """Every checked exercise of a notebook (an ``nbformat`` node or its JSON dict), in cell order."""
    scopes = {e.id: e.scope for e in exercises()}
    found, heading = [], None
    for k, cell in enumerate(nb["cells"]):
        text = source_of(cell)
        if cell["cell_type"] == "markdown":
            if EXERCISE_HEADING.search(text):
                heading = k
            continue
        ex_id = checked_id(text)
        if cell["cell_type"] != "code" or ex_id not in scopes:
            continue
        start = heading if heading is not None else k
        above = [source_of(c) for c in nb["cells"][start:k] if c["cell_type"] == "markdown"]
        found.append(ExerciseCell(ex_id, scopes[ex_id], k, heading, answer_code_for(text, above)))
        heading = None
    return found
