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
