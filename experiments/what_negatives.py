"""Supp. D's what negatives: 32 random cliques (ours) or every clique of 32 random slot graphs (official code)?

    OMP_NUM_THREADS=1 .venv/bin/python experiments/what_negatives.py --category chair --steps 800 --out
    OMP_NUM_THREADS=1 .venv/bin/python experiments/what_negatives.py --category table --start shipped \
        --steps 2000 --lr 3e-4 --out experiments/results/what_negatives_table.json

Trains the what module of one category twice from the same seed with the class schedule's what settings
(``spsm.train.config.class_schedule``: in-batch negatives, Adam 1e-3) for ``--steps`` steps (rounded down to whole
epochs of the schedule's 150), once per reading of ``TrainConfig.negatives_from``, and reports for each: Avg Rank
on the protocol's 200 test steps, the training CPU seconds, and generation with it in place of the shipped what
module (the shipped where and how, MAP, V_target alone highlighted for the how module (``how_decoys=0``), ``-n`` shapes
of two seeds, the paper's assembly): how many attempts rule 3 ends (``all-candidates-rejected``), how many are
accepted, Root and Stab. On tables it also counts the pedestals and the mixed-star pedestals among them (a column
and foot arms from tables of two star types, ``table_failures.py``) and how many of each stand.

``--start shipped`` continues both runs from the shipped what module instead of training from scratch, so the
two readings are compared near the shipped module's accuracy, and keeps the best trained epoch even when the
starting weights score higher on validation (``spsm train --resume`` would keep those); ``--lr`` sets Adam's
rate for both.
"""

from __future__ import annotations

import copy
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import torch

from spsm.evaluation.shapes import as_eval_shapes
from spsm.evaluation.stability import stability_checks
from spsm.evaluation.table import evaluate_shapes
from spsm.generate.model import load_pretrained
from spsm.nn.checkpoint_path import checkpoint_path
from spsm.nn.modules_io import load_modules, save_modules
from spsm.slots.cache import toy_graphs
from spsm.train.config import class_schedule
from spsm.train.loop import train_module
from spsm.train.workflow import module_metrics

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))  # the shared command-line tail
from _common import finish, parser  # noqa: E402

sys.path.insert(0, str(Path(__file__).resolve().parent))
from table_failures import failure_class  # noqa: E402


def pedestals(model, shapes, sources) -> dict:
    """Pedestal tables among ``shapes``, mixed-star or not, and how many of each stand (own stability run)."""
    classes = [failure_class(s, model.bank, sources) for s in shapes]
    stable = [r.stable for r in stability_checks(as_eval_shapes(shapes))]
    out = {}
    for name in ("mixed star", "pedestal, other"):
        mine = [ok for c, ok in zip(classes, stable) if c == name]
        out[name] = {"shapes": len(mine), "stable": sum(mine)}
    return out


def main(argv=None) -> dict:
    ap = parser(__doc__, __file__)
    ap.add_argument("--category", default="chair")
    ap.add_argument("--steps", type=int, default=800)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2], help="generation seeds")
    ap.add_argument("-n", type=int, default=64)
    ap.add_argument("--start", choices=("scratch", "shipped"), default="scratch", help="where both runs start")
    ap.add_argument("--lr", type=float, default=None, help="Adam's rate (default: the class schedule's)")
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    train, val, test = (toy_graphs(args.category, s) for s in ("train", "val", "test"))
    shipped, mc, _ = load_modules(checkpoint_path(args.category, None))
    base = class_schedule(seed=0)["what"]
    if args.lr is not None:
        base = replace(base, lr=args.lr)
    per_epoch = base.steps_per_epoch
    sources = {g.name: g for g in train} if args.category == "table" else None
    out = {"category": args.category, "steps": args.steps, "start": args.start, "settings": base.to_dict(), "rows": []}
    for reading in ("cliques", "graphs"):
        tc = replace(base, epochs=max(1, args.steps // per_epoch), negatives_from=reading)
        start = copy.deepcopy(shipped["what"]) if args.start == "shipped" else None
        if start is not None:
            tc = replace(tc, val_from=0)  # every epoch validated: the best trained one is kept
        t0 = time.process_time()
        trained = {}  # epoch -> weights at its validation (--start shipped keeps the best trained epoch)

        def keep(epoch, module, kept=trained):
            kept[epoch] = copy.deepcopy(module.state_dict())

        what, history = train_module(
            "what",
            train,
            val,
            mc,
            tc,
            progress=False,
            start_from=start,
            on_validation=keep if start is not None else None,
        )
        cpu = time.process_time() - t0
        if start is not None:
            best = max(range(len(history.val)), key=lambda i: history.val[i])
            what.load_state_dict(trained[history.val_epochs[best]])
        row = {
            "negatives_from": reading,
            "train_cpu_s": round(cpu, 1),
            "avg_rank": module_metrics({"what": what}, test)["avg_rank"],
            "validation": [round(v, 2) for v in history.val],
        }
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / f"{args.category}.pt"
            save_modules(path, {**shipped, "what": what}, mc)
            model = load_pretrained(path, category=args.category)
            for seed in args.seeds:
                report = model.run(args.n, seed, how_decoys=0)
                scored = evaluate_shapes(args.category, report.shapes, seed=seed)
                row[f"seed{seed}"] = {
                    "attempts": report.attempts,
                    "accepted": report.accepted,
                    "rule3_ends": report.rejected.get("all-candidates-rejected", 0),
                    "rejected": report.rejected,
                    "root": scored["root"],
                    "stab": scored["stab"],
                    "stab_failures": scored["stab_failures"],
                }
                if sources is not None:
                    row[f"seed{seed}"]["pedestals"] = pedestals(model, report.shapes, sources)
        out["rows"].append(row)
        print(row, file=sys.stderr, flush=True)
    return finish(out, args.out)


if __name__ == "__main__":
    main()
