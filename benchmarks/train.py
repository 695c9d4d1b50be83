"""Training cost: seconds per optimisation step of each module, and the default run.

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/train.py                  # every category, 40 steps per module
    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/train.py --category chair --steps 100 --threads 2

Each module runs ``--steps`` training steps of batch 32 the way ``spsm train`` does (sample, loss,
backward, clipping, Adam); the first 5 are warm-up and not timed.  The JSON gives seconds per step and
the projection to the default schedule (``TrainConfig``: epochs x steps per epoch; the per-epoch
validation is not included), per module and for all three.  Wall clock: run it on a quiet machine.
"""

from __future__ import annotations

import time

import numpy as np
import torch
from _common import finish, parser

from spsm.data.toy import CATEGORIES
from spsm.nn.build import MODULES, build_module
from spsm.nn.config import ModelConfig
from spsm.slots.cache import toy_graphs
from spsm.train.config import TrainConfig
from spsm.train.loop import bank_of, train_step
from spsm.train.samples import TeacherForcingSamples

WARMUP = 5


def seconds_per_step(name: str, train, steps: int) -> float:
    """Wall seconds of one ``train_step`` (sample a batch, loss, backward, clip, Adam), as ``train_module`` runs it."""
    tc, mc = TrainConfig(), ModelConfig()
    torch.manual_seed(0)
    rng = np.random.default_rng(0)
    module = build_module(name, mc)
    opt = torch.optim.Adam(module.parameters(), lr=tc.lr)
    samples = TeacherForcingSamples(train, seed=0, length=10**9)
    bank = bank_of(train) if name == "what" else None
    module.train()
    for k in range(WARMUP + steps):
        if k == WARMUP:
            t0 = time.perf_counter()
        train_step(name, module, opt, samples, k, bank, rng, tc)
    return (time.perf_counter() - t0) / steps


def main() -> None:
    p = parser(__doc__, __file__)
    p.add_argument("--category", default="all")
    p.add_argument("--steps", type=int, default=40)
    p.add_argument("--threads", type=int, default=1)
    args = p.parse_args()
    torch.set_num_threads(args.threads)
    default = TrainConfig()
    total_steps = default.epochs * default.steps_per_epoch
    out = {"threads": args.threads, "default_steps_per_module": total_steps}
    for category in CATEGORIES if args.category == "all" else [args.category]:
        train = toy_graphs(category, "train")
        per = {name: seconds_per_step(name, train, args.steps) for name in MODULES}
        out[category] = {
            "s_per_step": {k: round(v, 4) for k, v in per.items()},
            "projected_s": {k: round(v * total_steps, 1) for k, v in per.items()},
            "projected_s_all": round(sum(per.values()) * total_steps, 1),
        }
    finish(out, args.out)


if __name__ == "__main__":
    main()
