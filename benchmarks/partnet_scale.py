"""What training at PartNet scale needs: the paper's data sizes, memory, and time per epoch, measured on CPU.

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/partnet_scale.py            # every category, about 3 min
    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/partnet_scale.py --category chair --steps 20 --out
    .venv/bin/python benchmarks/partnet_scale.py --device cuda                 # the same on a GPU, when there is one

Sizes are the paper's: supp. A's table of shapes after filtering (train / val / test) and the mean parts per
shape of Table 1's ground-truth rows.  An epoch (the paper names none, so this one is not in the paper) is one
teacher-forcing step per part insertion of every training shape, parts - 1 per shape, in batches of 32
(supp. D).  Per category, on the toy training split, with the default ``TrainConfig`` (the paper's losses:
every prefix of V_target for the where module, negatives from 32 slot graphs for the what module):

- the seconds per training step of each module (``benchmarks/train.py``'s timing, 5 warm-up steps);
- the memory the training split's slot graphs take (the bytes of their arrays: features, edges, slot points)
  and the peak resident set of the process while it trains.

The projection scales the toy figures by PartNet's size: time per step by the ratio of mean parts per shape
(a step's cost grows about linearly with the slots of its graphs: an assumption, stated as one), epoch time
by the number of steps, and the graphs' memory by shapes x parts.  Prints one JSON object.
"""

from __future__ import annotations

import resource

import numpy as np
import torch
from _common import finish, parser
from train import seconds_per_step

from spsm.data.toy import CATEGORIES
from spsm.device import resolve_device
from spsm.errors import SpsmError
from spsm.evaluation.paper import PAPER_TABLE1
from spsm.nn.build import MODULES
from spsm.slots.cache import toy_graphs
from spsm.train.config import TrainConfig

PARTNET_SHAPES = {  # supp. A, "Dataset statistics before and after our filtering process": after
    "chair": {"train": 3315, "val": 438, "test": 886},
    "table": {"train": 4254, "val": 637, "test": 1257},
    "storage": {"train": 1123, "val": 152, "test": 290},
    "lamp": {"train": 1187, "val": 181, "test": 321},
}
PARTNET_PARTS = {c: rows["Ground Truth"]["parts"] for c, rows in PAPER_TABLE1.items()}  # Table 1, Parts
BATCH = TrainConfig().batch_size  # 32, supp. D


def graph_bytes(graph) -> int:
    """Bytes of a slot graph's arrays, those in lists (slot points, distances) included; strings and tuples are
    small beside them and left out."""
    total = 0
    for value in vars(graph).values():
        for item in value if isinstance(value, list) else [value]:
            total += item.nbytes if isinstance(item, np.ndarray) else 0
    return total


def peak_rss_mb() -> float:
    """The largest resident set this process has had, in MB (Linux reports kilobytes)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def category_row(category: str, steps: int, device: str) -> dict:
    train = toy_graphs(category, "train")
    graphs_mb = sum(graph_bytes(g) for g in train) / 2**20
    toy_parts = float(np.mean([g.num_parts for g in train]))
    per_step = {name: seconds_per_step(name, train, steps, TrainConfig(), device) for name in MODULES}
    pn_shapes, pn_parts = PARTNET_SHAPES[category]["train"], PARTNET_PARTS[category]
    epoch_steps = int(np.ceil(pn_shapes * (pn_parts - 1) / BATCH))
    grow = pn_parts / toy_parts
    pn_per_step = {name: s * grow for name, s in per_step.items()}
    return {
        "toy": {
            "train_shapes": len(train),
            "parts_per_shape": round(toy_parts, 2),
            "graphs_mb": round(graphs_mb, 1),
            "s_per_step": {k: round(v, 4) for k, v in per_step.items()},
            "steps_per_epoch": int(np.ceil(len(train) * (toy_parts - 1) / BATCH)),
        },
        "partnet": {
            "shapes": PARTNET_SHAPES[category],
            "parts_per_shape": pn_parts,
            "steps_per_epoch": epoch_steps,
            "projected_s_per_step": {k: round(v, 4) for k, v in pn_per_step.items()},
            "projected_epoch_s": {k: round(v * epoch_steps, 1) for k, v in pn_per_step.items()},
            "projected_epoch_s_all": round(sum(pn_per_step.values()) * epoch_steps, 1),
            "projected_graphs_mb": round(graphs_mb * pn_shapes * pn_parts / (len(train) * toy_parts), 1),
        },
    }


def main() -> None:
    p = parser(__doc__, __file__)
    p.add_argument("--category", default="all")
    p.add_argument("--steps", type=int, default=20, help="timed steps per module")
    p.add_argument("--device", default="cpu", help="cpu (default), cuda or auto")
    args = p.parse_args()
    try:
        device = str(resolve_device(args.device))
    except SpsmError as exc:
        p.error(str(exc))
    torch.set_num_threads(1)
    cats = CATEGORIES if args.category == "all" else [args.category]
    rows = {c: category_row(c, args.steps, device) for c in cats}
    out = {"threads": 1, "device": device, "batch_size": BATCH, "categories": rows}
    out["peak_rss_mb"] = round(peak_rss_mb(), 1)
    out["note"] = (
        "peak_rss_mb is the whole process (Python, torch, every category's toy graphs and a module training); "
        "at PartNet scale add projected_graphs_mb of the category trained"
    )
    finish(out, args.out)


if __name__ == "__main__":
    main()
