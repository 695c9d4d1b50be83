"""An exercise's code cell made into an nbgrader solution cell: the student's own stub, the answer inside regions.

Each ``...`` body of the stub (a function, or a method of the stub's class) becomes a ``### BEGIN SOLUTION`` /
``### END SOLUTION`` region holding the answer's body, so the released cell is the course's stub again (nbgrader
puts its code stub, ``...  # your code here``, where each region was).  The answer's other lines (imports, helper
functions) go in a region above the stub's first definition, and ``answer = NAME`` in one after ``answer = None``.
The ``check`` line leaves the cell: the autograded cell after it runs the check.
"""

from __future__ import annotations

import ast
import re
import textwrap

from .cells import CHECK_LINE

BEGIN, END = "### BEGIN SOLUTION", "### END SOLUTION"
ANSWER_LINE = re.compile(r"^answer\s*=\s*None\b.*$", re.MULTILINE)
ANSWER_NAME = re.compile(r"#\s*answer\s*=\s*(\w+)")
DEFINITIONS = (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)


def region(lines: list[str], indent: str) -> list[str]:
    body = textwrap.dedent("\n".join(lines)).strip("\n").split("\n")
    return [indent + BEGIN] + [(indent + line) if line.strip() else "" for line in body] + [indent + END]


def _span(lines: list[str], first: ast.stmt, last: ast.stmt) -> list[str]:
    start = min([first.lineno] + [d.lineno for d in getattr(first, "decorator_list", [])])
    return lines[start - 1 : last.end_lineno]


def _body_edit(stub: ast.AST, answer: ast.AST, answer_lines: list[str], stub_lines: list[str]):
    """Replace the stub's body from its first statement the answer does not share; (start, end, new lines)."""
    keep = 0
    for mine, theirs in zip(stub.body, answer.body):
        is_ellipsis = isinstance(mine, ast.Expr) and isinstance(mine.value, ast.Constant) and mine.value.value is ...
        if is_ellipsis or ast.dump(mine) != ast.dump(theirs):
            break
        keep += 1
    if keep >= len(answer.body):
        return None
    first = stub.body[min(keep, len(stub.body) - 1)]
    indent = " " * first.col_offset
    new = region(_span(answer_lines, answer.body[keep], answer.body[-1]), indent)
    said = re.search(r"#.*$", stub_lines[first.lineno - 1]) if keep < len(stub.body) else None
    if said:  # the stub's note on its ``...`` line stays, above the region
        new = [indent + said.group(0)] + new
    start = first.lineno - 1 if keep < len(stub.body) else stub.body[-1].end_lineno
    return start, stub.body[-1].end_lineno, new


def _class_edits(
    stub: ast.ClassDef, answer: ast.ClassDef, answer_lines: list[str], stub_lines: list[str]
) -> list | None:
    mine = {n.name: n for n in stub.body if isinstance(n, DEFINITIONS)}
    theirs = [n for n in answer.body if not (isinstance(n, DEFINITIONS) and n.name in mine)]
    edits = []
    for node in answer.body:
        if isinstance(node, DEFINITIONS) and node.name in mine:
            if type(node) is not type(mine[node.name]):
                return None
            edit = _body_edit(mine[node.name], node, answer_lines, stub_lines)
            edits += [edit] if edit else []
    if theirs:  # members the stub does not have: at the end of the class
        indent = " " * stub.body[-1].col_offset
        end = stub.body[-1].end_lineno
        extra = [line for n in theirs for line in _span(answer_lines, n, n) + [""]]
        edits.append((end, end, [""] + region(extra, indent)))
    return edits


def answer_name(stub: str, answer_defs: dict) -> str:
    """What ``answer`` is set to: the name the stub's comment gives, else the one definition stub and answer share."""
    said = ANSWER_NAME.search(stub)
    if said and said.group(1) in answer_defs:
        return said.group(1)
    shared = [name for name in answer_defs if name in {n.name for n in _definitions(stub)}]
    return shared[-1] if shared else list(answer_defs)[-1]


def _definitions(code: str) -> list:
    return [n for n in ast.parse(code).body if isinstance(n, DEFINITIONS)]


def solution_source(stub: str, answer_code: str) -> str:
    """The solution cell's code: the stub with the answer in solution regions, its ``check`` line removed."""
    stub = CHECK_LINE.sub("", stub).rstrip() + "\n"
    lines, answer_lines = stub.split("\n"), answer_code.split("\n")
    answer_tree = ast.parse(answer_code)
    answer_defs = {n.name: n for n in answer_tree.body if isinstance(n, DEFINITIONS)}
    if not answer_defs:
        raise ValueError("the answer defines no function or class")
    name = answer_name(stub, answer_defs)
    stub_defs = _definitions(stub)
    edits = []
    for node in stub_defs:
        theirs = answer_defs.get(node.name)
        if theirs is None or type(theirs) is not type(node):
            edits = None
            break
        found = (
            _class_edits(node, theirs, answer_lines, lines)
            if isinstance(node, ast.ClassDef)
            else [e for e in [_body_edit(node, theirs, answer_lines, lines)] if e]
        )
        if found is None:
            edits = None
            break
        edits += found
    shared = {n.name for n in stub_defs}
    extra = [n for n in answer_tree.body if not (isinstance(n, DEFINITIONS) and n.name in shared)]
    if edits is None or not stub_defs:  # the stub does not match the answer: the whole answer in one region
        keep = [line for line in lines if line.startswith(("import ", "from "))]
        lines = keep + [""] + region(answer_lines, "") + ["", ""]
        lines += ANSWER_LINE.findall(stub) or []
        edits = []
    elif extra:
        top = min(stub_defs, key=lambda n: n.lineno)
        first = min([top.lineno] + [d.lineno for d in getattr(top, "decorator_list", [])]) - 1
        extra_lines = [line for n in extra for line in _span(answer_lines, n, n) + [""]]
        edits.append((first, first, region(extra_lines, "") + ["", ""]))
    for start, end, new in sorted(edits, key=lambda e: e[0], reverse=True):
        lines[start:end] = new
    text = "\n".join(lines).rstrip()
    setter = "\n".join(region([f"answer = {name}"], ""))
    if ANSWER_LINE.search(text):
        last = list(ANSWER_LINE.finditer(text))[-1]
        text = text[: last.end()] + "\n" + setter + text[last.end() :]
    else:
        text += "\n\n\n" + setter
    return text.rstrip() + "\n"
