"""Every notebook of the course links to the one before and the one after it, so the path runs 00 -> 09 and back."""

import json
import re
from pathlib import Path

import pytest

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "notebooks").glob("[0-9][0-9]_*.ipynb"))
LINK = re.compile(r"\[(\d\d_\w+)\]\((\d\d_\w+)\.ipynb\)")


def _markdown(path: Path, index: int) -> str:
    cells = [c for c in json.loads(path.read_text())["cells"] if c["cell_type"] == "markdown"]
    return "".join(cells[index]["source"])


def test_the_course_is_numbered_without_gaps():
    assert [int(p.name[:2]) for p in NOTEBOOKS] == list(range(len(NOTEBOOKS)))


@pytest.mark.parametrize("k", range(len(NOTEBOOKS)), ids=[p.stem for p in NOTEBOOKS])
def test_a_notebook_opens_with_its_previous_and_next_links_and_ends_with_the_next(k):
    path, first, last = NOTEBOOKS[k], _markdown(NOTEBOOKS[k], 0), _markdown(NOTEBOOKS[k], -1)
    for text in (first, last):
        for label, target in LINK.findall(text):
            assert label == target, f"{path.name}: a link reads {label} but goes to {target}"
    opening = first.splitlines()[0]
    if k > 0:
        before = NOTEBOOKS[k - 1].stem
        assert f"← previous: [{before}]({before}.ipynb)" in opening, (
            f"{path.name} does not open with a link to {before}"
        )
    if k + 1 < len(NOTEBOOKS):
        after = NOTEBOOKS[k + 1].stem
        assert f"next: [{after}]({after}.ipynb)" in opening, f"{path.name} does not open with a link on to {after}"
        assert f"Next: [{after}]({after}.ipynb)" in last, f"{path.name} does not end with a link on to {after}"
    else:
        assert "[00_tour](00_tour.ipynb)" in last, f"{path.name}, the last notebook, does not lead back to the start"
