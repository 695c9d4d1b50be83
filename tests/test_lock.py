"""The lock (constraints.txt): exact pins, used by every install path, and matching what is installed.

The environment check walks spsm's own requirements (with the test extra) through the installed
packages' metadata, so a tool a developer added by hand does not count; a dependency that nobody locked,
or a venv made without the lock, fails it.  ``.ci/newest`` deselects it on purpose (newest releases).
"""

from __future__ import annotations

import re
from importlib import metadata
from pathlib import Path

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name
from packaging.version import Version

ROOT = Path(__file__).resolve().parents[1]
PIN = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)==([0-9][A-Za-z0-9.+!-]*)$")


def _lock() -> dict[str, str]:
    pins = {}
    for n, line in enumerate((ROOT / "constraints.txt").read_text().splitlines(), 1):
        if not line.strip() or line.startswith("#"):
            continue
        match = PIN.match(line.strip())
        assert match, f"constraints.txt line {n} is not an exact pin name==version: {line!r}"
        name = canonicalize_name(match[1])
        assert name not in pins, f"constraints.txt pins {name} twice"
        pins[name] = match[2]
    return pins


def _requirement_closure(root: str = "spsm", extras: tuple = ("test",)) -> dict[str, str]:
    """{canonical name: installed version} of every package spsm[test] needs, directly or not."""
    found, todo = {}, [(root, set(extras))]
    while todo:
        name, wanted = todo.pop()
        dist = metadata.distribution(name)
        key = canonicalize_name(dist.metadata["Name"])
        if key in found and not wanted:
            continue
        found[key] = dist.version
        for text in dist.requires or []:
            req = Requirement(text)
            envs = [{"extra": e} for e in (wanted or {""})]
            if req.marker is None or any(req.marker.evaluate(env) for env in envs):
                if canonicalize_name(req.name) not in found:
                    todo.append((req.name, set(req.extras)))
    found.pop("spsm")
    return found


def test_every_pin_is_exact_and_torch_is_the_cpu_wheels_version():
    pins = _lock()
    assert pins["torch"] == "2.13.0", "the README and .ci/run install torch==2.13.0 (the CPU wheel) first"
    for name in ("jupyterlab", "numpy", "scipy", "scikit-learn", "trimesh", "nbval", "pythreejs", "ipywidgets"):
        assert name in pins, f"constraints.txt does not pin {name}"


def test_the_environment_matches_the_lock():
    pins, installed = _lock(), _requirement_closure()
    unlocked = sorted(set(installed) - set(pins))
    assert not unlocked, f"installed for spsm[test] but not in constraints.txt: {unlocked}"
    moved = {n: (pins[n], v) for n, v in installed.items() if Version(v).public != Version(pins[n]).public}
    assert not moved, f"installed versions differ from constraints.txt (lock, installed): {moved}"


def test_every_install_path_goes_through_the_lock():
    readme = (ROOT / "README.md").read_text()
    installs = [line for line in readme.splitlines() if re.search(r"pip install .*-e ", line)]
    assert installs, "the README shows no install command"
    for line in installs:
        assert "-c constraints.txt" in line and "torch==2.13.0" in line, f"README install without the lock: {line}"
    ci = (ROOT / ".ci" / "run").read_text()
    assert re.search(r"pip install .*-c constraints\.txt torch==2\.13\.0 -e '\.\[test\]'", ci), ".ci/run skips the lock"
    env = (ROOT / "environment.yml").read_text()
    assert "- -c constraints.txt" in env and re.search(r"pytorch=2\.13\.0", env), "environment.yml leaves the lock"
