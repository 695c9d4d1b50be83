"""Test-time generation (Sec. 5, supp. B) figures per category, printed as one JSON object.

    .venv/bin/python benchmarks/generate.py                       # shipped checkpoints, 32 shapes each
    .venv/bin/python benchmarks/generate.py -n 8 --category table --checkpoints out/checkpoints

Per category: attempts, accepted share (%), rejections by reason, graph generation speed
(accepted slot graphs per second, rejected attempts included, assembly not included) with the
default lockstep wave of 8 attempts and with one attempt at a time, mean parts of the accepted
graphs, and the share of distinct graphs.  Categories without a checkpoint are listed as missing.
One torch thread throughout (the generator uses one thread for its module queries anyway).
"""

from __future__ import annotations

import argparse
import json
import numpy as np
import torch

from spsm.data.toy import CATEGORIES
from spsm.generate.model import WAVE, PretrainedMissing, checkpoint_path, load_pretrained


def measure(model, n: int, seed: int, wave: int, **options) -> dict:
    rep = model.run(n, seed, assemble=False, wave=wave, **options)
    graphs = {(tuple(s.part_bank), tuple(map(tuple, s.graph.contact_edges))) for s in rep.shapes}
    return {"attempts": rep.attempts, "accepted": rep.accepted,
            "accepted_pct": round(100 * rep.accepted / max(rep.attempts, 1), 1),
            "rejected": rep.rejected, "shapes_per_s": round(rep.shapes_per_s, 2),
            "mean_parts": round(float(np.mean([s.graph.num_parts for s in rep.shapes])), 2) if rep.shapes else None,
            "distinct_pct": round(100 * len(graphs) / max(len(rep.shapes), 1), 1)}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--category", default="all")
    p.add_argument("-n", type=int, default=32, help="accepted shapes to generate per category and setting")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--checkpoints", default=None, help="folder of <category>.pt (default: toy_data/checkpoints)")
    p.add_argument("--sequential", type=int, default=8, help="shapes for the one-attempt-at-a-time timing (0: skip)")
    args = p.parse_args()
    torch.set_num_threads(1)
    out = {}
    for category in (CATEGORIES if args.category == "all" else [args.category]):
        try:
            model = load_pretrained(checkpoint_path(category, args.checkpoints), category=category)
        except PretrainedMissing as exc:
            out[category] = {"missing": str(exc)}
            continue
        row = {"map": measure(model, args.n, args.seed, WAVE),
               "sample": measure(model, args.n, args.seed, WAVE, sample=True),
               "no_symmetry": measure(model, args.n, args.seed, WAVE, symmetry=False)}
        if args.sequential:
            row["map_one_at_a_time"] = measure(model, args.sequential, args.seed, 1)
        out[category] = row
    print(json.dumps(out))


if __name__ == "__main__":
    main()
