"""Wall time of a teacher's commands, from ``spsm course --nbgrader`` to a gradebook, on a class of three.

    python benchmarks/teach.py [--notebook 03_where_to_attach] [--out benchmarks/results/teach.json]

Writes the nbgrader course into a temporary folder and times, each as its own process: ``spsm course --nbgrader``
(every notebook), ``nbgrader generate_assignment``, ``nbgrader autograde`` of three submissions (the answer key
filled in; the answer key in the first half of the exercises only; the release untouched), ``spsm course --grade``
on the same three, ``nbgrader generate_feedback`` and ``nbgrader export``.  Needs the ``teach`` extra.  Prints one
JSON object: the seconds of each command, the scores, the CPU model and the load average when it started (the
figures grow with other jobs on the machine).
"""

from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _common import finish, parser


def cpu_model() -> str:
    for line in Path("/proc/cpuinfo").read_text().splitlines() if Path("/proc/cpuinfo").exists() else []:
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return platform.processor() or "unknown"


def timed(argv, cwd, env, seconds, label):
    print(f"{label} ...", file=sys.stderr, flush=True)
    start = time.perf_counter()
    out = subprocess.run(argv, cwd=cwd, env=env, capture_output=True, text=True)
    seconds[label] = time.perf_counter() - start
    if out.returncode != 0:
        sys.exit(f"{label} failed:\n{out.stderr[-3000:]}")
    return out


def handed_in(source: dict, release: dict, share: float) -> dict:
    """The release with the answer key typed into the first ``share`` of its solution cells."""
    key = [c for c in source["cells"] if c["metadata"].get("nbgrader", {}).get("solution")]
    nb = json.loads(json.dumps(release))
    slots = [c for c in nb["cells"] if c["metadata"].get("nbgrader", {}).get("solution")]
    for cell, answer in list(zip(slots, key))[: round(share * len(slots))]:
        cell["source"] = answer["source"]
    return nb


def main() -> None:
    p = parser(__doc__, __file__)
    p.add_argument("--notebook", default="03_where_to_attach", help="the assignment to grade (default: %(default)s)")
    args = p.parse_args()
    load = os.getloadavg()[0]
    env = {**os.environ, "PATH": str(Path(sys.executable).parent) + os.pathsep + os.environ.get("PATH", "")}
    env["OMP_NUM_THREADS"] = "1"
    seconds, name = {}, args.notebook
    with tempfile.TemporaryDirectory() as tmp:
        course = Path(tmp) / "course"
        env["JUPYTER_CONFIG_DIR"] = str(Path(tmp) / "jupyter-config")
        spsm, nbgrader = [sys.executable, "-m", "spsm"], [sys.executable, "-m", "nbgrader"]
        timed([*spsm, "course", "--nbgrader", str(course), "--quiet"], tmp, env, seconds, "spsm course --nbgrader")
        timed([*nbgrader, "generate_assignment", name], course, env, seconds, "nbgrader generate_assignment")
        source = json.loads((course / "source" / name / f"{name}.ipynb").read_text())
        release = json.loads((course / "release" / name / f"{name}.ipynb").read_text())
        for student, share in (("key", 1.0), ("half", 0.5), ("untouched", 0.0)):
            target = course / "submitted" / student / name / f"{name}.ipynb"
            target.parent.mkdir(parents=True)
            target.write_text(json.dumps(handed_in(source, release, share)))
        timed([*nbgrader, "autograde", name], course, env, seconds, "nbgrader autograde")
        grade = [*spsm, "course", "--grade", str(course / "submitted"), "--json", "--quiet"]
        verdicts = json.loads(timed(grade, tmp, env, seconds, "spsm course --grade").stdout.strip().splitlines()[-1])
        timed([*nbgrader, "generate_feedback", name], course, env, seconds, "nbgrader generate_feedback")
        timed([*nbgrader, "export"], course, env, seconds, "nbgrader export")
        scores = (course / "grades.csv").read_text().splitlines()
    finish(
        {
            "notebook": name,
            "students": 3,
            "seconds": seconds,
            "gradebook_csv": scores,
            "grade": verdicts,
            "cpu": cpu_model(),
            "cores": os.cpu_count(),
            "load_average_at_start": load,
        },
        args.out,
    )


if __name__ == "__main__":
    main()
