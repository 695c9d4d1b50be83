"""Assembly optimizer (Sec. 6) figures, printed as one JSON object.

    .venv/bin/python benchmarks/assembly.py                 # full test split, a few minutes
    .venv/bin/python benchmarks/assembly.py --limit 5 --reference 0   # a quick look

Ground-truth reassembly: every test shape is assembled from its own slot graph (world pose
forgotten); it is in place when every part centre is within 1 % of the bounding-box diagonal of
the truth after removing one global translation.  Speed: seconds per shape (one shape per call,
restarts included, slot-graph extraction not included) with the paper's schedule, with the
early-stopping option, and per shape in one batch.  Reference: the per-contact loop on the
smallest shape of each category's first ten (smallest, so the loop finishes in minutes; small
shapes are where the vectorised optimizer gains least), from the same start, no restarts.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
import torch

import spsm
from spsm.assembly.optimize import one_thread, optimize
from spsm.assembly.reference import reference_optimize
from spsm.assembly.starts import start
from spsm.assembly.truth import worst_error
from spsm.slots import extract_split


def timed(fn, *args, **kwargs):
    t0 = time.perf_counter()
    out = fn(*args, **kwargs)
    return out, time.perf_counter() - t0


def reassembly(graphs, config):
    """Per shape: (name, worst centre error, seconds)."""
    rows = []
    for g in graphs:
        a, sec = timed(spsm.assemble, g, seed=0, config=config)
        rows.append((g.name, worst_error(a), sec))
    return rows


def summarise(rows, worst=3):
    err = np.array([r[1] for r in rows])
    order = np.argsort(-err)[:worst]
    return {"shapes": len(rows), "in_place_pct": round(100 * float(np.mean(err <= 0.01)), 1),
            "median_error_pct": round(100 * float(np.median(err)), 4),
            "median_s": round(float(np.median([r[2] for r in rows])), 3),
            "worst": [{"shape": rows[i][0], "error_pct": round(100 * float(err[i]), 3)} for i in order]}


def time_to(curve, target, seconds):
    """Seconds a run took to first reach ``target`` (iterations skipped by early stopping hold NaN)."""
    curve = np.asarray(curve, float)
    reached = np.flatnonzero(curve <= target)
    k = (reached[0] + 1) if len(reached) else len(curve)
    return seconds * k / len(curve)


def reference_comparison(graphs, config):
    """Reference loop against the vectorised optimizer from the same start (no restarts)."""
    exact = config.replace(rematch_every=1)
    out = []
    for g in graphs:
        t0 = start(g, config.init, 0, 0, config)
        (t_ref, s_ref, ref_curve), ref_s = timed(reference_optimize, g, t0, config)
        ref_loss = float(spsm.assembly.objective.objective(
            spsm.assembly.problem.pack([g], torch.float64), torch.as_tensor(t_ref), torch.as_tensor(s_ref))[0])
        row = {"shape": g.name, "points": int(sum(len(p) for p in g.slot_points)),
               "reference_s": round(ref_s, 2), "reference_loss": float(f"{ref_loss:.4g}")}
        for name, cfg in (("default", config), ("exact_rematch", exact)):
            (run,), sec = timed(optimize, [g], [t0], cfg, dtype=torch.float32)
            row[f"{name}_s"] = round(sec, 3)
            row[f"{name}_loss"] = float(f"{run.objective:.4g}")
            row[f"{name}_speedup"] = round(ref_s / sec, 1)
            row[f"{name}_loss_within_5pct"] = bool(run.objective <= 1.05 * ref_loss + 1e-9)
            # Speedup at equal loss: the time each needs to first reach one common level, 5% above
            # the worse of the two final losses (both curves: objective + prior, per iteration; the
            # time of k iterations taken as k / total of the run's time).
            target = 1.05 * max(ref_curve[-1], run.curve[~np.isnan(run.curve)][-1])
            row[f"{name}_speedup_at_equal_loss"] = round(
                time_to(ref_curve, target, ref_s) / max(time_to(run.curve, target, sec), 1e-9), 1)
        out.append(row)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--limit", type=int, default=100, help="test shapes per category (100 = all)")
    ap.add_argument("--reference", type=int, default=1, help="shapes per category for the reference loop")
    ap.add_argument("--batch", type=int, default=20, help="shapes per category in the batched timing")
    ap.add_argument("--json", action="store_true", help="accepted for symmetry with the CLI; output is JSON")
    args = ap.parse_args()
    config = spsm.AssemblyConfig()
    early = config.replace(early_stop_tol=0.01)
    torch.set_num_threads(1)
    report = {"torch_threads": 1, "config": config.to_dict(), "early_stop_tol": early.early_stop_tol,
              "paper_schedule": {}, "early_stop": {}, "batched": {}, "reference": []}
    all_paper, all_early = [], []
    for category in spsm.CATEGORIES:
        graphs, _, rejected = extract_split(category, "test", limit=args.limit, progress=False)
        paper = reassembly(graphs, config)
        fast = reassembly(graphs, early)
        all_paper += paper
        all_early += fast
        report["paper_schedule"][category] = {**summarise(paper), "rejected_by_extraction": rejected}
        report["early_stop"][category] = summarise(fast)
        if args.batch:
            subset = graphs[:args.batch]
            _, sec = timed(spsm.assemble_many, subset, seed=0, config=config)
            report["batched"][category] = {"shapes": len(subset), "s_per_shape": round(sec / len(subset), 3)}
        if args.reference:
            small = sorted(graphs[:10], key=lambda g: sum(len(p) for p in g.slot_points))[:args.reference]
            with one_thread():
                report["reference"] += reference_comparison(small, config.replace(restarts=0))
    report["median_s_per_shape"] = {"paper_schedule": round(float(np.median([r[2] for r in all_paper])), 3),
                                    "early_stop": round(float(np.median([r[2] for r in all_early])), 3)}
    if report["reference"]:
        report["median_speedup"] = {k: round(float(np.median([r[f"{k}_speedup"] for r in report["reference"]])), 1)
                                    for k in ("default", "exact_rematch")}
        report["median_speedup_at_equal_loss"] = {
            k: round(float(np.median([r[f"{k}_speedup_at_equal_loss"] for r in report["reference"]])), 1)
            for k in ("default", "exact_rematch")}
    print(json.dumps(report, indent=1))


if __name__ == "__main__":
    main()
