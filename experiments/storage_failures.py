"""Why generated storage units fall over: 64 units per seed generated as Table 1's ours, each failure put in a class.

    OMP_NUM_THREADS=1 .venv/bin/python experiments/storage_failures.py --seeds 1 2 --out   # about 12 min
    OMP_NUM_THREADS=1 .venv/bin/python experiments/storage_failures.py --sibling-copies      # spsm generate's option

One way a unit fails that the modules choose and the assembly (Sec. 6: it pulls touching slots together, moves
and scales parts, and knows no floor) cannot repair:
- uneven legs: the legs under the bottom come from two or more source shapes and their feet differ in height
  by more than 1 % of the unit's height, so one leg ends above the floor. A leg touches only the bottom, and
  nothing in Sec. 6's objective makes legs equally long.
Everything else is "other". For each uneven-legs unit the script also re-scores (``spsm.generate.rescore``) the
step at which the second leg was retrieved and reports how far above that step's best NLL the first leg's own
symmetry group lay: beyond rule 3's margin of 100 the symmetry re-ranking (Sec. 5) cannot reach it.
Prints one JSON object per seed: the stable count, how many units of each class stood and fell, each failure.
"""

from __future__ import annotations

import sys
from collections import Counter
from pathlib import Path

import numpy as np
import torch

from spsm.evaluation.shapes import as_eval_shapes
from spsm.evaluation.stability import stability_checks
from spsm.generate.model import load_pretrained
from spsm.generate.rescore import step_candidates

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))  # the shared command-line tail
from _common import finish, parser  # noqa: E402

UNEVEN = 0.01
"""Feet further apart in height than this share of the unit's height make "uneven legs"."""


def legs_of(shape) -> list[int]:
    """The parts labelled leg, in the order the attempt attached them (part k > 0 came at step k - 1)."""
    return [p for p, label in enumerate(shape.graph.part_labels) if label == "leg"]


def uneven_legs(shape, bank) -> bool:
    legs = legs_of(shape)
    if len({bank.source(shape.part_bank[p])[0] for p in legs}) < 2:
        return False
    bounds = np.stack([np.asarray(m.bounds, float) for m in shape.part_meshes])
    height = bounds[:, 1, 1].max() - bounds[:, 0, 1].min()
    feet = bounds[legs, 0, 1]
    return bool(feet.max() - feet.min() > UNEVEN * height)


def first_group_gap(model, shape) -> float | None:
    """How far the best of the first leg's own source group lay above the best NLL, at the step that
    retrieved the second leg (None when the first leg had no group, or its group lay beyond 300)."""
    legs = legs_of(shape)
    if len(legs) < 2:
        return None
    bank = model.bank
    group = bank.group_of[shape.part_bank[legs[0]]]
    scored = step_candidates(model, shape.trace, legs[1] - 1)  # every clique within REACH (300) of the best
    own = [c.nll for c in scored.candidates if group >= 0 and bank.group_of[c.entry] == group]
    return round(min(own) - scored.best_nll, 1) if own else None  # None: no group, or beyond 300


def seed_row(model, n: int, seed: int, sibling_copies: bool) -> dict:
    shapes = model.run(n, seed, sibling_copies=sibling_copies).shapes
    results = stability_checks(as_eval_shapes(shapes))
    classes = ["uneven legs" if uneven_legs(s, model.bank) else "other" for s in shapes]
    failures = []
    for k, (s, r, c) in enumerate(zip(shapes, results, classes)):
        if r.stable:
            continue
        failure = {
            "shape": k,
            "reason": r.reason,
            "class": c,
            "sources": len({model.bank.source(e)[0] for e in s.part_bank}),
        }
        if c == "uneven legs" and not sibling_copies:
            failure["first_group_nll_above_best"] = first_group_gap(model, s)
        failures.append(failure)
    stood, fell = Counter(c for c, r in zip(classes, results) if r.stable), Counter(f["class"] for f in failures)
    return {
        "seed": seed,
        "shapes": len(shapes),
        "stable": len(shapes) - len(failures),
        "classes": {c: {"stable": stood[c], "unstable": fell[c]} for c in sorted(set(classes))},
        "failures": failures,
    }


def main(argv=None) -> dict:
    ap = parser(__doc__, __file__)
    ap.add_argument("-n", type=int, default=64)
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--sibling-copies", action="store_true", help="generate as spsm generate --sibling-copies")
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    model = load_pretrained("storage")
    rows = [seed_row(model, args.n, seed, args.sibling_copies) for seed in args.seeds]
    return finish({"sibling_copies": args.sibling_copies, "n": args.n, "seeds": rows}, args.out)


if __name__ == "__main__":
    main()
