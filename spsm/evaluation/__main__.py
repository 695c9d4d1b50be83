"""``python -m spsm.evaluation classifier [--write]`` and ``python -m spsm.evaluation ground-truth``.

- ``classifier``: retrain the category PointNet from its seed (a few minutes on one core); with
  ``--write`` it replaces ``checkpoints/pointnet-category.pt`` of the data folder (``spsm.data.locate``) or ``--out``.
- ``ground-truth``: the reference row of Table 1 (the toy test split) for one category or all.
Both print one JSON object last with ``--json``.
"""

from __future__ import annotations

import argparse
import json
import sys
import time


def main(argv=None) -> int:
    import torch

    from ..data.toy import CATEGORIES
    from ..errors import SpsmError

    p = argparse.ArgumentParser(prog="python -m spsm.evaluation")
    sub = p.add_subparsers(dest="command", required=True)
    c = sub.add_parser("classifier", help="retrain the shipped category PointNet")
    c.add_argument("--write", action="store_true", help="write the checkpoint (default: train and report only)")
    c.add_argument(
        "--out", default=None, help="checkpoint path (default: checkpoints/pointnet-category.pt of the data folder)"
    )
    c.add_argument("--epochs", type=int, default=None)
    c.add_argument("--seed", type=int, default=0)
    g = sub.add_parser("ground-truth", help="the ground-truth row of Table 1")
    g.add_argument("--category", default="all")
    g.add_argument("--seed", type=int, default=0)
    for sp in (c, g):
        sp.add_argument("--json", action="store_true")
        sp.add_argument("--quiet", action="store_true")
    args = p.parse_args(argv)
    torch.set_num_threads(1)  # bit-identical training, and fair to a shared machine
    start = time.perf_counter()
    try:
        if args.command == "classifier":
            from ..data.locate import data_path
            from .classifiers import CATEGORY_CHECKPOINT, PointNetConfig, train_category_classifier

            config = PointNetConfig(seed=args.seed, **({"epochs": args.epochs} if args.epochs else {}))
            model = train_category_classifier(config, progress=not args.quiet)
            info = {k: v for k, v in model.info.items() if k != "history"}
            if args.write:
                info["written"] = str(model.save(args.out or data_path(CATEGORY_CHECKPOINT)))
            result = info
        else:
            from .table import ground_truth_row, rounded

            cats = list(CATEGORIES) if args.category == "all" else [args.category]
            result = {cat: rounded(ground_truth_row(cat, seed=args.seed, progress=not args.quiet), 2) for cat in cats}
    except SpsmError as exc:
        print(f"spsm.evaluation {args.command}: error: {exc}", file=sys.stderr)
        return 2
    if args.json:
        print(json.dumps(result))
    else:
        for k, v in result.items():
            print(f"{k}: {v}")
        print(f"({time.perf_counter() - start:.1f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
