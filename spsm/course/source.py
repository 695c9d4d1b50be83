"""``show_source``: the lines of spsm that implement an equation, read from the installed package itself.

A notebook that shows code this way never drifts from the package: the listing is the function as it
is, with its file (relative to the package) and its line numbers, so a student can open the file
beside the notebook.  Plain text for nbval and terminals, highlighted HTML in JupyterLab.
"""

from __future__ import annotations

import html
import inspect
from dataclasses import dataclass
from pathlib import Path

from ..errors import SpsmError

_PACKAGE = Path(__file__).resolve().parents[1]


@dataclass(frozen=True)
class Source:
    """A listing: ``file`` relative to the package's parent (``spsm/nn/encoder.py``), its first line, its lines."""

    name: str
    file: str
    first_line: int
    lines: tuple[str, ...]
    folded: str | None = None  # in JupyterLab, a closed block with this title (the code an exercise asks for)

    @property
    def last_line(self) -> int:
        return self.first_line + len(self.lines) - 1

    @property
    def text(self) -> str:
        return "\n".join(self.lines)

    def header(self) -> str:
        return f"{self.name} — {self.file}, lines {self.first_line}–{self.last_line}"

    def __repr__(self) -> str:
        width = len(str(self.last_line))
        body = "\n".join(f"{n:>{width}}  {line}" for n, line in enumerate(self.lines, self.first_line))
        return f"{self.header()}\n{body}"

    def _repr_html_(self) -> str:
        try:
            from pygments import highlight
            from pygments.formatters import HtmlFormatter
            from pygments.lexers import PythonLexer
        except ImportError:  # plain listing without pygments
            body = f"<pre>{html.escape(repr(self))}</pre>"
            return f"<details><summary>{html.escape(self.folded)}</summary>{body}</details>" if self.folded else body
        formatter = HtmlFormatter(linenos="inline", linenostart=self.first_line, noclasses=True, nobackground=True)
        body = f"<p><code>{html.escape(self.header())}</code></p>" + highlight(self.text, PythonLexer(), formatter)
        if self.folded:
            return f"<details><summary>{html.escape(self.folded)}</summary>{body}</details>"
        return body


def _unwrap(obj):
    """The function behind a method, property, static or class method, or functools wrapper."""
    if isinstance(obj, property):
        obj = obj.fget
    if isinstance(obj, (staticmethod, classmethod)):
        obj = obj.__func__
    return inspect.unwrap(obj)


def show_source(obj, start: str | None = None, stop: str | None = None, folded: str | None = None) -> Source:
    """The source of a function, method or class of spsm, with its file and line numbers.

    ``start`` / ``stop``: keep the lines from the first one containing ``start`` up to the first later one
    containing ``stop`` (both included), to show a few lines of a longer function.  Display the result
    (the last expression of a cell) or ``print`` it.  ``folded``: in JupyterLab the listing is a closed block
    with this title, for code an exercise below asks the student to write (plain text shows it whole).
    """
    obj = _unwrap(obj)
    try:
        path = Path(inspect.getsourcefile(obj)).resolve()
        lines, first = inspect.getsourcelines(obj)
    except (TypeError, OSError):
        raise SpsmError(
            f"show_source: {obj!r} has no Python source to show (a function, method or class of spsm is expected)."
        ) from None
    if _PACKAGE not in path.parents:
        raise SpsmError(
            f"show_source shows spsm's own code; {getattr(obj, '__qualname__', obj)!r} is defined "
            f"in {path.name}, outside the package."
        )
    lines = [line.rstrip("\n") for line in lines]
    begin, end = 0, len(lines)
    if start is not None:
        begin = next((k for k, line in enumerate(lines) if start in line), None)
        if begin is None:
            raise SpsmError(f"show_source: no line of {obj.__qualname__} contains {start!r}.")
    if stop is not None:
        found = next((k for k in range(begin, len(lines)) if stop in lines[k]), None)
        if found is None:
            raise SpsmError(f"show_source: no line of {obj.__qualname__} after {start!r} contains {stop!r}.")
        end = found + 1
    file = path.relative_to(_PACKAGE.parent).as_posix()
    return Source(f"{obj.__module__}.{obj.__qualname__}", file, first + begin, tuple(lines[begin:end]), folded)
