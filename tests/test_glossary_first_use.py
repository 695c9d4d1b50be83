"""The first use of a glossary term in a notebook's prose links to its glossary entry."""

import json
import re
from pathlib import Path

import pytest

NOTEBOOKS = sorted((Path(__file__).resolve().parent.parent / "notebooks").glob("[0-9][0-9]_*.ipynb"))

# Terms as the prose writes them, and their entries.  Symbols written in LaTeX ($V_\text{target}$) are left to the
# notebooks' own definitions; these are the words a student meets first.
TERMS = {
    "teacher forcing": "teacher-forcing",
    "teacher-forcing": "teacher-forcing",
    "Attach Acc": "attach-acc",
    "Avg Rank": "avg-rank",
    "Edge Acc": "edge-acc",
    "part clique": "part-clique",
    "slot graph": "slot-graph",
    "OCSVM": "ocsvm",
    "look-alike": "look-alike",
    "triplet loss": "triplet-loss",
    "semi-hard": "triplet-loss",
    "highlight bit": "highlight",
    "symmetry group": "symmetry-group",
    "consistent edges": "consistent-edges",
    "slot start": "slot-start",
    "where module": "where-module",
    "what module": "what-module",
    "how module": "how-module",
    "rejection rules": "rules",
    "symmetry tier": "symmetry-tiers",
}
# Not prose: code, math, headings, HTML and links (a term inside another link's text is not its first use).
SKIP = re.compile(
    r"```.*?```|`[^`\n]*`|\$\$.*?\$\$|\$[^$\n]*\$|^#+ [^\n]*$|<[^>\n]*>|\[[^\]\n]*\]\([^)]*\)",
    re.S | re.M,
)


def first_uses_without_link(nb) -> list[str]:
    text = "\n".join("".join(c["source"]) for c in nb["cells"] if c["cell_type"] == "markdown")
    prose = SKIP.sub(lambda m: " " * len(m.group(0)), text)  # same offsets, skipped spans blanked
    missing = []
    for term, anchor in TERMS.items():
        m = re.search(r"(?<![\w-])" + re.escape(term), prose)
        if m is None:
            continue
        link = text.find(f"glossary.md#{anchor}")
        # linked at the first use: the link's text holds the term, so the link target follows it closely
        if link == -1 or link > m.end() + 120:
            missing.append(term)
    return missing


@pytest.mark.parametrize("path", NOTEBOOKS, ids=lambda p: p.stem)
def test_the_first_use_of_a_term_links_to_the_glossary(path):
    missing = first_uses_without_link(json.loads(path.read_text()))
    assert not missing, f"{path.name}: the first use of {missing} does not link to notebooks/glossary.md"
