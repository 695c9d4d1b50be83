"""Where the how module's Edge Acc (Sec. 7) is lost: its misses split by the size of the partial graph.

    .venv/bin/python experiments/how_misses.py                 # shipped checkpoints, 1000 test steps, about 1 min
    .venv/bin/python experiments/how_misses.py --steps 200     # the steps `spsm eval-modules` scores

A teacher-forcing step whose partial graph G' is one part often does not decide the answer: a seat meeting
a single leg fits at any of the corners that take a leg, and a shelf meeting one side panel at either of its
ends, while Edge Acc counts only the true one as right. With two or more parts in G', the parts already
placed usually say which corner is meant. Prints one JSON object per category: Edge Acc on all steps (as
``spsm eval-modules``), on the one-part and the multi-part steps apart, and the most frequent misses as
"target part <- parts of the target slots" with how many steps of that kind there were.

Each group also gets ``spsm.metrics.edge_symmetry``'s two figures: Edge Acc counting as right an edge set
of a look-alike step (one whose input is the same, so the module cannot tell the two apart), and the
ceiling on exact Edge Acc that such steps put on any model (the mean of 1/k over steps).
"""

from __future__ import annotations

import sys
from collections import Counter
from pathlib import Path

import torch

from spsm.data.toy import CATEGORIES
from spsm.metrics.edge_symmetry import symmetric_edge_scores
from spsm.metrics.protocol import test_steps
from spsm.nn.checkpoint_path import checkpoint_path
from spsm.nn.inspect_how import pair_matrix
from spsm.slots.cache import toy_graphs

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))  # the shared command-line tail
from _common import finish, parser  # noqa: E402

from spsm.nn.modules_io import load_modules


def miss_kind(step) -> str:
    labels, part_of = step.graph.part_labels, step.graph.slot_part
    sources = sorted(labels[int(part_of[v])] for v in step.target_slots)
    return f"{labels[step.target_part]} <- {' + '.join(sources)}"


def one_part(step) -> bool:
    return len(step.partial_parts) == 1


def category_misses(category: str, steps: int, top: int = 5) -> dict:
    how = load_modules(checkpoint_path(category))[0]["how"]
    test = test_steps(toy_graphs(category, "test"), steps)  # spsm eval-modules' steps
    chosen = [pair_matrix(how, s) for s in test]
    hits = [c.correct for c in chosen]

    def group(rows):  # rows: (step, its pair matrix)
        scores = symmetric_edge_scores([s for s, _ in rows], [c.pairs for _, c in rows])
        return {
            "steps": len(rows),
            "misses": sum(not c.correct for _, c in rows),
            "edge_acc": scores["edge_acc"],
            "edge_acc_up_to_twins": scores["edge_acc_up_to_twins"],
            "exact_ceiling": scores["exact_ceiling"],
        }

    rows = list(zip(test, chosen))
    kinds, missed = Counter(miss_kind(s) for s in test), Counter(miss_kind(s) for s, h in zip(test, hits) if not h)
    everything = group(rows)
    return {
        "steps": len(test),
        "edge_acc": everything["edge_acc"],
        "edge_acc_up_to_twins": everything["edge_acc_up_to_twins"],
        "exact_ceiling": everything["exact_ceiling"],
        "one_part": group([r for r in rows if one_part(r[0])]),
        "multi_part": group([r for r in rows if not one_part(r[0])]),
        "top_misses": [{"kind": k, "misses": n, "steps": kinds[k]} for k, n in missed.most_common(top)],
    }


def main(argv=None) -> dict:
    ap = parser(__doc__, __file__)
    ap.add_argument("--category", default="all", help="chair, table, storage, lamp or all")
    ap.add_argument("--steps", type=int, default=1000, help="teacher-forcing test steps (seed as spsm eval-modules)")
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    categories = CATEGORIES if args.category == "all" else (args.category,)
    out = {"steps": args.steps, "categories": {c: category_misses(c, args.steps) for c in categories}}
    return finish(out, args.out)


if __name__ == "__main__":
    main()
