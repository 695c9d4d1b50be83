"""Test-time generation (Sec. 5, supp. B) figures per category, printed as one JSON object.

    .venv/bin/python benchmarks/generate.py                       # shipped checkpoints, 32 shapes each
    .venv/bin/python benchmarks/generate.py -n 8 --category table --checkpoints out/checkpoints

Per category (each also printed to stderr as soon as it is done): attempts (at most
``--max-attempts``, default 4 n), accepted share (%), rejections by reason, graph generation speed
(accepted slot graphs per second, rejected attempts included, assembly not included) with the
default lockstep wave of 8 attempts and with one attempt at a time, mean parts of the accepted
graphs, the share of distinct graphs, the median width of rule 3's NLL window (share of the pool)
and how many candidates rule 2 was applied to per step (median, 90th percentile).  Categories
without a checkpoint are listed as missing.  One torch thread throughout (the generator uses one
thread for its module queries anyway).
"""

from __future__ import annotations

import json
import sys

import numpy as np
import torch
from _common import finish, parser

from spsm.data.toy import CATEGORIES
from spsm.generate.model import WAVE, PretrainedMissing, load_pretrained
from spsm.nn.checkpoint_path import checkpoint_path


def measure(model, n: int, seed: int, wave: int, max_attempts: int, **options) -> dict:
    rep = model.run(n, seed, assemble=False, wave=wave, max_attempts=max_attempts, **options)
    graphs = {(tuple(s.part_bank), tuple(map(tuple, s.graph.contact_edges))) for s in rep.shapes}
    steps = [st for t in [s.trace for s in rep.shapes] + rep.rejected_traces for st in t.steps if st.pool]
    return {
        "attempts": rep.attempts,
        "accepted": rep.accepted,
        "accepted_pct": round(100 * rep.accepted / max(rep.attempts, 1), 1),
        "rejected": rep.rejected,
        "shapes_per_s": round(rep.shapes_per_s, 2),
        "mean_parts": round(float(np.mean([s.graph.num_parts for s in rep.shapes])), 2) if rep.shapes else None,
        "distinct_pct": round(100 * len(graphs) / max(len(rep.shapes), 1), 1),
        # how wide rule 3's window is (share of the pool within the NLL margin) and how many
        # candidates rule 2 was applied to before one was kept (or the window ran out)
        "window_pct_median": round(100 * float(np.median([st.window / st.pool for st in steps])), 1) if steps else None,
        "tried_median": float(np.median([st.tried for st in steps])) if steps else None,
        "tried_p90": float(np.percentile([st.tried for st in steps], 90)) if steps else None,
    }


def main() -> None:
    p = parser(__doc__, __file__)
    p.add_argument("--category", default="all")
    p.add_argument("-n", type=int, default=32, help="accepted shapes to generate per category and setting")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument(
        "--checkpoints",
        default=None,
        help="folder of <category>/modules.pt or <category>.pt (default: the shipped checkpoints)",
    )
    p.add_argument("--max-attempts", type=int, default=None, help="attempts per setting at most (default 4 n)")
    p.add_argument("--sequential", type=int, default=8, help="shapes for the one-attempt-at-a-time timing (0: skip)")
    args = p.parse_args()
    torch.set_num_threads(1)
    out = {}
    for category in CATEGORIES if args.category == "all" else [args.category]:
        try:
            model = load_pretrained(checkpoint_path(category, args.checkpoints), category=category)
        except PretrainedMissing as exc:
            out[category] = {"missing": str(exc)}
            continue
        cap = args.max_attempts or 4 * args.n
        row = {
            "map": measure(model, args.n, args.seed, WAVE, cap),
            "sample": measure(model, args.n, args.seed, WAVE, cap, sample=True),
            "no_symmetry": measure(model, args.n, args.seed, WAVE, cap, symmetry=False),
        }
        if args.sequential:
            row["map_one_at_a_time"] = measure(model, args.sequential, args.seed, 1, 4 * args.sequential)
        out[category] = row
        print(json.dumps({category: row}), file=sys.stderr, flush=True)
    finish(out, args.out)


if __name__ == "__main__":
    main()
