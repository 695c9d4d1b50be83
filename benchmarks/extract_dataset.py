"""Seconds to load and extract the whole toy dataset (every category and split), as JSON.

python benchmarks/extract_dataset.py [--points 3000] [--limit N]
"""

from __future__ import annotations

import platform
import time

from _common import finish, parser

import spsm
from spsm.config import ExtractionConfig
from spsm.data.toy import SPLITS
from spsm.metrics.extraction import score_extraction


def main() -> None:
    ap = parser(__doc__, __file__)
    ap.add_argument("--points", type=int, default=ExtractionConfig().points_per_part)
    ap.add_argument("--limit", type=int, default=None, help="shapes per split (default: all)")
    args = ap.parse_args()
    config = ExtractionConfig(points_per_part=args.points)
    result = {"points_per_part": args.points, "machine": platform.processor() or platform.machine(), "categories": {}}
    total_shapes, total_seconds = 0, 0.0
    for category in spsm.CATEGORIES:
        t = time.perf_counter()
        shapes = [s for split in SPLITS for s in spsm.load_toy(category, split)[: args.limit]]
        load = time.perf_counter() - t
        score = score_extraction(shapes, config, progress=False)
        summary = score.summary()
        result["categories"][category] = {
            "shapes": summary["shapes"],
            "load_seconds": round(load, 2),
            "extract_seconds": summary["seconds"],
            "seconds_per_shape": round(summary["seconds"] / max(summary["shapes"], 1), 4),
            **{
                k: summary[k]
                for k in (
                    "symmetry_precision",
                    "symmetry_recall",
                    "adjacency_precision",
                    "adjacency_recall",
                    "rejected",
                )
            },
        }
        total_shapes += summary["shapes"]
        total_seconds += summary["seconds"]
    result["shapes"] = total_shapes
    result["extract_seconds"] = round(total_seconds, 1)
    finish(result, args.out)


if __name__ == "__main__":
    main()
