"""The site's index and glossary pages, as notebooks of markdown cells so that they are rendered as the
course pages are.  The index is the README's Start-here table (what each notebook teaches, the paper's
sections, its minutes): the README beside the package in a clone, else the copy a wheel keeps in its
metadata, so the table is written in one place only."""

from __future__ import annotations

import re
from pathlib import Path

from ..._version import __version__

START_HERE = "## Start here"
COLUMNS = ("what you learn", "paper", "min")  # of the README's table, in this order
ROW = re.compile(r"^\|\s*\[(\d\d_[A-Za-z0-9_]+)\]\([^)]*\)\s*\|(.*)\|\s*$")


def readme_text() -> str:
    """The README: beside the package in a clone or editable install, else from the installed metadata."""
    beside = Path(__file__).resolve().parents[3] / "README.md"
    if beside.is_file() and START_HERE in beside.read_text(encoding="utf-8"):
        return beside.read_text(encoding="utf-8")
    from importlib import metadata

    try:
        return metadata.metadata("spsm").get_payload() or ""
    except metadata.PackageNotFoundError:
        return ""


def start_here(readme: str) -> dict[str, dict[str, str]]:
    """{notebook stem: {column: cell}} of the README's Start-here table ({} if it has none)."""
    if START_HERE not in readme:
        return {}
    section = readme.split(START_HERE, 1)[1].split("\n## ", 1)[0]
    lines = [line for line in section.splitlines() if line.startswith("|")]
    if not lines:
        return {}
    header = [c.strip() for c in lines[0].strip().strip("|").split("|")]
    rows = {}
    for line in lines[2:]:
        match = ROW.match(line.strip())
        if match:
            cells = [c.strip() for c in match[2].split(" | ")]
            rows[match[1]] = dict(zip(header[1:], cells))
    return rows


def title(nb, stem: str) -> str:
    """A notebook's first heading ("01 · From a toy shape to its slot graph"), else its file name."""
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            for line in cell.source.splitlines():
                if line.startswith("# "):
                    return line[2:].strip()
    return stem


def _count(n: int) -> str:
    words = ["no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine", "ten"]
    return f"{words[n] if n < len(words) else n} notebook{'' if n == 1 else 's'}"


def _cell(value: str) -> str:
    return value.replace("|", "\\|").replace("\n", " ")


def index_notebook(entries: list[tuple[str, str]], table: dict[str, dict[str, str]], built: str):
    """The index page: ``entries`` are (stem, title) in course order, ``table`` the README's rows."""
    import nbformat

    have = [c for c in COLUMNS if any(c in row for row in table.values())]
    head = "| " + " | ".join(["notebook", *have]) + " |"
    rule = "|" + " --- |" * (1 + len(have))
    rows = [
        "| "
        + " | ".join([f"[{_cell(name)}]({stem}.html)", *(_cell(table.get(stem, {}).get(c, "–")) for c in have)])
        + " |"
        for stem, name in entries
    ]
    minutes = "*min*: the minutes a fresh kernel takes to run the notebook on a 2-core CPU." if "min" in have else ""
    text = (
        f"""# spsm — the course

*The Shape Part Slot Machine* (Wang et al., ECCV 2022) as {_count(len(entries))} to read in a browser, without
Python: each page is a notebook as it ran when this site was built (spsm {__version__}, {built}), with
its outputs. The 3D views are live: drag to turn them, scroll to zoom. Symbols and terms are in the
[glossary](glossary.html). To run and change the code, install spsm and open the notebooks in
JupyterLab (`spsm course DIR`).

{head}
{rule}
"""
        + "\n".join(rows)
        + f"\n\n{minutes}\n"
    )
    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell(text)])
    nb.metadata["title"] = "spsm — the course"
    return nb


def glossary_notebook(path: Path):
    """The glossary (``glossary.md``) as a one-cell notebook."""
    import nbformat

    nb = nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell(path.read_text(encoding="utf-8"))])
    nb.metadata["title"] = "spsm — glossary"
    return nb
