"""The notebooks' prose retypes no number that a cell computes: the cell prints the sentence with its number.

A figure that a markdown cell copies from an output goes stale the day the output changes (another
checkpoint, another CPU, a changed rule), and nbval never compares markdown.  This test reads every
markdown cell and flags a number that also appears in the notebook's saved outputs but nowhere in its code
cells (a number typed in the code is a setting the prose may name); code inside the prose is skipped.
Small integers (counts below 10, section numbers) and paper references are left alone; ``PAPER_NUMBERS``
lists the paper's own numbers a lesson quotes beside its outputs (batch size, margins, iteration counts),
each with where it comes from.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

NOTEBOOKS = sorted((Path(__file__).resolve().parent.parent / "notebooks").glob("[0-9][0-9]_*.ipynb"))
NUMBER = re.compile(r"(?<![\w.])(\d+(?:\.\d+)?)(?![\w])")
# Section, table, figure, equation and supplement references, and link targets, are not figures.
REFERENCE = re.compile(
    r"(Sec\.|Secs\.|Table|Tables|Fig\.|Figs\.|Eq\.|supp\.|section|sections|notebook|notebooks)\s[\d.,–\- ]+"
)
LINK = re.compile(r"\]\([^)]*\)")
# Code in the prose (an answer's code block, an inline expression such as `features[:, 6:12]`) is read by the
# code cells' rule, not this one.
CODE = re.compile(r"```.*?```|`[^`\n]*`", re.S)
# A show_source listing: its header line, then numbered source lines.
LISTING = re.compile(r"^spsm\.\S+ — \S+, lines \d+–\d+\n(?:\s*\d+ .*\n?)*", re.M)

# The paper's own numbers (or the package's defaults that equal them) that a lesson may name in prose.
PAPER_NUMBERS = {
    "32": "batch size and random negatives per step (supp. D, supp. B)",
    "64": "node feature width (supp. D)",
    "128": "graph feature width (supp. D)",
    "10": "message-passing rounds T and mixture components K (supp. D)",
    "20": "the triplet margin m and rule 4's part limit (supp. B, C)",
    "60": "rule 3's NLL margin (supp. C)",
    "100": "rule 3's NLL margin where symmetry is involved (supp. C), percentages' top",
    "50": "Avg Rank's chance level; the schedule's turns of 50 (Sec. 6 reading)",
    "0.5": "rule 1's threshold and the where module's MAP threshold (supp. C)",
    "0.05": "θ on the first adjacency pass (supp. A)",
    "0.1": "θ on the second adjacency pass (supp. A)",
    "0.3": "θ for large symmetry groups (supp. A)",
    "3000": "points per part (supp. A)",
    "1000": "translation-only iterations of the assembly schedule (Sec. 6)",
    "500": "alternating translation / scale iterations of the assembly schedule (Sec. 6)",
}


def _text(cell) -> str:
    return "".join(cell["source"])


def _outputs(nb) -> str:
    """The text every code cell printed, less ``show_source`` listings (their line numbers are no figures)."""
    parts = []
    for cell in nb["cells"]:
        for out in cell.get("outputs", []):
            if out["output_type"] == "stream":
                parts.append("".join(out["text"]))
            elif "data" in out and "text/plain" in out["data"]:
                parts.append("".join(out["data"]["text/plain"]))
    return "\n".join(LISTING.sub("", p) for p in parts)


def computed_numbers_in_prose(nb) -> list[tuple[int, str]]:
    """(cell index, number) for every markdown number that the notebook's outputs print and its code does not type."""
    printed = set(NUMBER.findall(_outputs(nb)))
    typed = set(NUMBER.findall("\n".join(_text(c) for c in nb["cells"] if c["cell_type"] == "code")))
    found = []
    for i, cell in enumerate(nb["cells"]):
        if cell["cell_type"] != "markdown":
            continue
        prose = REFERENCE.sub(" ", LINK.sub("]", CODE.sub(" ", _text(cell))))
        for number in NUMBER.findall(prose):
            small = "." not in number and int(number) < 10
            if number in printed and number not in typed and number not in PAPER_NUMBERS and not small:
                found.append((i, number))
    return found


def test_the_detector_finds_a_copied_figure():
    nb = {
        "cells": [
            {
                "cell_type": "code",
                "source": ["print(acc)"],
                "outputs": [{"output_type": "stream", "text": ["acc 68.5\n"]}],
            },
            {"cell_type": "markdown", "source": ["The module reaches 68.5 (Sec. 7.2), batch 32."]},
        ]
    }
    assert computed_numbers_in_prose(nb) == [(1, "68.5")]


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_prose_quotes_no_computed_number(path):
    nb = json.loads(path.read_text())
    found = computed_numbers_in_prose(nb)
    assert not found, (
        f"{path.name}: markdown retypes numbers its cells print (cell, number): {found}; "
        "let the cell print the sentence instead."
    )
