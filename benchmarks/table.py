"""Table 1 (Sec. 7) on the toy data: every row for every category, as JSON and Markdown.

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/table.py                    # all categories, n = 32
    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/table.py --category chair -n 32 --seed 0
    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/table.py --category lamp --method random   # one row again
    .venv/bin/python benchmarks/table.py --markdown                  # rewrite table.md from table.json

Rows per category: ours, no-symmetry, no-duplicate, no-duplicate-anywhere, random, consistent-edges
(``spsm.evaluation.rows.evaluate_method``: generate ``-n`` shapes with the shipped checkpoint, assemble,
score Root, Stab, Fool, FD, Parts, Novel), held-out-real (``held_out_real_row``: ``-n`` train-split shapes
scored as if generated, Fool's sanity check) and ground-truth (``ground_truth_row``: the toy test split).
Every share carries its 95 % Wilson interval.  A method the generator does not support
yet (``retrieval="random"`` before it lands) is reported as ``{"missing": reason}``, not skipped silently.

Prints one JSON object (category -> method -> row) and merges it into ``benchmarks/results/table.json``
after every row (other categories and rows already there are kept, so one category per process is fine;
the read-merge-write is under a file lock), then rewrites ``benchmarks/results/table.md`` from the
merged file with the paper's Table 1 beside ours.
"""

from __future__ import annotations

import fcntl
import json
import os
import platform
import sys
import time
from pathlib import Path

import torch
from _common import finish, parser, results_dir, write_json

from spsm.data.atomic import atomic_path
from spsm.data.toy import CATEGORIES
from spsm.errors import SpsmError
from spsm.evaluation.paper import paper_markdown, side_by_side_markdown
from spsm.evaluation.rows import METHODS, evaluate_method, held_out_real_row
from spsm.evaluation.table import KEYS, ground_truth_row, markdown_table, rounded
from spsm.generate.model import PretrainedMissing, load_pretrained


def _commit() -> str:
    """HEAD of the checkout the run imported (``+dirty`` when spsm/ has uncommitted changes)."""
    import subprocess

    root = Path(__file__).resolve().parent.parent
    try:
        head = subprocess.run(
            ["git", "rev-parse", "--short", "HEAD"], cwd=root, capture_output=True, text=True, check=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "spsm"], cwd=root, capture_output=True, text=True, check=True
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"
    return head + ("+dirty" if dirty else "")


COMMIT = _commit()
ROWS = METHODS + ("held-out-real", "ground-truth")
NOT_IN_PAPER = ("no-duplicate-anywhere", "random", "consistent-edges", "held-out-real")  # ours: a stricter ablation,
# a baseline, an option, a sanity check


def method_row(category: str, method: str, n: int, seed: int, model, fool: bool) -> dict:
    """One row, or ``{"missing": reason}`` when the generator cannot run the method (yet)."""
    if method == "ground-truth":
        t0 = time.perf_counter()
        row = ground_truth_row(category, seed=seed)
        return {**rounded(row, 2), "method": method, "seconds": round(time.perf_counter() - t0, 1)}
    t0 = time.perf_counter()
    if method == "held-out-real":
        row = held_out_real_row(category, n, seed) if fool else {"method": method, "missing": "run without --no-fool"}
        return {**rounded(row, 2), "seconds_total": round(time.perf_counter() - t0, 1)}
    try:
        row = evaluate_method(category, method, n, seed, model=model, fool=fool)
    except TypeError as exc:  # GenerationModel.run(..., retrieval="random") not supported yet
        if method != "random" or "retrieval" not in str(exc):
            raise
        return {"method": method, "missing": f"the generator has no retrieval='random' option yet ({exc})"}
    except SpsmError as exc:  # e.g. no attempt accepted: a result, recorded, not a crash
        if "no attempt was accepted" not in str(exc):
            raise
        return {
            "method": method,
            "missing": str(exc),
            "accepted": 0,
            "seconds_total": round(time.perf_counter() - t0, 1),
        }
    return {**rounded(row, 2), "seconds_total": round(time.perf_counter() - t0, 1)}


def merge(results: dict, meta: dict, path: Path, replace_run: bool = False) -> dict:
    """Merge ``results`` into the JSON at ``path`` under an exclusive lock; return the merged table.

    ``meta`` describes the run: appended to the category's runs, or (``replace_run``) replacing the
    last one (the same run, one row further)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path.with_suffix(".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        merged = json.loads(path.read_text()) if path.exists() else {}
        table = merged.setdefault("table", {})
        for category, rows in results.items():
            table.setdefault(category, {}).update(rows)
            runs = merged.setdefault("runs", {}).setdefault(category, [])
            if replace_run and runs and runs[-1]["command"] == meta["command"]:
                runs[-1] = meta
            else:
                runs.append(meta)
        merged["table"] = {c: {m: table[c][m] for m in ROWS if m in table[c]} for c in CATEGORIES if c in table}
        write_json(merged, path)
        write_markdown(merged, path.with_suffix(".md"))
    return merged


def write_markdown(merged: dict, path: Path) -> None:
    table = merged["table"]
    rows, missing = {}, []
    for category, methods in table.items():
        for method, row in methods.items():
            if "missing" in row:
                missing.append(f"- {category} / {method}: not computed ({row['missing']}).")
            else:  # shapes scored: chair and storage may have fewer (slow generation)
                label = f"{method} (n={row.get('shapes')}" + (", not in the paper)" if method in NOT_IN_PAPER else ")")
                rows[(category, label)] = row
    for category, methods in table.items():
        missing += [
            f"- {category} / {m}: not run yet (run it with `--category {category} --method {m}`)."
            for m in ROWS
            if m not in methods
        ]

    def wall(r):
        return "time not recorded" if r.get("seconds") is None else f"{r['seconds']:.0f} s wall"

    runs = "\n".join(
        f"- {c}: `{r['command']}` (n = {r['n']}, seed = {r['seed']}, {wall(r)})"
        + (f"; {r['note']}" if r.get("note") else "")
        for c, rs in merged.get("runs", {}).items()
        for r in rs
    )
    text = f"""# Table 1 on the toy data

Written by `benchmarks/table.py` (the JSON beside this file has every figure, with generation
attempts, rejections and stability failure reasons).  Shares are percentages; FD is the Fréchet
distance of the shipped category PointNet's 64-d features against the toy test split; Novel is the
share of shapes whose structure (part labels + contacts) no training shape has.  Ground truth = the
toy test split (100 shapes; its FD is FD(val, test), the sampling floor; Fool is not defined for it).
`(n=…)` is the number of shapes a row scored: fewer than `-n` when generation ran out of attempts
(25 per requested shape); rows of a few shapes are anecdotes, and FD is biased up for small sets.
Protocols: `spsm/evaluation/` and notebook 08.

{markdown_table(rows)}

{chr(10).join(missing)}

Runs:
{runs}

## Beside the paper's Table 1

Toy data / paper (PartNet).  Only the pattern is comparable: the toy data has far fewer distinct
structures and much simpler parts than PartNet, and FD is read from a different PointNet.

{side_by_side_markdown(table)}

## The paper's Table 1

Copied from the paper (Sec. 7, Table 1, `\\label{{tab:quality}}` in `spsm-paper.tex`); the paper has no
random-retrieval row and no Novel column, and reports no Stab for lamps.

{paper_markdown()}
"""
    with atomic_path(path, suffix=".md") as tmp:
        Path(tmp).write_text(text)


def main(argv=None) -> None:
    p = parser(__doc__, __file__, out=False)
    p.add_argument("--category", default="all", help="chair, table, storage, lamp or all (default)")
    p.add_argument("-n", type=int, default=32, help="generated shapes per row (default 32)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--method", default="all", help=f"one of {', '.join(ROWS)}, or all (default)")
    p.add_argument("--no-fool", action="store_true", help="skip the real-vs-generated PointNets (fool = null)")
    p.add_argument(
        "--out",
        default=str(results_dir(__file__) / "table.json"),
        help="JSON to merge into (the .md is written beside it)",
    )
    p.add_argument("--markdown", action="store_true", help="only rewrite the .md from the JSON, run nothing")
    args = p.parse_args(argv)
    if args.markdown:
        path = Path(args.out)
        write_markdown(json.loads(path.read_text()), path.with_suffix(".md"))
        return
    torch.set_num_threads(1)
    categories = CATEGORIES if args.category == "all" else [args.category]
    methods = ROWS if args.method == "all" else args.method.split(",")
    unknown = [m for m in methods if m not in ROWS]
    if unknown:
        p.error(f"unknown method(s) {', '.join(unknown)}; choose from {', '.join(ROWS)} (comma-separated) or all")
    results = {}
    for category in categories:
        t0 = time.perf_counter()
        try:
            model = load_pretrained(category) if set(methods) - {"ground-truth", "held-out-real"} else None
        except PretrainedMissing as exc:
            results[category] = {m: {"method": m, "missing": str(exc)} for m in methods if m != "ground-truth"}
            model = None
        rows = results.setdefault(category, {})
        command = "benchmarks/table.py " + " ".join(argv if argv is not None else sys.argv[1:])
        for method in methods:
            if method not in rows:
                rows[method] = method_row(category, method, args.n, args.seed, model, not args.no_fool)
            print(
                f"{category} / {method}: "
                + json.dumps({k: rows[method].get(k) for k in (*KEYS, "missing") if k in rows[method]}),
                file=sys.stderr,
                flush=True,
            )
            # merged after every row, so an interrupted run keeps the rows it finished
            meta = {
                "command": command,
                "n": args.n,
                "seed": args.seed,
                "rows": list(rows),
                "seconds": round(time.perf_counter() - t0, 1),
                "threads": os.environ.get("OMP_NUM_THREADS"),
                "python": platform.python_version(),
                "torch": torch.__version__,
                "commit": COMMIT,
            }
            merge({category: {method: rows[method]}}, meta, Path(args.out), replace_run=method != methods[0])
    finish(results)


if __name__ == "__main__":
    main()
