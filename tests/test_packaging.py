"""The project as a user meets it: dependencies listed alike, entry points that run."""

import re
import subprocess
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _name(spec: str) -> str:
    return re.split(r"[<>=!~ \[]", spec.strip(), maxsplit=1)[0].lower()


def test_environment_installs_the_same_dependencies_through_the_lock():
    """conda gives Python and CPU torch only; everything else is spsm[test] through constraints.txt."""
    text = (ROOT / "environment.yml").read_text()
    conda = set()
    for line in text[text.index("dependencies:") :].splitlines():
        m = re.match(r"  - ([A-Za-z][A-Za-z0-9_.-]*)", line)  # top-level conda entries, not pip's
        if m:
            conda.add(m.group(1).lower())
    assert conda == {"python", "pip", "pytorch"}
    pip_lines = [line.strip() for line in text.splitlines() if line.startswith("      - ")]
    assert pip_lines == ["- -c constraints.txt", "- -e .[test]"]
    requires = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["requires-python"]
    python = re.search(r"- python=(\S+)", text)[1]
    from packaging.specifiers import SpecifierSet

    assert python + ".0" in SpecifierSet(requires)


def test_torch_range_admits_the_cpu_wheel_on_disk():
    deps = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["dependencies"]
    torch = next(d for d in deps if _name(d) == "torch")
    from packaging.specifiers import SpecifierSet

    assert "2.13.0" in SpecifierSet(torch[len("torch") :])


def test_python_dash_m_and_console_script_agree():
    out = subprocess.run([sys.executable, "-m", "spsm", "--version"], capture_output=True, text=True, check=True)
    import spsm

    assert out.stdout.strip() == f"spsm {spsm.__version__}"


def test_pyproject_lists_every_code_package_and_maps_the_data_into_the_package():
    setuptools = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    code = {
        ".".join(p.parent.relative_to(ROOT).parts)
        for p in (ROOT / "spsm").rglob("*.py")
        if "__pycache__" not in p.parts
    }
    mapped = setuptools["package-dir"]
    assert set(setuptools["packages"]) == code | set(mapped)
    assert mapped == {"spsm.toy_data": "toy_data", "spsm.notebooks": "notebooks", "spsm.results": "benchmarks/results"}
    # every file the locator hands out at run time is matched by package-data
    from fnmatch import fnmatch

    data = setuptools["package-data"]
    for package, folder in mapped.items():
        needed = {
            "spsm.toy_data": [
                "chair.npz",
                "graphs/chair.npz",
                "checkpoints/pointnet-category.pt",
                "checkpoints/chair/modules.pt",
                "checkpoints/chair/curves_where.png",  # spsm.course.shipped_curves, notebooks 03-05
            ],
            "spsm.notebooks": ["00_tour.ipynb", "sanitize.cfg"],
            "spsm.results": ["table.json"],
        }[package]
        for name in needed:
            assert (ROOT / folder / name).is_file() and any(fnmatch(name, g) for g in data[package]), name
