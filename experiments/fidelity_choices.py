"""Which reading of the paper's generation-time choices makes shapes that stand?  Table 1 with each one.

    OMP_NUM_THREADS=1 .venv/bin/python experiments/fidelity_choices.py --category chair --seeds 1 2 --out
    OMP_NUM_THREADS=1 .venv/bin/python experiments/fidelity_choices.py --modules --out   # how decoys, Edge Acc

Variants of the shipped checkpoints' generation (MAP, the paper's assembly, ``-n`` shapes per row, Fool not
trained), each a ``GenerationModel.run`` option over the how module's input with V_target alone highlighted
(``how_decoys=0``), so that every row is one reading apart from "ours":

    ours                   the defaults, with no how decoy
    no-duplicate           Fig. 8d: no two parts of one source shape attached to each other
    no-duplicate-anywhere  no two parts of one source shape anywhere in the shape (stricter, not in the paper)
    wide-window-symmetric  rule 3's margin of 100 for symmetric candidates only (the official code's reading)
    how-decoys-1           the how module sees one random unattached slot highlighted beside V_target
                           (generation's default, ``spsm.nn.how_decoys.TEST_DECOYS``)
    consistent-edges       not in the paper: a multi-slot join takes the admissible edges that lay out best
    consistent-edges-how-decoys-1   both: ``spsm generate --consistent-edges`` with generation's defaults
    sibling-copies-how-decoys-1     not in the paper: ``spsm generate --sibling-copies``, generation's defaults
                           besides (a symmetry group goes on with copies of its first member's source group,
                           even beyond rule 3's margin)
    consistent-edges-sibling-copies-how-decoys-1   ``spsm generate --consistent-edges --sibling-copies``

Each row keeps Root, Stab (and why shapes fail), FD, Novel, Parts, the attempts and their rejection reasons
(``all-candidates-rejected`` is rule 3 ending an attempt).  ``--modules`` instead scores the how module on the
test steps of two protocol seeds with 0, 1 and 2 test-time decoys; ``--mixed-corners`` counts, with 0 and 1 decoy,
the accepted MAP graphs of 96 attempts per seed that have a *mixed-corner join* (a multi-slot join whose edges
``--consistent-edges`` would choose otherwise, the same attempts run both ways; graphs only, no assembly).  Rows
are merged into the output file as they finish, so several processes (one per category) can share it, and a row
already in the file is not run again.
"""

from __future__ import annotations

import fcntl
import json
import sys
import time
from pathlib import Path

import torch

from spsm.evaluation.table import evaluate_shapes
from spsm.generate.loop import GenerationOptions
from spsm.generate.model import load_pretrained

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))  # the shared command-line tail
from _common import parser  # noqa: E402

PAPER_HOW_INPUT = {"how_decoys": 0}
VARIANTS = {
    name: PAPER_HOW_INPUT | options
    for name, options in {
        "ours": {},
        "no-duplicate": {"duplicates": False},
        "no-duplicate-anywhere": {"duplicates": False, "duplicate_scope": "anywhere"},
        "wide-window-symmetric": {"wide_window": "symmetric"},
        "how-decoys-1": {"how_decoys": 1},
        "consistent-edges": {"consistent_edges": True},
        "consistent-edges-how-decoys-1": {"consistent_edges": True, "how_decoys": 1},
        "sibling-copies-how-decoys-1": {"sibling_copies": True, "how_decoys": 1},
        "consistent-edges-sibling-copies-how-decoys-1": {
            "consistent_edges": True,
            "sibling_copies": True,
            "how_decoys": 1,
        },
    }.items()
}
RESULTS = Path(__file__).resolve().parent / "results" / "fidelity_choices.json"


def merge(path: Path, key: str, row: dict) -> None:
    """Add one row to the JSON file under a lock (other processes may be writing other rows)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path.with_suffix(".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        data = json.loads(path.read_text()) if path.exists() else {}
        data[key] = row
        tmp = path.with_suffix(".tmp")
        tmp.write_text(json.dumps(dict(sorted(data.items())), indent=1))
        tmp.replace(path)


def table_row(category: str, variant: str, n: int, seed: int) -> dict:
    model = load_pretrained(category)
    t0 = time.perf_counter()
    report = model.run(n, seed, **VARIANTS[variant])
    generate_s = time.perf_counter() - t0
    row = evaluate_shapes(category, report.shapes, seed=seed)
    keep = ("root", "stab", "fd", "novel", "parts", "stab_failures", "intervals", "shapes")
    return {
        **{k: row[k] for k in keep},
        "category": category,
        "variant": variant,
        "n": n,
        "seed": seed,
        "attempts": report.attempts,
        "accepted": report.accepted,
        "rejected": report.rejected,
        "generate_s": round(generate_s, 1),
    }


def module_rows(categories, seeds) -> list:
    from spsm.train.workflow import evaluate_checkpoint

    out = []
    for category in categories:
        for seed in seeds:
            for k in (0, 1, 2):
                m = evaluate_checkpoint(category, seed=seed, how_decoys=k)
                out.append(
                    {"category": category, "seed": seed, "how_decoys": k}
                    | {x: m[x] for x in ("edge_acc", "edge_acc_lookalike", "edge_ceiling")}
                )
    return out


def mixed_corner_rows(categories, seeds, attempts: int = 96) -> list:
    out = []
    for category in categories:
        model = load_pretrained(category)
        for seed in seeds:
            for k in (0, 1):
                runs = [
                    list(model.attempts(range(attempts), seed, GenerationOptions(how_decoys=k, consistent_edges=c)))
                    for c in (False, True)
                ]
                pairs = [(a, b) for a, b in zip(*runs) if a.accepted]
                mixed = sum(
                    a.graph.name == b.graph.name and a.graph.contact_edges.tolist() != b.graph.contact_edges.tolist()
                    for a, b in pairs
                )
                out.append(
                    {"category": category, "seed": seed, "how_decoys": k, "accepted": len(pairs), "mixed_corner": mixed}
                )
    return out


def main(argv=None) -> None:
    ap = parser(__doc__, __file__)
    ap.add_argument("--category", default="chair,table,storage", help="comma-separated (lamp too with --modules)")
    ap.add_argument("--variant", default=",".join(VARIANTS))
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2])
    ap.add_argument("-n", type=int, default=64)
    ap.add_argument("--modules", action="store_true", help="the how module's Edge Acc with 0, 1, 2 decoys")
    ap.add_argument(
        "--mixed-corners", action="store_true", help="accepted graphs with a mixed-corner join, 0 and 1 decoy"
    )
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    path = Path(args.out or RESULTS)  # rows are merged into it in any case
    categories = args.category.split(",")
    if args.mixed_corners:
        rows = mixed_corner_rows(categories, args.seeds)
        merge(path, "mixed_corners", rows)
        print(json.dumps(rows, indent=1))
        return
    if args.modules:
        rows = module_rows(categories, args.seeds)
        merge(path, "modules", rows)
        print(json.dumps(rows, indent=1))
        return
    for category in categories:
        for seed in args.seeds:
            for variant in args.variant.split(","):
                key = f"{category}/{variant}/n{args.n}/seed{seed}"
                if path.exists() and key in json.loads(path.read_text()):
                    continue  # measured already (the rows are deterministic)
                row = table_row(category, variant, args.n, seed)
                merge(path, key, row)
                print(key, {k: row[k] for k in ("root", "stab", "stab_failures", "accepted", "attempts")}, flush=True)


if __name__ == "__main__":
    main()
