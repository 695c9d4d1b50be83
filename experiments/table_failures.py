"""Why generated tables fall over: Table 1's "ours" table row regenerated, each unstable shape put in a class.

    .venv/bin/python experiments/table_failures.py            # -n 32 --seed 0, as benchmarks/table.py; about 3 min
    .venv/bin/python experiments/table_failures.py --consistent-edges      # the consistent-edges row instead

Two ways a table fails that the modules cannot avoid and the assembly (Sec. 6: it moves and scales parts, never
turns them) cannot repair:
- mixed star: a pedestal whose column and star-foot arms come from tables of two star types, one with arms along
  x and z and one with diagonal arms. The what module ranks columns of both kinds alike for one arm, and an arm
  never turns to meet the column's slot;
- diagonal apron: an apron whose two legs stand under top corners that differ in both x and z. The how module
  scores each (target slot, clique slot) pair on its own (Sec. 5's f_edge), so when a top joins two legs of an
  apron it has no way to choose their corners together: either front corner fits each leg alike.
Everything else is "other". Prints one JSON object: the stable count, how many shapes of each class stood and
fell (a class is a cause of failure only if its shapes fall more often than the rest), and each unstable shape.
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
from spsm.slots.cache import toy_graphs

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))  # the shared command-line tail
from _common import finish, parser  # noqa: E402


def star_type(graph, part: int) -> str:
    """ "diagonal" if a foot arm of this source table points between x and z, else "axis"."""
    c = graph.part_centres[part] - graph.part_centres[graph.part_labels.index("column")]
    return "diagonal" if min(abs(c[0]), abs(c[2])) > 0.25 * max(abs(c[0]), abs(c[2])) else "axis"


def source_star_type(sources, entry, bank) -> str:
    name, _ = bank.source(entry)
    g = sources[name]
    return star_type(g, g.part_labels.index("foot"))


def diagonal_aprons(graph) -> int:
    """Aprons whose two legs touch top slots that differ in the sign of both x and z (in the top's frame)."""
    labels = graph.part_labels
    partner = graph.partners  # -1 for a slot with no contact edge

    def part_of(v):
        return int(graph.slot_part[v])

    centres = graph.slot_centres_local()
    count = 0
    for a in (p for p, label in enumerate(labels) if label == "apron"):
        corners = []
        for v in graph.slots_of(a):
            if partner[v] < 0 or labels[part_of(partner[v])] != "leg":
                continue
            leg = part_of(partner[v])
            corners += [
                centres[partner[u]]
                for u in graph.slots_of(leg)
                if partner[u] >= 0 and labels[part_of(partner[u])] == "top"
            ]
        if len(corners) == 2 and all(np.sign(corners[0][k]) != np.sign(corners[1][k]) for k in (0, 2)):
            count += 1
    return count


def failure_class(shape, bank, sources) -> str:
    labels = shape.graph.part_labels
    if "column" in labels and "foot" in labels:
        kinds = {
            source_star_type(sources, e, bank)
            for e, label in zip(shape.part_bank, labels)
            if label in ("column", "foot")
        }
        return "mixed star" if len(kinds) > 1 else "pedestal, other"
    if "apron" in labels and diagonal_aprons(shape.graph):
        return "diagonal apron"
    return "other"


def main(argv=None) -> dict:
    ap = parser(__doc__, __file__)
    ap.add_argument("-n", type=int, default=32)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--consistent-edges", action="store_true", help="generate as Table 1's consistent-edges row")
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    model = load_pretrained("table")
    sources = {g.name: g for g in toy_graphs("table", "train")}
    shapes = model.run(args.n, args.seed, consistent_edges=args.consistent_edges).shapes
    results = stability_checks(as_eval_shapes(shapes))
    classes = [failure_class(s, model.bank, sources) for s in shapes]
    failures = [
        {"shape": k, "labels": sorted(set(s.graph.part_labels)), "reason": r.reason, "class": c}
        for k, (s, r, c) in enumerate(zip(shapes, results, classes))
        if not r.stable
    ]
    stood, fell = Counter(c for c, r in zip(classes, results) if r.stable), Counter(f["class"] for f in failures)
    out = {
        "consistent_edges": args.consistent_edges,
        "shapes": len(shapes),
        "stable": len(shapes) - len(failures),
        "classes": {c: {"stable": stood[c], "unstable": fell[c]} for c in sorted(set(classes))},
        "failures": failures,
    }
    return finish(out, args.out)


if __name__ == "__main__":
    main()
