"""What share of attempts the OCSVM accepts from briefly trained modules (notebook 09's attempt budget).

    OMP_NUM_THREADS=1 python experiments/build_acceptance.py [STEP_FACTOR]
    (and the same under MKL_CBWR=COMPATIBLE ATEN_CPU_CAPABILITY=default, or MKL_CBWR=SSE4_2 ATEN_CPU_CAPABILITY=avx2)

The course's answer key trained by ``train_live`` (``LIVE_STEPS`` times STEP_FACTOR, default 1), then 256 MAP
attempts of a ``GenerationModel`` built from them: attempts, accepted, rejections by reason.  Prints one JSON object.
"""

from __future__ import annotations

import json
import sys

from spsm.course import LIVE_STEPS, answers, train_live
from spsm.generate.model import GenerationModel

if __name__ == "__main__":
    factor = float(sys.argv[1]) if len(sys.argv) > 1 else 1.0
    key = {"where": answers.MyWhere, "what": answers.MyWhat, "how": answers.MyHow}
    modules = {
        n: train_live(n, "chair", steps=int(LIVE_STEPS[n] * factor), module_class=c, progress=False).module
        for n, c in key.items()
    }
    report = GenerationModel(modules, "chair").run(n=256, seed=0, max_attempts=256, assemble=False)
    print(
        json.dumps(
            {
                "step_factor": factor,
                "attempts": report.attempts,
                "accepted": report.accepted,
                "rejected": dict(report.rejected),
            },
            indent=1,
        )
    )
