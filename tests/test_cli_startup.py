"""The command line answers before loading the heavy libraries: building the parser, ``--help`` of every
command and a refused argument import none of torch, trimesh, scipy, scikit-learn, matplotlib or pybullet
(they load when a command starts its work; ``benchmarks/startup.py`` times it)."""

import json
import subprocess
import sys

import pytest

HEAVY = ("torch", "trimesh", "scipy", "sklearn", "matplotlib", "pybullet")

PROBE = f"""
import contextlib, io, json, sys
HEAVY = {HEAVY!r}
from spsm.cli import build_parser, main
argv = json.loads(sys.argv[1])
code = None
with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
    if argv is None:
        build_parser()
    else:
        try:
            code = main(argv)
        except SystemExit as exc:
            code = exc.code
print(json.dumps({{"code": code, "heavy": sorted(m for m in HEAVY if m in sys.modules)}}))
"""


def probe(argv):
    out = subprocess.run([sys.executable, "-c", PROBE, json.dumps(argv)], capture_output=True, text=True, check=True)
    return json.loads(out.stdout)


def commands():
    from spsm.cli import build_parser

    sub = next(a for a in build_parser()._actions if a.dest == "command")
    return sorted(sub.choices)


def test_building_the_parser_imports_no_heavy_library():
    assert probe(None) == {"code": None, "heavy": []}


@pytest.mark.parametrize("argv", [["--help"]] + [[c, "--help"] for c in commands()], ids=" ".join)
def test_help_imports_no_heavy_library(argv):
    assert probe(argv) == {"code": 0, "heavy": []}


@pytest.mark.parametrize(
    "argv",
    [
        ["generate", "-n", "0"],  # refused by spsm
        ["generate", "--score", "banana"],  # refused by argparse
        ["evaluate", "-n", "1"],
        ["evaluate", "--method", "bogus"],
        ["train", "--epochs", "0"],
        ["demo", "--per-category", "0"],
        ["eval-modules", "--how-decoys", "-1"],
        ["compare"],
    ],
    ids=" ".join,
)
def test_a_refused_argument_imports_no_heavy_library(argv):
    assert probe(argv) == {"code": 2, "heavy": []}


def test_the_course_folder_named_in_help_is_the_installer_default():
    from spsm.cli.course import COURSE_DIR
    from spsm.course.install import DEFAULT_DIR

    assert COURSE_DIR == str(DEFAULT_DIR)
