"""Supp. D's what negatives: 32 random cliques (ours) or every clique of 32 random slot graphs (official code)?

    OMP_NUM_THREADS=1 .venv/bin/python experiments/what_negatives.py --category chair --steps 800 --out

Trains the what module of one category twice from the same seed with the class schedule's what settings
(``spsm.train.config.class_schedule``: in-batch negatives, Adam 1e-3) for ``--steps`` steps (whole epochs of
200), once per reading of ``TrainConfig.negatives_from``, and reports for each: Avg Rank on the protocol's 200
test steps, the training CPU seconds, and generation with it in place of the shipped what module (the shipped
where and how, MAP, the paper's test input for the how module (``how_decoys=0``), ``-n`` shapes of two seeds,
the paper's assembly): how many attempts rule 3 ends (``all-candidates-rejected``), how many are accepted, Root
and Stab.
"""

from __future__ import annotations

import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import torch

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


def main(argv=None) -> dict:
    ap = parser(__doc__, __file__)
    ap.add_argument("--category", default="chair")
    ap.add_argument("--steps", type=int, default=800)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2], help="generation seeds")
    ap.add_argument("-n", type=int, default=64)
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    train, val, test = (toy_graphs(args.category, s) for s in ("train", "val", "test"))
    shipped, mc, _ = load_modules(checkpoint_path(args.category, None))
    base = class_schedule(seed=0)["what"]
    per_epoch = base.steps_per_epoch
    out = {"category": args.category, "steps": args.steps, "settings": base.to_dict(), "rows": []}
    for reading in ("cliques", "graphs"):
        tc = replace(base, epochs=max(1, args.steps // per_epoch), negatives_from=reading)
        t0 = time.process_time()
        what, history = train_module("what", train, val, mc, tc, progress=False)
        cpu = time.process_time() - t0
        row = {
            "negatives_from": reading,
            "train_cpu_s": round(cpu, 1),
            "avg_rank": module_metrics({"what": what}, test)["avg_rank"],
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
        out["rows"].append(row)
        print(row, file=sys.stderr, flush=True)
    return finish(out, args.out)


if __name__ == "__main__":
    main()
