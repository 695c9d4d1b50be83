"""How far a lesson's short training run moves between math-library code paths (the thresholds of ``LIVE_CLAIMS``).

    OMP_NUM_THREADS=1 python experiments/live_run_spread.py
    OMP_NUM_THREADS=1 MKL_CBWR=COMPATIBLE ATEN_CPU_CAPABILITY=default python experiments/live_run_spread.py
    OMP_NUM_THREADS=1 MKL_CBWR=SSE4_2 ATEN_CPU_CAPABILITY=avx2 python experiments/live_run_spread.py

Per module (where, what, how on the toy chairs), the package's module and the course's answer key
(``spsm.course.answers``) trained by ``train_live`` from the same seed: metric before / after, the test loss
before / after / shipped, and whether each statement of ``LiveRun.claims`` holds.  Prints one JSON object.
"""

from __future__ import annotations

import json

from spsm.course import answers, train_live
from spsm.metrics.protocol import test_steps
from spsm.slots.cache import toy_graphs

KEY = {"where": answers.MyWhere, "what": answers.MyWhat, "how": answers.MyHow}

if __name__ == "__main__":
    steps = test_steps(toy_graphs("chair", "test"), 200)
    out = {}
    for name in ("where", "what", "how"):
        for who, cls in (("spsm", None), ("key", KEY[name])):
            r = train_live(name, "chair", eval_steps=steps, progress=False, module_class=cls)
            out[f"{name}/{who}"] = {
                "before": round(r.before, 2),
                "after": round(r.after, 2),
                "test_loss": [round(x, 3) for x in r.test_loss],
                "claims": dict(r.claims()),
            }
    print(json.dumps(out, indent=1))
