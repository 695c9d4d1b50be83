"""Where the how module's Edge Acc (Sec. 7) is lost: its misses split by the size of the partial graph.

    .venv/bin/python benchmarks/how_misses.py                 # shipped checkpoints, 1000 test steps, about 1 min
    .venv/bin/python benchmarks/how_misses.py --steps 200     # the steps `spsm eval-modules` scores

A teacher-forcing step whose partial graph G' is one part often does not decide the answer: a seat meeting
a single leg fits at any of the corners that take a leg, and a shelf meeting one side panel at either of its
ends, while Edge Acc counts only the true one as right. With two or more parts in G', the parts already
placed usually say which corner is meant. Prints one JSON object per category: Edge Acc on all steps (as
``spsm eval-modules``), on the one-part and the multi-part steps apart, and the most frequent misses as
"target part <- parts of the target slots" with how many steps of that kind there were.
"""

from __future__ import annotations

import argparse
import json
from collections import Counter

import torch

from spsm.cli import EVAL_SEED
from spsm.data.toy import CATEGORIES
from spsm.nn.inspect import edge_hits, module_checkpoint
from spsm.slots.cache import toy_graphs
from spsm.train.modules_io import load_modules
from spsm.train.samples import fixed_steps


def miss_kind(step) -> str:
    labels, part_of = step.graph.part_labels, step.graph.slot_part
    sources = sorted(labels[int(part_of[v])] for v in step.target_slots)
    return f"{labels[step.target_part]} <- {' + '.join(sources)}"


def one_part(step) -> bool:
    return len({int(step.graph.slot_part[v]) for v in step.partial_slots}) == 1


def category_misses(category: str, steps: int, top: int = 5) -> dict:
    how = load_modules(module_checkpoint(category))[0]["how"]
    test = fixed_steps(toy_graphs(category, "test"), steps, EVAL_SEED + 2)     # spsm eval-modules' steps
    hits = edge_hits(how, test)
    share = lambda rows: round(100.0 * sum(h for _, h in rows) / len(rows), 1) if rows else None
    single = [(s, h) for s, h in zip(test, hits) if one_part(s)]
    multi = [(s, h) for s, h in zip(test, hits) if not one_part(s)]
    kinds, missed = Counter(miss_kind(s) for s in test), Counter(miss_kind(s) for s, h in zip(test, hits) if not h)
    return {
        "steps": len(test),
        "edge_acc": share(list(zip(test, hits))),
        "one_part": {"steps": len(single), "misses": sum(not h for _, h in single), "edge_acc": share(single)},
        "multi_part": {"steps": len(multi), "misses": sum(not h for _, h in multi), "edge_acc": share(multi)},
        "top_misses": [{"kind": k, "misses": n, "steps": kinds[k]} for k, n in missed.most_common(top)],
    }


def main(argv=None) -> dict:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--category", default="all", help="chair, table, storage, lamp or all")
    ap.add_argument("--steps", type=int, default=1000, help="teacher-forcing test steps (seed as spsm eval-modules)")
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    categories = CATEGORIES if args.category == "all" else (args.category,)
    out = {"steps": args.steps, "categories": {c: category_misses(c, args.steps) for c in categories}}
    print(json.dumps(out, indent=1))
    return out


if __name__ == "__main__":
    main()
