"""The main job's time and where it goes, printed as one JSON object.

    .venv/bin/python benchmarks/demo.py [--repeats 3] [--rows] [--out]
    .venv/bin/python benchmarks/demo.py --against ../old-checkout [--repeats 3]   # side by side

``--against DIR`` times ``spsm demo`` of this checkout and of the checkout at DIR (run with this venv and
``PYTHONPATH=DIR``, so only spsm's own code differs) in alternation, fresh processes, ``--repeats`` runs
each after one warm-up each, and gives both medians, their ratio, and ``/proc/loadavg`` beside every run:
on a shared machine the ratio of one series holds better than two figures of different days.

Each figure is the median of ``--repeats`` runs in fresh processes (one warm-up first), so that imports and file
caches count as a user meets them:

- ``import spsm`` (lazy: nothing heavy), and ``import spsm, torch`` plus everything ``load_pretrained`` imports;
- ``spsm.load_pretrained(category)`` once those modules are imported, and its parts: reading the checkpoint and
  building the modules, reading the slot graphs, the retrieval bank, the bank's encodings (``BankScorer``) and the
  OCSVMs;
- ``spsm demo`` as the README runs it (three shapes per category, one worker process per core) and with
  ``--workers 1`` (everything in one process), wall clock;
- assembled shapes per second per category: ``model.run(8)`` (generation, hydration and Sec. 6 assembly, the
  paper's Adam schedule) plus the demo's Root / Stab verdicts, after loading; and the same with
  ``spsm.FAST_ASSEMBLY`` (Gauss-Newton, not in the paper);
- with ``--rows``: a Table 1 row's time per category, ``spsm evaluate --category C -n 32`` wall clock (one run each).

Run it on a quiet machine: the figures double beside another CPU job.  Every result records the machine
(``machine``: CPU model, family, cores, clock, AVX-512 flags, torch and BLAS threads) and the load average.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import finish, parser
from _machine import load_average, machine

from spsm.data.toy import CATEGORIES

IMPORT = "import time; t = time.perf_counter(); import spsm; print(time.perf_counter() - t)"
HEAVY = (
    "import time; t = time.perf_counter(); import spsm, torch, spsm.generate.model, spsm.evaluation.stability; "
    "print(time.perf_counter() - t)"
)
LOAD_PARTS = """
import json, time
import spsm, spsm.generate.model
from spsm.assembly.optimize import one_thread
from spsm.generate.bank import RetrievalBank
from spsm.generate.outliers import OutlierModel
from spsm.generate.scoring import BankScorer
from spsm.nn.checkpoint_path import checkpoint_path
from spsm.nn.modules_io import load_modules
from spsm.slots.cache import toy_graphs
c = {c!r}
t = [time.perf_counter()]
modules = {{k: m.eval() for k, m in load_modules(checkpoint_path(c), device="cpu")[0].items()}}
t.append(time.perf_counter())
graphs = toy_graphs(c, "train"); t.append(time.perf_counter())
bank = RetrievalBank(graphs); t.append(time.perf_counter())
with one_thread():
    BankScorer(modules, bank)
t.append(time.perf_counter())
OutlierModel(graphs); t.append(time.perf_counter())
spsm.load_pretrained(c, device="cpu"); t.append(time.perf_counter())
names = ["modules", "graphs", "bank", "bank_encodings", "ocsvm", "load_pretrained"]
print(json.dumps({{n: b - a for n, a, b in zip(names, t, t[1:])}}))
"""
RATE = """
import json, time
import spsm
from spsm.workflows.demo import shape_verdicts
model = spsm.load_pretrained({c!r}, device="cpu")
t = time.perf_counter()
report = model.run(8, 0, assembly={assembly})
shape_verdicts([({c!r}, s) for s in report.shapes])
print(json.dumps(len(report.shapes) / (time.perf_counter() - t)))
"""


def _python(code: str):
    """What ``code`` prints last (JSON), run in a fresh interpreter."""
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def _wall(*args, out: bool = True, checkout=None) -> float:
    """Wall seconds of ``spsm *args`` (writing into a scratch folder when ``out``); with ``checkout`` the
    spsm of that folder runs (``python -m spsm`` with ``PYTHONPATH``)."""
    env = dict(os.environ)
    if checkout is None:
        command = [str(Path(sys.executable).with_name("spsm"))]
    else:
        command = [sys.executable, "-m", "spsm"]
        env["PYTHONPATH"] = str(Path(checkout).resolve())
    with tempfile.TemporaryDirectory() as scratch:
        start = time.perf_counter()
        where = ["--out", scratch] if out else []
        # cwd: the scratch folder, so that a checkout in the current folder does not shadow PYTHONPATH
        run = [*command, *args, *where, "--json", "--quiet"]
        subprocess.run(run, capture_output=True, check=True, env=env, cwd=scratch)
        return time.perf_counter() - start


def _imported_from(checkout) -> str:
    """The folder ``import spsm`` finds with ``PYTHONPATH=checkout`` (None: this checkout)."""
    env = dict(os.environ, PYTHONPATH=str(Path(checkout).resolve())) if checkout else None
    code = "import spsm, pathlib; print(pathlib.Path(spsm.__file__).parent.parent)"
    with tempfile.TemporaryDirectory() as scratch:
        run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, cwd=scratch)
    return run.stdout.strip()


def side_by_side(against, runs: int, args=("demo",)) -> dict:
    """``spsm *args`` of this checkout and of ``against``, alternating, ``runs`` each after a warm-up each."""
    here, there = _imported_from(None), _imported_from(against)
    if here == there:
        raise SystemExit(f"--against {against}: both runs would import spsm from {here}.")
    series = {"new": [], "old": []}
    for k in range(runs + 1):
        for name, checkout in (("new", None), ("old", against)):
            before = load_average()
            seconds = _wall(*args, checkout=checkout)
            if k:  # the first pair warms file caches and compiled bytecode
                series[name].append({"seconds": seconds, "loadavg_before": before, "loadavg_after": load_average()})
    medians = {name: statistics.median(r["seconds"] for r in rs) for name, rs in series.items()}
    return {
        "command": ["spsm", *args],
        "new_checkout": here,
        "old_checkout": there,
        "median_s": medians,
        "speed_up": medians["old"] / medians["new"],
        "runs": series,
    }


def median_of(runs: int, measure):
    """The median of ``runs`` measurements after one warm-up (file caches, compiled bytecode); dicts per key."""
    measure()
    got = [measure() for _ in range(runs)]
    if isinstance(got[0], dict):
        return {k: round(statistics.median(g[k] for g in got), 3) for k in got[0]}
    return round(statistics.median(got), 2)


def main() -> None:
    p = parser(__doc__, __file__)
    p.add_argument("--repeats", type=int, default=3, help="runs per figure after one warm-up (default 3)")
    p.add_argument("--rows", action="store_true", help="also time `spsm evaluate -n 32` per category (one run each)")
    p.add_argument("--against", metavar="DIR", help="time `spsm demo` here and in the checkout DIR, alternating")
    args = p.parse_args()
    r = args.repeats
    if args.against:
        finish({"machine": machine(), "side_by_side": side_by_side(args.against, r), "repeats": r}, args.out)
        return
    result = {
        "machine": machine(),
        "loadavg_before": load_average(),
        "import_spsm_s": median_of(r, lambda: _python(IMPORT)),
        "import_for_loading_s": median_of(r, lambda: _python(HEAVY)),
        "load_pretrained_s": {c: median_of(r, lambda c=c: _python(LOAD_PARTS.format(c=c))) for c in CATEGORIES},
        "demo_wall_s": median_of(r, lambda: _wall("demo")),
        "demo_one_process_wall_s": median_of(r, lambda: _wall("demo", "--workers", "1")),
        "assembled_shapes_per_s": {
            solver: {
                c: round(median_of(r, lambda c=c, a=a: _python(RATE.format(c=c, assembly=a))), 2) for c in CATEGORIES
            }
            for solver, a in (("paper_adam", "None"), ("gauss_newton", "spsm.FAST_ASSEMBLY.replace(restarts=0)"))
        },
        "repeats": r,
        "loadavg_after": load_average(),
    }
    if args.rows:
        result["table1_row_s"] = {
            c: round(_wall("evaluate", "--category", c, "-n", "32", out=False), 1) for c in CATEGORIES
        }
    finish(result, args.out)


if __name__ == "__main__":
    main()
