"""Does Fool's sanity row come near 50 when the realism PointNet trains for a fixed number of steps?

    .venv/bin/python experiments/fool_sanity.py --out    # chair, table, lamp; (n, seed) = (32, 0), (64, 1); ~5 min

Fool (Sec. 7) trains a real-vs-generated PointNet per row; the protocol this script questioned trained one for
10 epochs, which on 2n clouds is 20 optimisation steps at n = 32 and 40 at n = 64 (Table 1 now averages three
classifiers of 200 steps each, ``spsm.evaluation.rows``; this script keeps one classifier, as in its question).
The held-out-real row (``held_out_real_row``: train-split shapes scored as if generated) should give about 50,
whatever the protocol's details.  This runs it with 10 epochs and with as many epochs as make ``--steps``
optimisation steps.
"""

from __future__ import annotations

import sys
from pathlib import Path

import torch

import spsm.evaluation.rows as rows
from spsm.evaluation.classifiers import PointNetConfig

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))  # the shared command-line tail
from _common import finish, parser  # noqa: E402


def main(argv=None) -> dict:
    ap = parser(__doc__, __file__)
    ap.add_argument("--steps", type=int, default=200, help="optimisation steps of the fixed-step protocol")
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    earlier = PointNetConfig(epochs=10)  # the protocol in question: one classifier, 10 epochs
    out = {"steps": args.steps, "rows": []}
    for n, seed in ((32, 0), (64, 1)):
        per_epoch = -(-2 * n // earlier.batch)  # batches of 2n clouds
        for epochs in (earlier.epochs, max(1, round(args.steps / per_epoch))):
            config = PointNetConfig(epochs=epochs)
            for category in ("chair", "table", "lamp"):
                r = rows.held_out_real_row(category, n, seed, config=config, classifiers=1)
                out["rows"].append(
                    {
                        "category": category,
                        "n": n,
                        "seed": seed,
                        "epochs": epochs,
                        "steps": epochs * per_epoch,
                        "fool": r["fool"],
                        "interval": [round(v, 1) for v in r["intervals"]["fool"]],
                    }
                )
    return finish(out, args.out)


if __name__ == "__main__":
    main()
