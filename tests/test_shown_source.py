"""The source listings saved in the notebooks are the package's lines as they are now.

A notebook shows spsm's code with ``show_source``, which prints the file and line numbers.  An edit of the
package above a shown function moves its lines, and nbval would only find out when it re-runs the
notebook; this test reads the saved listings and compares them with the files in seconds.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = sorted((ROOT / "notebooks").glob("*.ipynb"))
HEADER = re.compile(r"^(\S+) — (spsm/\S+\.py), lines (\d+)–(\d+)$")
NUMBERED = re.compile(r"^ *(\d+)  (.*)$")


def saved_texts(notebook: Path):
    """Every plain-text output of a notebook: streams and the text/plain of displayed values."""
    for cell in json.loads(notebook.read_text())["cells"]:
        for out in cell.get("outputs", []):
            if out.get("output_type") == "stream":
                yield "".join(out["text"])
            elif "text/plain" in out.get("data", {}):
                yield "".join(out["data"]["text/plain"])


def listings(text: str):
    """(name, file, first, last, {line number: line}) for each show_source listing in a text."""
    lines = text.split("\n")
    for k, line in enumerate(lines):
        m = HEADER.match(line)
        if not m:
            continue
        name, file, first, last = m.group(1), m.group(2), int(m.group(3)), int(m.group(4))
        body = {}
        for row in lines[k + 1 : k + 2 + last - first]:
            n = NUMBERED.match(row)
            if n:
                body[int(n.group(1))] = n.group(2)
        yield name, file, first, last, body


def test_the_parser_reads_a_listing_of_show_source():
    from spsm.course import show_source
    from spsm.nn.mlp import MLP

    listing = show_source(MLP.forward)
    ((name, file, first, last, body),) = listings(repr(listing))
    assert (name, file, first, last) == (listing.name, listing.file, listing.first_line, listing.last_line)
    assert [body[n] for n in range(first, last + 1)] == [line.rstrip() for line in listing.lines]


@pytest.mark.parametrize("notebook", NOTEBOOKS, ids=lambda p: p.name)
def test_saved_listings_match_the_package_lines(notebook):
    found = [item for text in saved_texts(notebook) for item in listings(text)]
    calls = sum(
        "".join(cell["source"]).count("show_source(")
        for cell in json.loads(notebook.read_text())["cells"]
        if cell["cell_type"] == "code"
    )
    assert len(found) >= calls, f"{notebook.name}: {calls} show_source calls but {len(found)} saved listings"
    for name, file, first, last, body in found:
        current = (ROOT / file).read_text().split("\n")
        assert sorted(body) == list(range(first, last + 1)), f"{notebook.name}: {name}'s listing is cut short"
        for n, shown in body.items():
            assert current[n - 1].rstrip() == shown.rstrip(), (
                f"{notebook.name} shows {name} from {file}, but line {n} of that file is now "
                f"{current[n - 1]!r}, not {shown!r}: re-execute the notebook (notebooks/execute.py)."
            )
