"""The glossary and the notebooks' links into it: every link lands on an entry, every entry says where it is taught."""

import json
import re
from pathlib import Path

NOTEBOOKS = Path(__file__).resolve().parent.parent / "notebooks"
GLOSSARY = (NOTEBOOKS / "glossary.md").read_text()
ANCHORS = set(re.findall(r'<a id="([a-z0-9-]+)"></a>', GLOSSARY))
ENTRY = re.compile(r'^- (?:<a id="[a-z0-9-]+"></a>)+.*?(?=^- <a id=|^#|\Z)', re.S | re.M)


def _links(path: Path) -> set[str]:
    cells = json.loads(path.read_text())["cells"]
    text = "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "markdown")
    return set(re.findall(r"glossary\.md#([a-z0-9-]+)", text))


def test_every_link_into_the_glossary_lands_on_an_entry():
    missing = {p.name: sorted(_links(p) - ANCHORS) for p in sorted(NOTEBOOKS.glob("*.ipynb"))}
    assert not {k: v for k, v in missing.items() if v}, f"links to glossary anchors that do not exist: {missing}"


def test_every_entry_says_where_it_is_taught_and_the_notebook_exists():
    entries = ENTRY.findall(GLOSSARY)
    assert len(entries) >= 40
    notebooks = {p.name[:2] for p in NOTEBOOKS.glob("[0-9][0-9]_*.ipynb")}
    for entry in entries:
        taught = re.search(r"\*Taught in\* notebooks? ([^.]*)\.", entry)
        assert taught, f"this glossary entry does not say where it is taught: {entry[:80]}"
        named = set(re.findall(r"\b(\d\d)\b", taught.group(1)))
        assert named and named <= notebooks, f"{entry[:60]}: taught in {named}, notebooks are {sorted(notebooks)}"


def test_the_index_lists_every_entry():
    index = GLOSSARY[GLOSSARY.index("**Index:**") : GLOSSARY.index("\n## ")]
    listed = set(re.findall(r"\(#([a-z0-9-]+)\)", index))
    first_anchor = {re.search(r'<a id="([a-z0-9-]+)">', e).group(1) for e in ENTRY.findall(GLOSSARY)}
    assert first_anchor <= listed, f"entries missing from the index: {sorted(first_anchor - listed)}"
