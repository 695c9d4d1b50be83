"""The command-line tail every benchmark and experiment script shares.

``parser(__doc__, __file__)`` is an ``argparse`` parser described by the script's docstring, with the
common flags: ``--json`` (accepted for symmetry with the ``spsm`` command line; the output is always
JSON) and ``--out [PATH]`` (also write the result to PATH, atomically; ``--out`` alone writes
``results/<script>.json`` beside the script: ``benchmarks/results/`` or ``experiments/results/``).
``finish(result, out)`` prints the result as one JSON object, the last thing on stdout (progress goes to
stderr), and writes it to ``out`` when given.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from spsm.data.atomic import atomic_path


def results_dir(script) -> Path:
    """The ``results/`` folder beside ``script`` (a script's ``__file__``)."""
    return Path(script).resolve().parent / "results"


def parser(doc: str, script, out: bool = True) -> argparse.ArgumentParser:
    """A parser with the common flags for ``script`` (its ``__file__``); ``out=False`` leaves ``--out``
    to the script (``table.py`` merges into its file)."""
    p = argparse.ArgumentParser(
        description=doc.strip().splitlines()[0],
        epilog=_usage(doc),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("--json", action="store_true", help="accepted for symmetry with spsm; the output is JSON")
    if out:
        default = results_dir(script) / f"{Path(script).stem}.json"
        p.add_argument(
            "--out",
            nargs="?",
            const=str(default),
            default=None,
            metavar="PATH",
            help=f"also write the JSON to PATH, atomically (alone: results/{default.name} beside the script)",
        )
    return p


def _usage(doc: str) -> str:
    """The docstring after its first line: the usage examples and what the script measures."""
    return "\n".join(doc.strip().splitlines()[1:]).strip()


def write_json(result, path) -> Path:
    """``result`` as indented JSON at ``path``, written atomically (temp file + rename)."""
    path = Path(path)
    with atomic_path(path, suffix=".json") as tmp:
        Path(tmp).write_text(json.dumps(result, indent=1) + "\n")
    return path


def finish(result, out=None):
    """Print ``result`` as one JSON object (last on stdout) and, with ``out``, write it there too."""
    if out:
        write_json(result, out)
    print(json.dumps(result, indent=1), flush=True)
    return result
