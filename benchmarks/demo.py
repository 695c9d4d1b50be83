"""The main job's time and where it goes, printed as one JSON object.

    .venv/bin/python benchmarks/demo.py [--repeats 3] [--out]

Each figure is the median of ``--repeats`` runs in fresh processes (one warm-up first), so that imports and file
caches count as a user meets them: ``import spsm``; ``spsm.load_pretrained(category)`` per category (model build,
bank encoding, OCSVMs, toy split), timed after ``import spsm``; and ``spsm demo`` as the README runs it (three shapes
per category, written to a scratch folder), wall clock.  Run it on a quiet machine: the figures double beside
another CPU job.
"""

from __future__ import annotations

import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import finish, parser

from spsm.data.toy import CATEGORIES

LOAD = "import time, spsm; t = time.perf_counter(); spsm.load_pretrained({c!r}); print(time.perf_counter() - t)"
IMPORT = "import time; t = time.perf_counter(); import spsm; print(time.perf_counter() - t)"


def _python(code: str) -> float:
    """Seconds that ``code`` prints, run in a fresh interpreter."""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return float(out.stdout.strip().splitlines()[-1])


def _demo_wall() -> float:
    spsm_cli = Path(sys.executable).with_name("spsm")
    with tempfile.TemporaryDirectory() as scratch:
        start = time.perf_counter()
        subprocess.run([str(spsm_cli), "demo", "--out", scratch, "--json"], capture_output=True, check=True)
        return time.perf_counter() - start


def median_of(runs: int, measure) -> float:
    measure()  # warm-up: file caches, compiled bytecode
    return round(statistics.median(measure() for _ in range(runs)), 2)


def main() -> None:
    p = parser(__doc__, __file__)
    p.add_argument("--repeats", type=int, default=3, help="runs per figure after one warm-up (default 3)")
    args = p.parse_args()
    result = {
        "import_spsm_s": median_of(args.repeats, lambda: _python(IMPORT)),
        "load_pretrained_s": {c: median_of(args.repeats, lambda c=c: _python(LOAD.format(c=c))) for c in CATEGORIES},
        "demo_wall_s": median_of(args.repeats, _demo_wall),
        "repeats": args.repeats,
    }
    finish(result, args.out)


if __name__ == "__main__":
    main()
