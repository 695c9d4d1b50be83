"""Time-to-accuracy figure: the curves of ``benchmarks/train.py --curve --test-curve`` runs, one panel per module.

    python benchmarks/plot_train_curves.py benchmarks/results/train_curves.json --png docs/time_to_accuracy.png

Each input is a JSON printed by ``benchmarks/train.py --curve`` (one or more modules of one category); the
modules of all inputs are drawn side by side, with the class schedule's targets (horizontal lines) and the
CPU seconds its two processes give each module (vertical lines, ``--budget``). The merged curves are printed.
"""

from __future__ import annotations

import json

import matplotlib

matplotlib.use("Agg")
from _common import finish, parser  # noqa: E402

from spsm.viz.still import plot_time_to_accuracy  # noqa: E402

TARGETS = {"where": 90.0, "what": 97.0, "how": 88.0}
"""The class schedule's aims on toy chairs (Attach Acc, Avg Rank, Edge Acc on the 200 test steps)."""


def main() -> None:
    p = parser(__doc__, __file__)
    p.add_argument("inputs", nargs="+", help="JSON files of benchmarks/train.py --curve")
    p.add_argument("--category", default="chair")
    p.add_argument("--png", required=True, help="where to write the figure")
    p.add_argument(
        "--budget",
        nargs=3,
        type=float,
        metavar=("WHERE", "WHAT", "HOW"),
        default=None,
        help="CPU seconds of one core per module in a schedule, drawn as vertical lines",
    )
    args = p.parse_args()
    curves = {}
    for path in args.inputs:
        with open(path) as f:
            data = json.load(f)
        curves.update(data.get(args.category, {}))
    order = {n: curves[n] for n in ("where", "what", "how") if n in curves}
    budgets = dict(zip(("where", "what", "how"), args.budget)) if args.budget else None
    plot_time_to_accuracy(order, TARGETS, budgets, path=args.png)
    finish({args.category: order, "png": args.png}, args.out)


if __name__ == "__main__":
    main()
