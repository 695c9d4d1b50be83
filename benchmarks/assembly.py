"""Assembly optimizer (Sec. 6) figures, printed as one JSON object.

    .venv/bin/python benchmarks/assembly.py --batch 0 --reference 1    # the README's figures, ~15 min
    .venv/bin/python benchmarks/assembly.py --limit 5 --reference 0    # a quick look

Ground-truth reassembly: every test shape is assembled from its own slot graph (world pose
forgotten); it is in place when every part centre is within 1 % of the bounding-box diagonal of
the truth after removing one global translation.  Seconds per shape (one shape per call,
restarts included, slot-graph extraction not included), wall clock and CPU time of this process
(the machine is shared, so wall time also counts waiting for a core), for three configurations:
the paper's schedule (the default), the early-stopping option, and the Gauss-Newton solver
(``spsm.FAST_ASSEMBLY``).

Reference: the per-contact loop (``reference.py``) against the vectorised optimizer on the
smallest shape of each category's first ten, both in float64 from the same start, no restarts,
running the same algorithm: the paper's schedule, the scale prior, the same rule for searching
nearest neighbours again (the default rule, and a search at every iteration) and the same choice of
returned pose (the lowest-loss one).  Reported per shape: the loss of the returned pose on both
sides, the iteration up to which the two loss curves agree to 1e-6, the last iterates' losses and
the spread of the last 50, and the same reference run from a start moved by 1e-12 (how much the
last iterate depends on rounding alone).  Speedups are CPU-time ratios (wall ratios beside them),
one shape per call and for the four shapes in one vectorised batch.
"""

from __future__ import annotations

import time

import numpy as np
import torch
from _common import finish, parser

import spsm
from spsm.assembly.objective import objective
from spsm.assembly.optimize import one_thread, optimize
from spsm.assembly.problem import pack
from spsm.assembly.reference import reference_optimize
from spsm.assembly.starts import start
from spsm.assembly.truth import worst_error
from spsm.slots import extract_split

AGREE = 0.05  # "equal final loss": within 5 %
SAME_CURVE = 1e-6  # two loss curves are "the same run" while they agree to this relative error


def timed(fn, *args, **kwargs):
    """(result, wall seconds, CPU seconds of this process)."""
    w, c = time.perf_counter(), time.process_time()
    out = fn(*args, **kwargs)
    return out, time.perf_counter() - w, time.process_time() - c


def reassembly(graphs, config):
    """Per shape: (name, worst centre error, wall s, CPU s, attempts)."""
    rows = []
    for g in graphs:
        a, wall, cpu = timed(spsm.assemble, g, seed=0, config=config)
        rows.append((g.name, worst_error(a), wall, cpu, a.attempts))
    return rows


def summarise(rows, worst=3):
    err = np.array([r[1] for r in rows])
    order = np.argsort(-err)[:worst]
    return {
        "shapes": len(rows),
        "in_place_pct": round(100 * float(np.mean(err <= 0.01)), 1),
        "median_error_pct": round(100 * float(np.median(err)), 4),
        "median_s": round(float(np.median([r[2] for r in rows])), 3),
        "median_cpu_s": round(float(np.median([r[3] for r in rows])), 3),
        "max_s": round(float(np.max([r[2] for r in rows])), 2),
        "restarted": int(sum(r[4] > 1 for r in rows)),
        "worst": [{"shape": rows[i][0], "error_pct": round(100 * float(err[i]), 3)} for i in order],
    }


def exact_loss(graph, t, s) -> float:
    """Sec. 6 objective at (t, s), exact nearest neighbours, float64."""
    return float(objective(pack([graph], torch.float64), torch.as_tensor(t), torch.as_tensor(s))[0])


def agree(a: float, b: float) -> bool:
    return abs(a - b) <= AGREE * max(a, b)


def g3(x: float) -> float:
    return float(f"{x:.4g}")


def reference_comparison(graphs, config, self_check: bool):
    """Reference loop against the vectorised optimizer, same algorithm and start (see the docstring)."""
    algorithms = {"search_rule": config, "exact_search": config.replace(rematch_every=1)}
    starts = [start(g, config.init, 0, 0, config) for g in graphs]
    out = {"shapes": [], "batch": {}}
    for g, t0 in zip(graphs, starts):
        row = {"shape": g.name, "points": int(sum(len(p) for p in g.slot_points)), "slots": int(g.num_slots)}
        for name, cfg in algorithms.items():
            (t_ref, s_ref, ref_curve), ref_wall, ref_cpu = timed(reference_optimize, g, t0, cfg)
            (run,), wall, cpu = timed(optimize, [g], [t0], cfg, dtype=torch.float64)
            ref_loss = exact_loss(g, t_ref, s_ref)
            rel = np.abs(run.curve - ref_curve) / np.maximum(np.abs(ref_curve), 1e-300)
            apart = np.flatnonzero(rel > SAME_CURVE)
            r = {
                "reference_s": round(ref_wall, 2),
                "reference_cpu_s": round(ref_cpu, 2),
                "vectorised_s": round(wall, 3),
                "vectorised_cpu_s": round(cpu, 3),
                "speedup_cpu": round(ref_cpu / cpu, 1),
                "speedup_wall": round(ref_wall / wall, 1),
                "reference_loss": g3(ref_loss),
                "vectorised_loss": g3(run.objective),
                "loss_within_5pct": agree(ref_loss, run.objective),
                "curves_agree_until": int(apart[0]) if len(apart) else len(ref_curve),
                "last_iterate_loss": {"reference": g3(ref_curve[-1]), "vectorised": g3(run.curve[-1])},
                "last_50_range": {
                    "reference": [g3(ref_curve[-50:].min()), g3(ref_curve[-50:].max())],
                    "vectorised": [g3(run.curve[-50:].min()), g3(run.curve[-50:].max())],
                },
            }
            if self_check and name == "search_rule":
                t_b, s_b, curve_b = reference_optimize(g, t0 + 1e-12, cfg)
                rel_b = np.abs(curve_b - ref_curve) / np.maximum(np.abs(ref_curve), 1e-300)
                apart_b = np.flatnonzero(rel_b > SAME_CURVE)
                r["reference_from_start_plus_1e-12"] = {
                    "loss": g3(exact_loss(g, t_b, s_b)),
                    "last_iterate_loss": g3(curve_b[-1]),
                    "curves_agree_until": int(apart_b[0]) if len(apart_b) else len(ref_curve),
                }
            row[name] = r
        out["shapes"].append(row)
    for name, cfg in algorithms.items():
        runs, wall, cpu = timed(optimize, graphs, starts, cfg, dtype=torch.float64)
        rows = [row[name] for row in out["shapes"]]
        ref_cpu = sum(r["reference_cpu_s"] for r in rows)
        ref_wall = sum(r["reference_s"] for r in rows)
        out["batch"][name] = {
            "shapes": len(graphs),
            "vectorised_s": round(wall, 3),
            "vectorised_cpu_s": round(cpu, 3),
            "reference_cpu_s": round(ref_cpu, 2),
            "speedup_cpu": round(ref_cpu / cpu, 1),
            "speedup_wall": round(ref_wall / wall, 1),
            "losses": [g3(run.objective) for run in runs],
            "loss_within_5pct": [agree(r["reference_loss"], run.objective) for r, run in zip(rows, runs)],
        }
    for name in algorithms:
        rows = [row[name] for row in out["shapes"]]
        out[name] = {
            "median_speedup_cpu": round(float(np.median([r["speedup_cpu"] for r in rows])), 1),
            "median_speedup_wall": round(float(np.median([r["speedup_wall"] for r in rows])), 1),
            "loss_within_5pct": f"{sum(r['loss_within_5pct'] for r in rows)}/{len(rows)}",
        }
    return out


def main() -> None:
    ap = parser(__doc__, __file__)
    ap.add_argument("--limit", type=int, default=100, help="test shapes per category (100 = all)")
    ap.add_argument("--reference", type=int, default=1, help="shapes per category for the reference loop")
    ap.add_argument("--self-check", type=int, default=1, help="1: also rerun the reference from a start moved by 1e-12")
    ap.add_argument("--batch", type=int, default=20, help="shapes per category in the batched timing")
    args = ap.parse_args()
    config = spsm.AssemblyConfig()
    setups = {
        "paper_schedule": config,
        "early_stop": config.replace(early_stop_tol=0.01),
        "gauss_newton": spsm.FAST_ASSEMBLY,
    }
    torch.set_num_threads(1)
    default = config.to_dict()
    report = {
        "torch_threads": 1,
        "config": default,
        "options": {k: {f: v for f, v in c.to_dict().items() if v != default[f]} for k, c in setups.items()},
        **{k: {} for k in setups},
        "batched": {},
    }
    rows = {k: [] for k in setups}
    reference_graphs = []
    for category in spsm.CATEGORIES:
        graphs, _, rejected = extract_split(category, "test", limit=args.limit, progress=False)
        for key, cfg in setups.items():
            r = reassembly(graphs, cfg)
            rows[key] += r
            report[key][category] = summarise(r)
        report["paper_schedule"][category]["rejected_by_extraction"] = rejected
        if args.batch:
            subset = graphs[: args.batch]
            _, wall, cpu = timed(spsm.assemble_many, subset, seed=0, config=config)
            report["batched"][category] = {
                "shapes": len(subset),
                "s_per_shape": round(wall / len(subset), 3),
                "cpu_s_per_shape": round(cpu / len(subset), 3),
            }
        reference_graphs += sorted(graphs[:10], key=lambda g: sum(len(p) for p in g.slot_points))[: args.reference]
    report["median_s_per_shape"] = {k: round(float(np.median([r[2] for r in v])), 3) for k, v in rows.items()}
    if reference_graphs:
        with one_thread():
            report["reference"] = reference_comparison(
                reference_graphs, config.replace(restarts=0), bool(args.self_check)
            )
    finish(report, args.out)


if __name__ == "__main__":
    main()
