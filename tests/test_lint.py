"""The tree is clean under the linter and the formatter configured in pyproject.toml (ruff)."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _ruff(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "ruff", *args], cwd=ROOT, capture_output=True, text=True)


def test_ruff_check_finds_nothing():
    out = _ruff("check", "--no-cache", ".")
    assert out.returncode == 0, f"ruff check:\n{out.stdout[-4000:]}{out.stderr[-2000:]}"


def test_ruff_format_changes_nothing():
    out = _ruff("format", "--no-cache", "--check", ".")
    assert out.returncode == 0, f"ruff format --check (run `ruff format .`):\n{out.stdout[-4000:]}{out.stderr[-2000:]}"


MAX_LINES = 400
"""One idea per file: a source file of the package longer than this is split (third-party files in vendor/ aside)."""


def _package_sources():
    return [p for p in (ROOT / "spsm").rglob("*.py") if "vendor" not in p.relative_to(ROOT).parts]


def test_no_source_file_of_the_package_is_longer_than_400_lines():
    long = {
        str(p.relative_to(ROOT)): n for p in _package_sources() if (n := len(p.read_text().splitlines())) > MAX_LINES
    }
    assert not long, f"files over {MAX_LINES} lines: {long}"


def _imports_at_module_level(path):
    """The spsm modules a file imports, at its top level or inside a function (a late import is a circle too)."""
    import ast

    module = ".".join(path.relative_to(ROOT).with_suffix("").parts)
    package = module if path.name == "__init__.py" else module.rsplit(".", 1)[0]
    package = package.removesuffix(".__init__")
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - node.level + 1]
                target = ".".join(base + ([node.module] if node.module else []))
            else:
                target = node.module or ""
            if target.startswith("spsm"):
                found.add(target)
                found.update(f"{target}.{a.name}" for a in node.names)
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith("spsm"))
    return module.removesuffix(".__init__"), found


def test_no_two_files_of_the_package_import_each_other():
    """No two files import each other (a package's __init__ re-exporting its own files aside)."""
    graph = {}
    for path in _package_sources():
        module, imports = _imports_at_module_level(path)
        graph[module] = imports
    files = set(graph)
    edges = {m: {t for t in targets if t in files and t != m} for m, targets in graph.items()}

    def package_init(m, t):  # an __init__ importing from inside its own package is how it re-exports
        return t.startswith(m + ".")

    for m, targets in edges.items():
        for t in targets:
            if package_init(m, t) or package_init(t, m):
                continue
            assert m not in edges.get(t, set()), f"{m} and {t} import each other"
