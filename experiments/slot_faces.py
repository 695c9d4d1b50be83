"""How often does a slot spill onto the far face of a thin part, with the paper's slot cut and the official code's?

    OMP_NUM_THREADS=1 .venv/bin/python experiments/slot_faces.py --out     # chair, table, storage test splits, ~3 min

Supp. A cuts a pair's slots with "the same threshold tau" that made the two parts adjacent; beside symmetry
groups that threshold grows to 0.1 r and 0.3 r, more than a panel's or a trestle's thickness, so a slot on a
thin part can take in points of its far face as well (``ExtractionConfig.slot_cut="tau"``).  The official code
cuts at 1.5 x its first-pass threshold, or at 1.5 x 1.01 x the pair's smallest distance for a second-pass pair
(``slot_cut="official"``).  For every slot of a thin part (smallest box side below a quarter of the next one)
whose partner slot lies off that part's face (the partner's points are more than half the thickness from the
part's mid-plane on average), the slot is *two-faced* when at least 5 % of its points lie more than 0.4 x
thickness from the mid-plane on the far side.  Also counted: slots of 5 points or fewer (too few for assembly),
and, with ``--reassemble N``, how many of the first N test shapes the Sec. 6 optimizer (the paper's schedule)
puts back in place from their own slot graphs (every part centre within 1 % of the box diagonal).
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

import spsm
from spsm.assembly.truth import worst_error
from spsm.config import SLOT_CUTS, ExtractionConfig
from spsm.slots.extract import extract_slot_graph

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))  # the shared command-line tail
from _common import finish, parser  # noqa: E402

THIN = 0.25  # a part is thin when its smallest box side is below this share of the next one
FAR = 0.4  # a point is on the far face beyond this share of the thickness from the mid-plane
SPILL = 0.05  # a slot is two-faced when at least this share of its points are on the far face
FEW = 5  # a slot of this many points or fewer gives assembly almost nothing to hold


def slot_faces(graph) -> dict:
    counts = {"slots": graph.num_slots, "face_slots": 0, "two_faced": 0, "few_points": 0, "points": 0}
    partner = np.full(graph.num_slots, -1)
    for a, b in graph.contact_edges:
        partner[a], partner[b] = b, a
    for s in range(graph.num_slots):
        pts = graph.slot_points[s]
        counts["points"] += len(pts)
        counts["few_points"] += len(pts) <= FEW
        part = graph.slot_part[s]
        ext = np.sort(graph.part_extents[part])
        axis = int(np.argmin(graph.part_extents[part]))
        t = ext[0]
        if not (t < THIN * ext[1]) or partner[s] < 0 or not len(pts):
            continue
        q = graph.slot_part[partner[s]]
        other = graph.slot_points[partner[s]]
        if not len(other):
            continue
        # the partner's points in this part's frame, along the thin axis
        side = float((other[:, axis] + graph.part_centres[q][axis] - graph.part_centres[part][axis]).mean())
        if abs(side) <= 0.5 * t:
            continue  # an edge contact: both faces near the edge belong to it
        counts["face_slots"] += 1
        far = -np.sign(side) * pts[:, axis] > FAR * t
        counts["two_faced"] += far.mean() >= SPILL
    return counts


def main(argv=None) -> dict:
    ap = parser(__doc__, __file__)
    ap.add_argument("--category", default="chair,table,storage")
    ap.add_argument("--split", default="test")
    ap.add_argument("--reassemble", type=int, default=40, help="shapes reassembled per category and cut (0: none)")
    args = ap.parse_args(argv)
    out = {"split": args.split, "thin": THIN, "far": FAR, "spill": SPILL, "few": FEW, "rows": []}
    for category in args.category.split(","):
        shapes = spsm.load_toy(category, args.split)
        for cut in SLOT_CUTS:
            total, graphs = {}, []
            config = ExtractionConfig(slot_cut=cut)
            for shape in shapes:
                try:
                    graph = extract_slot_graph(shape, config)
                except spsm.ShapeRejected:
                    continue
                graphs.append(graph)
                for k, v in slot_faces(graph).items():
                    total[k] = total.get(k, 0) + int(v)
            total["mean_points_per_slot"] = round(total.pop("points") / max(total["slots"], 1), 1)
            if args.reassemble:
                err = np.array([worst_error(a) for a in spsm.assemble_many(graphs[: args.reassemble], seed=0)])
                total["reassembled"] = len(err)
                total["in_place"] = int((err <= 0.01).sum())
                total["median_error_pct"] = round(100 * float(np.median(err)), 4)
            out["rows"].append({"category": category, "slot_cut": cut, **total})
            print(out["rows"][-1], file=sys.stderr, flush=True)
    return finish(out, args.out)


if __name__ == "__main__":
    main()
