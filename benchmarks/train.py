"""Training cost: seconds per optimisation step of each module, and time-to-accuracy curves.

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/train.py                  # every category, 40 steps per module
    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/train.py --category chair --steps 100 --threads 2
    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/train.py --curve --category chair --schedule class
    .venv/bin/python benchmarks/train.py --curve --category chair --schedule class --device cuda   # a GPU row

Without ``--curve``: each module runs ``--steps`` training steps of batch 32 the way ``spsm train`` does
(sample, loss, backward, clipping, Adam); the first 5 are warm-up and not timed.  The JSON gives seconds
per step and the projection to the schedule (epochs x steps per epoch; validation not included), per
module and for all three.

With ``--curve``: each module trains on the schedule (``default`` or ``class``, ``--epochs`` /
``--steps-per-epoch`` / ``--lr`` override it), validated after every epoch on the validation steps, and
the JSON gives, per category and module, the validation metric against the optimisation step, the wall
seconds and the process CPU seconds of training (validation excluded), then the test metric of the best
epoch (``spsm eval-modules``' 200 steps).  CPU seconds of a one-thread run are the figure that stays
comparable on a busy machine; the load average at the start and the end is recorded beside them.
"""

from __future__ import annotations

import os
import time
from dataclasses import replace

import numpy as np
import torch
from _common import finish, parser

from spsm.data.toy import CATEGORIES
from spsm.device import module_device, resolve_device
from spsm.nn.build import MODULES, build_module
from spsm.nn.config import ModelConfig
from spsm.slots.cache import toy_graphs
from spsm.train.config import TrainConfig, class_schedule
from spsm.train.loop import METRIC, adam, bank_of, train_module, train_step
from spsm.train.samples import TeacherForcingSamples
from spsm.train.workflow import module_metrics

WARMUP = 5


def seconds_per_step(name: str, train, steps: int, tc: TrainConfig, device="cpu") -> float:
    """Wall seconds of one ``train_step`` (sample a batch, loss, backward, clip, Adam), as ``train_module`` runs it."""
    torch.manual_seed(0)
    rng = np.random.default_rng(0)
    module = build_module(name, ModelConfig()).to(device)
    opt = adam(module, tc.lr)
    samples = TeacherForcingSamples(train, seed=0, length=10**9)
    bank = bank_of(train) if name == "what" else None
    module.train()
    for k in range(WARMUP + steps):
        if k == WARMUP:
            t0 = time.perf_counter()
        train_step(name, module, opt, samples, k, bank, rng, tc)
    if module_device(module).type == "cuda":
        torch.cuda.synchronize()
    return (time.perf_counter() - t0) / steps


def schedule_of(name: str, args) -> TrainConfig:
    tc = class_schedule(args.seed)[name] if args.schedule == "class" else TrainConfig(seed=args.seed)
    over = {"val_from": 0}
    for key in ("epochs", "steps_per_epoch", "lr"):
        if getattr(args, key) is not None:
            over[key] = getattr(args, key)
    return replace(tc, **over, **settings(args.set, tc))


def settings(pairs: list[str], tc: TrainConfig) -> dict:
    """``--set key=value`` pairs as TrainConfig fields, each value read with the type of the field's value."""
    out = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or not hasattr(tc, key):
            raise SystemExit(f"--set {pair!r}: expected FIELD=VALUE with a TrainConfig field, e.g. batch_size=64.")
        kind = type(getattr(tc, key))
        out[key] = value.lower() in ("1", "true", "yes") if kind is bool else kind(value)
    return out


def curve(name: str, category: str, args) -> dict:
    """Validation metric against training step, wall and CPU seconds; the best epoch's test metric."""
    train, val, test = (toy_graphs(category, s) for s in ("train", "val", "test"))
    tc = schedule_of(name, args)
    load = os.getloadavg()[0]
    test_curve = []

    def score_test(epoch, module):  # not timed: train_module pauses its clocks around it
        test_curve.append(module_metrics({name: module}, test)[METRIC[name]])

    watch = score_test if args.test_curve else None
    module, hist = train_module(name, train, val, tc=tc, progress=False, device=args.device, on_validation=watch)
    return {
        "config": {k: v for k, v in tc.to_dict().items() if k != "seed"},
        "metric": METRIC[name],
        "step": [(e + 1) * tc.steps_per_epoch for e in hist.val_epochs],
        "val": [round(v, 2) for v in hist.val],
        "wall_s": [round(s, 1) for s in hist.val_seconds],
        "cpu_s": [round(s, 1) for s in hist.val_cpu_seconds],
        **({"test_each_validation": test_curve} if args.test_curve else {}),
        "best_epoch": hist.best_epoch,
        "test": module_metrics({name: module}, test),
        "load_start_end": [round(load, 2), round(os.getloadavg()[0], 2)],
    }


def main() -> None:
    p = parser(__doc__, __file__)
    p.add_argument("--category", default="all")
    p.add_argument("--module", default="all")
    p.add_argument("--steps", type=int, default=40, help="timed steps per module (without --curve)")
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--curve", action="store_true", help="time-to-accuracy curves instead of seconds per step")
    p.add_argument("--schedule", default="default", choices=("default", "class"))
    p.add_argument("--epochs", type=int, default=None)
    p.add_argument("--steps-per-epoch", type=int, default=None)
    p.add_argument("--lr", type=float, default=None)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument(
        "--test-curve",
        action="store_true",
        help="with --curve: also score the test metric after every validation (a measurement, not used to select)",
    )
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="FIELD=VALUE",
        help="override one TrainConfig field of the schedule, e.g. --set batch_size=64 (repeatable)",
    )
    p.add_argument("--device", default="cpu", help="cpu (default), cuda or auto: a GPU row when there is one")
    args = p.parse_args()
    args.device = str(resolve_device(args.device))
    torch.set_num_threads(args.threads)
    names = list(MODULES) if args.module == "all" else [args.module]
    cats = CATEGORIES if args.category == "all" else [args.category]
    out = {"threads": args.threads, "device": args.device, "schedule": args.schedule, "curve": args.curve}
    for category in cats:
        if args.curve:
            out[category] = {name: curve(name, category, args) for name in names}
            continue
        train = toy_graphs(category, "train")
        per = {name: seconds_per_step(name, train, args.steps, schedule_of(name, args), args.device) for name in names}
        total = {name: schedule_of(name, args).epochs * schedule_of(name, args).steps_per_epoch for name in names}
        out[category] = {
            "s_per_step": {k: round(v, 4) for k, v in per.items()},
            "projected_s": {k: round(v * total[k], 1) for k, v in per.items()},
            "projected_s_all": round(sum(per[k] * total[k] for k in names), 1),
        }
    finish(out, args.out)


if __name__ == "__main__":
    main()
