"""Wall time of each module and step check of the course on its answer key (what a student waits for per check).

    python benchmarks/course_checks.py

One torch thread, as in the notebooks.  Each check runs twice in one process: the first run loads the shipped
checkpoint and the toy chairs (the figure a student meets first), the second reuses them.  Prints one JSON object:
per exercise whether the answer key passes and both times in seconds, and the machine's CPU.
"""

from __future__ import annotations

import json
import os
import platform
import time

os.environ.setdefault("OMP_NUM_THREADS", "1")

import torch  # noqa: E402

from spsm.course import check  # noqa: E402
from spsm.course.checks import answers  # noqa: E402

KEYS = {
    "encoder-module": answers.MyEncoder,
    "where-module": answers.MyWhere,
    "what-module": answers.MyWhat,
    "how-module": answers.MyHow,
    "where-training-step": answers.train_step,
    "generation-step": answers.generation_step,
    "attempt-loop": answers.attempt,
    "assembly-loop": answers.optimize,
}


def cpu_model() -> str:
    try:
        with open("/proc/cpuinfo") as f:
            return next(line.split(":", 1)[1].strip() for line in f if line.startswith("model name"))
    except (OSError, StopIteration):
        return platform.processor() or "unknown"


def main() -> None:
    torch.set_num_threads(1)
    out = {"cpu": cpu_model(), "checks": {}}
    for exercise_id, key in KEYS.items():
        times = []
        for _ in range(2):
            start = time.perf_counter()
            ok = check(exercise_id, key, verbose=False)
            times.append(time.perf_counter() - start)
        out["checks"][exercise_id] = {"passes": ok, "first_s": times[0], "again_s": times[1]}
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
