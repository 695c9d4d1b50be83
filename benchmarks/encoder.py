"""Encoder throughput: slot graphs per second, batched vs one at a time.

    .venv/bin/python benchmarks/encoder.py                  # chair test graphs, T = 10, 1 thread
    .venv/bin/python benchmarks/encoder.py --category storage --graphs 128

The encoder is the Sec. 4.3 one at the paper's sizes (T = 10, node 64, graph 128), untrained (speed
does not depend on the weights), forward only under ``torch.no_grad``.  Prints one JSON object.
"""

from __future__ import annotations

import time

import numpy as np
import torch
from _common import finish, parser

from spsm.nn.batch import batch_graphs
from spsm.nn.encoder import SlotGraphEncoder
from spsm.slots.cache import toy_graphs


def per_second(fn, count: int, repeats: int = 3) -> float:
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return count / best


def main() -> None:
    p = parser(__doc__, __file__)
    p.add_argument("--category", default="chair")
    p.add_argument("--graphs", type=int, default=64)
    p.add_argument("--rounds", type=int, default=10)
    p.add_argument("--batch", type=int, default=32)
    args = p.parse_args()
    torch.set_num_threads(1)
    torch.manual_seed(0)
    graphs = toy_graphs(args.category, "test")[: args.graphs]
    enc = SlotGraphEncoder(args.rounds).eval()

    def batched():
        for k in range(0, len(graphs), args.batch):
            enc(batch_graphs(graphs[k : k + args.batch]))

    def one_at_a_time():
        for g in graphs:
            enc(batch_graphs([g]))

    with torch.no_grad():
        fast, slow = per_second(batched, len(graphs)), per_second(one_at_a_time, len(graphs))
    finish(
        {
            "category": args.category,
            "graphs": len(graphs),
            "rounds": args.rounds,
            "slots_mean": round(float(np.mean([g.num_slots for g in graphs])), 1),
            "batch": args.batch,
            "graphs_per_s_batched": round(fast, 1),
            "graphs_per_s_one_at_a_time": round(slow, 1),
            "speedup": round(fast / slow, 1),
        },
        args.out,
    )


if __name__ == "__main__":
    main()
