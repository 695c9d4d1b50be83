"""Wall time of every notebook of the course, run top to bottom in a fresh kernel (what a student waits for).

    python benchmarks/notebooks.py [notebooks/00_tour.ipynb ...] [--out benchmarks/results/notebooks.json]

Each notebook runs in its own kernel with one torch thread (as under nbval and notebooks/execute.py); the
kernel's start is not counted, each cell's time is.  Nothing is written into the notebooks.  Prints one JSON
object: per notebook its seconds, its slowest cell (index and seconds) and whether it fits the course's budget of
60 s (180 s for notebook 09); run it on a quiet machine, the figures double beside another CPU job.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

import nbformat
from nbclient import NotebookClient

ROOT = Path(__file__).resolve().parents[1]
BUDGET_S = 60
BUDGETS_S = {"09_build_it_yourself": 180}  # notebook 09 trains three modules: three minutes


def time_notebook(path: Path, budget_s: float = BUDGET_S) -> dict:
    nb = nbformat.read(path, as_version=4)
    client = NotebookClient(nb, timeout=900, kernel_name="python3", resources={"metadata": {"path": str(path.parent)}})
    cells = []
    with client.setup_kernel():
        for index, cell in enumerate(nb.cells):
            if cell.cell_type != "code":
                continue
            start = time.perf_counter()
            client.execute_cell(cell, index)
            cells.append((index, time.perf_counter() - start))
    total = sum(s for _, s in cells)
    slowest = max(cells, key=lambda c: c[1])
    return {
        "seconds": round(total, 1),
        "slowest_cell": {"index": slowest[0], "seconds": round(slowest[1], 1)},
        "budget_s": budget_s,
        "within_budget": total <= budget_s,
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("notebooks", nargs="*", type=Path, help="default: every notebooks/NN_*.ipynb")
    p.add_argument("--out", type=Path, default=None, help="also write the JSON here")
    args = p.parse_args()
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    paths = args.notebooks or sorted((ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))
    result = {"budget_s": BUDGET_S, "cpus": os.cpu_count(), "notebooks": {}}
    for path in paths:
        result["notebooks"][path.stem] = time_notebook(path, BUDGETS_S.get(path.stem, BUDGET_S))
        print(f"{path.stem}: {result['notebooks'][path.stem]['seconds']} s", flush=True)
    result["total_s"] = round(sum(n["seconds"] for n in result["notebooks"].values()), 1)
    text = json.dumps(result, indent=1)
    if args.out:
        tmp = args.out.with_suffix(".tmp")
        tmp.write_text(text + "\n")
        os.replace(tmp, args.out)
    print(text)


if __name__ == "__main__":
    main()
