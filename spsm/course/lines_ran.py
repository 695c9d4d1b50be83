"""Which lines of a student's functions and classes ran: a line tracer watching only their code objects.

``LinesRan(parts)`` takes named functions or classes (a class stands for the methods defined in its own body);
inside ``with counter:`` every line those functions execute is recorded (``sys.settrace``, whose global hook costs
one Python call per function call while it is on, and nothing after), and ``counter.ran(name)`` gives
(lines that ran, lines written) for one part.  Nested functions (a helper defined inside a method) count too.
"""

from __future__ import annotations

import inspect
import sys
import types


def _code_objects(code: types.CodeType):
    """A code object and every code object nested in it (functions defined inside functions)."""
    yield code
    for const in code.co_consts:
        if isinstance(const, types.CodeType):
            yield from _code_objects(const)


def functions_of(part) -> list:
    """The functions a part consists of: the function itself, or the methods written in a class's own body
    (inherited ones belong to the class they come from)."""
    if isinstance(part, type):
        found = []
        for value in vars(part).values():
            if isinstance(value, (staticmethod, classmethod)):
                value = value.__func__
            if isinstance(value, types.FunctionType):
                found.append(value)
        return found
    return [part] if isinstance(part, types.FunctionType) else []


def _written(code: types.CodeType) -> set[int]:
    """The lines of a code object that hold a statement (the ones a tracer can see run), def lines excluded."""
    return {line for _, _, line in code.co_lines() if line is not None and line != code.co_firstlineno}


class LinesRan:
    def __init__(self, parts: dict):
        self._owner: dict[types.CodeType, str] = {}
        self._written: dict[str, set] = {}
        self._ran: dict[str, set] = {name: set() for name in parts}
        for name, part in parts.items():
            lines = set()
            for function in functions_of(part):
                for code in _code_objects(function.__code__):
                    self._owner[code] = name
                    lines |= {(code.co_filename, n) for n in _written(code)}
            self._written[name] = lines
        self._previous = None

    # -- the tracer -----------------------------------------------------------------------------------------
    def _global(self, frame, event, arg):
        name = self._owner.get(frame.f_code)
        if name is None:
            return None  # not the student's: no line events for this frame
        ran = self._ran[name]
        filename = frame.f_code.co_filename

        def local(frame, event, arg):
            if event == "line":
                ran.add((filename, frame.f_lineno))
            return local

        return local

    def __enter__(self):
        self._previous = sys.gettrace()
        sys.settrace(self._global)
        return self

    def __exit__(self, *exc):
        sys.settrace(self._previous)
        return False

    # -- what ran -------------------------------------------------------------------------------------------
    def ran(self, name: str) -> tuple[int, int]:
        """(lines of part ``name`` that ran, lines it has), counting statements, not blank or comment lines."""
        written = self._written[name]
        return len(self._ran[name] & written), len(written)


def source_file(part) -> str:
    """Where a part is written: a notebook cell or a file (for the table of whose code ran)."""
    functions = functions_of(part)
    if not functions:
        return "?"
    return inspect.getsourcefile(functions[0]) or functions[0].__code__.co_filename
