"""How long the command line takes to answer before any work: --help, each command's --help, refusals.

    python benchmarks/startup.py [--repeats 7] [--out]

Each case runs ``python -m spsm ARGS`` in a fresh process ``--repeats`` times after one warm-up and reports the
median wall time and the median CPU time (user + system, of the process: less moved by other jobs on the
machine) in seconds, with the exit code and the heavy libraries the process imported (none expected: they
load when a command starts its work).  The CPU model and the load average are recorded beside the figures.
"""

from __future__ import annotations

import os
import platform
import resource
import statistics
import subprocess
import sys
import time

from _common import finish, parser

HEAVY = ("torch", "trimesh", "scipy", "sklearn", "matplotlib", "pybullet")
COMMANDS = ("demo", "train", "eval-modules", "generate", "evaluate", "compare", "data", "toy-data", "graphs")
CASES = {
    "spsm --help": ["--help"],
    **{f"spsm {c} --help": [c, "--help"] for c in COMMANDS + ("partnet", "course")},
    "refusal: generate -n 0": ["generate", "-n", "0"],
    "refusal: generate --score banana": ["generate", "--score", "banana"],
    "refusal: evaluate --method bogus": ["evaluate", "--method", "bogus"],
    "refusal: train --epochs 0": ["train", "--epochs", "0"],
    "refusal: demo --per-category 0": ["demo", "--per-category", "0"],
    "refusal: compare (no records)": ["compare"],
}
PROBE = (
    "import runpy, sys, atexit\n"
    "atexit.register(lambda: sys.stderr.write('\\nHEAVY ' + ','.join(m for m in {heavy!r} if m in sys.modules)))\n"
    "sys.argv = ['spsm'] + sys.argv[1:]\n"
    "runpy.run_module('spsm', run_name='__main__')\n"
)


def cpu_model() -> str:
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def time_case(args: list[str], repeats: int) -> dict:
    probe = PROBE.format(heavy=HEAVY)
    seconds, cpu, heavy, code = [], [], "", None
    for k in range(repeats + 1):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        done = subprocess.run([sys.executable, "-c", probe, *args], capture_output=True, text=True)
        wall = time.perf_counter() - t0
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if k:  # the first run warms the file cache
            seconds.append(wall)
            cpu.append(after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime)
        code = done.returncode
        heavy = done.stderr.rpartition("HEAVY ")[2].strip()
    return {
        "median_s": statistics.median(seconds),
        "median_cpu_s": statistics.median(cpu),
        "runs_s": seconds,
        "exit": code,
        "heavy_imported": heavy,
    }


def main() -> None:
    p = parser(__doc__, __file__)
    p.add_argument("--repeats", type=int, default=7)
    args = p.parse_args()
    load_before = os.getloadavg()[0]
    cases = {name: time_case(argv, args.repeats) for name, argv in CASES.items()}
    slowest = max(cases, key=lambda name: cases[name]["median_s"])
    finish(
        {
            "cpu": cpu_model(),
            "python": platform.python_version(),
            "repeats": args.repeats,
            "load_average_1min": [load_before, os.getloadavg()[0]],
            "slowest": slowest,
            "slowest_median_s": cases[slowest]["median_s"],
            "cases": cases,
        },
        args.out,
    )


if __name__ == "__main__":
    main()
