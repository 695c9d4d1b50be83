"""The package's layers: each stage imports only the stages before it (data -> slots -> nn -> generate -> ...).

Read from the source with ``ast``, so an import inside a function counts as much as one at the top.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "spsm"

# (importing package, imported package): arrows the house does not have
FORBIDDEN = [
    ("data", "slots"),  # data knows no extraction
    ("generate", "evaluation"),  # the demo's verdicts live in workflows/, above both
    ("generate", "train"),  # inference never imports training
    ("assembly", "train"),
    ("slots", "nn"),
    ("data", "viz"),
    ("generate", "viz"),
    ("assembly", "viz"),
]


def imported_packages(path: Path) -> set[str]:
    """The spsm sub-packages a file imports (relative or absolute)."""
    tree = ast.parse(path.read_text())
    here = path.relative_to(PACKAGE).parts[:-1]
    found = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = list(here[: len(here) - node.level + 1]) if node.level <= len(here) + 1 else []
                parts = base + (node.module.split(".") if node.module else [])
            elif node.module and node.module.startswith("spsm."):
                parts = node.module.split(".")[1:]
            else:
                continue
            if parts:
                found.add(parts[0])
            elif node.level and not node.module:  # from .. import x: the names are the packages
                found.update(a.name for a in node.names)
        elif isinstance(node, ast.Import):
            found.update(a.name.split(".")[1] for a in node.names if a.name.startswith("spsm."))
    return found


def test_the_reader_sees_relative_and_function_level_imports(tmp_path):
    assert "evaluation" in imported_packages(PACKAGE / "workflows" / "demo.py")
    assert "data" in imported_packages(PACKAGE / "slots" / "extract.py")


@pytest.mark.parametrize("importer, imported", FORBIDDEN, ids=lambda x: x)
def test_no_arrow_against_the_layers(importer, imported):
    offenders = [
        str(p.relative_to(PACKAGE))
        for p in sorted((PACKAGE / importer).rglob("*.py"))
        if imported in imported_packages(p)
    ]
    assert not offenders, f"spsm/{importer}/ imports spsm/{imported}/ in {offenders}"
