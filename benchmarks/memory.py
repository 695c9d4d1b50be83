"""Memory of a long run: generate and assemble many shapes in one process.

    .venv/bin/python benchmarks/memory.py                      # 500 shapes of chair, ~10 min on one core
    .venv/bin/python benchmarks/memory.py --shapes 100 --category table

Shapes are generated in batches (each batch a fresh ``run`` with its own seed, assembled, then
dropped, as a user's loop would).  The resident set size (RSS, from /proc) is read after every
batch; growth is measured from the end of the warm-up batches to the end.  Prints one JSON object.
"""

from __future__ import annotations

import gc
import time

import torch
from _common import finish, parser

import spsm


def rss_mb() -> float:
    """Resident set size of this process in MB (Linux /proc)."""
    with open("/proc/self/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    raise RuntimeError("no VmRSS in /proc/self/status")


def main() -> None:
    p = parser(__doc__, __file__)
    p.add_argument("--category", default="chair")
    p.add_argument("--shapes", type=int, default=500)
    p.add_argument("--batch", type=int, default=25)
    p.add_argument("--warmup", type=int, default=2, help="batches before the baseline is read")
    args = p.parse_args()
    torch.set_num_threads(1)
    model = spsm.load_pretrained(args.category)
    samples, done, t0 = [], 0, time.perf_counter()
    batch = 0
    while done < args.shapes:
        report = model.run(min(args.batch, args.shapes - done), seed=batch)
        done += len(report.shapes)
        meshes = [s.assembled.mesh for s in report.shapes]  # touch the outputs as a user would
        del report, meshes
        gc.collect()
        batch += 1
        samples.append({"shapes": done, "rss_mb": round(rss_mb(), 1)})
    base = samples[min(args.warmup, len(samples)) - 1]["rss_mb"]
    end = samples[-1]["rss_mb"]
    finish(
        {
            "category": args.category,
            "shapes": done,
            "batches": batch,
            "rss_after_warmup_mb": base,
            "rss_end_mb": end,
            "growth_after_warmup_pct": round(100 * (end - base) / base, 2),
            "seconds": round(time.perf_counter() - t0, 1),
            "samples": samples,
        },
        args.out,
    )


if __name__ == "__main__":
    main()
