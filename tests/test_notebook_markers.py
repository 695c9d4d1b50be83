"""Every nbval marker in the notebooks is one nbval reads: a comment line holding the marker alone.

nbval compares a cell's outputs unless a comment line is exactly a marker such as ``# NBVAL_IGNORE_OUTPUT``;
a marker with words after it on the same line is silently no marker, and the cell is compared after all.
"""

import json
from pathlib import Path

import pytest
from nbval.plugin import comment_markers

NOTEBOOKS = sorted((Path(__file__).resolve().parent.parent / "notebooks").glob("[0-9][0-9]_*.ipynb"))


def misplaced_markers(nb) -> list[tuple[int, str]]:
    """(cell index, line) for every comment line that names an nbval marker but is not exactly one."""
    found = []
    for i, cell in enumerate(nb["cells"]):
        if cell["cell_type"] != "code":
            continue
        for line in "".join(cell["source"]).splitlines():
            comment = line.strip().lstrip("#").strip()
            if line.strip().startswith("#") and ("NBVAL" in comment or "PYTEST_VALIDATE" in comment):
                if comment not in comment_markers:
                    found.append((i, line.strip()))
    return found


def test_a_marker_with_words_after_it_is_found():
    cell = {"cell_type": "code", "source": ["# NBVAL_IGNORE_OUTPUT  (seconds)\n", "print(1)"]}
    assert misplaced_markers({"cells": [cell]}) == [(0, "# NBVAL_IGNORE_OUTPUT  (seconds)")]
    cell["source"] = ["# NBVAL_IGNORE_OUTPUT\n", "# (seconds)\n", "print(1)"]
    assert misplaced_markers({"cells": [cell]}) == []


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_every_marker_is_read_by_nbval(path):
    found = misplaced_markers(json.loads(path.read_text()))
    assert not found, f"{path.name}: nbval does not read these marker lines (cell, line): {found}; put each alone."
