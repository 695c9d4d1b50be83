"""The ``spsm`` command line.

Every command takes ``--json`` and then prints one JSON object last; without it a command prints a
table, or (``say=`` in its parser's defaults, ``reports.py``) a few sentences.  Bad input raises an
``SpsmError``; it is printed as one sentence, without a traceback, and the exit code is 2.
Each group of commands lives in its own file: ``data.py``, ``generation.py``, ``modules.py``, ``course.py``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time

from .._version import __version__
from ..errors import SpsmError
from .common import OneLineParser, print_table
from .course import add_course
from .data import add_data, add_graphs_and_toy_data, add_partnet
from .generation import add_compare, add_demo, add_generate_and_evaluate
from .modules import add_modules


def build_parser() -> argparse.ArgumentParser:
    p = OneLineParser(prog="spsm", description="The Shape Part Slot Machine on toy data (CPU).")
    p.add_argument("--version", action="version", version=f"spsm {__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for add in (
        add_data,
        add_demo,
        add_modules,
        add_generate_and_evaluate,
        add_compare,
        add_graphs_and_toy_data,
        add_partnet,
        add_course,
    ):
        add(sub)
    return p


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    args.argv = ["spsm", *(sys.argv[1:] if argv is None else argv)]  # the command line, for the run's record
    start = time.perf_counter()
    try:
        result = args.run(args)
    except SpsmError as exc:
        print(f"spsm {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"spsm {args.command}: interrupted", file=sys.stderr)
        return 130
    if args.json:
        print(json.dumps(result, sort_keys=False))
    elif getattr(args, "say", None) is not None:  # a command with sentences for a person
        for line in args.say(result):
            print(line)
    else:
        print_table(result)
        print(f"({time.perf_counter() - start:.1f} s)")
    return 0


def run() -> None:
    """The console script and ``python -m spsm``: ``main``, then exit without unloading the interpreter.

    Every file is written and closed when ``main`` returns; unloading torch, scikit-learn and matplotlib
    module by module would take most of a second more (``benchmarks/demo.py`` measures it).
    """
    code = main()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code)


if __name__ == "__main__":
    run()
