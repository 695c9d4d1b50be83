"""Why runner chairs fall over: the where module on one teacher-forcing case, counted on true toy chairs.

    .venv/bin/python experiments/where_runner.py            # shipped chair checkpoint, test split

A runner chair has two floor runners, each joined to the front and back upright of its side. Take a true
chair, a partial graph G' = {seat, one upright u1, u1's runner r}, and an upright u2 as the next part:
- u2 on u1's side touches the seat and r's free end: V_target has two slots;
- the other two uprights touch only the seat: V_target has one slot.
Attach Acc's protocol (Sec. 7) hands the module the seat slot first and asks it to finish V_target. Prints
one JSON object: how often it is exactly right in each case, and its mean p_continue and p_next (of the
runner's free end) after the seat slot. ``runner_end_first`` hands it the runner's free end first instead,
in the two-slot case: p_next of u2's seat slot against the seat slot of the upright across the seat (the same
end of the seat, the other side), which only the runner's side of the seat tells apart. A generated runner chair
whose where module always stops there joins a runner to uprights on opposite sides of the seat, and the
assembly then pulls the base together.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import torch

from spsm.nn.checkpoint_path import checkpoint_path
from spsm.nn.inspect_where import where_rollout
from spsm.nn.modules_io import load_modules
from spsm.slots.cache import toy_graphs
from spsm.train.samples import make_step, part_neighbours

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))  # the shared command-line tail
from _common import finish, parser  # noqa: E402


def runner_cases(graph):
    """(step, two-slot case?, seat, runner of u1) for every (u1, u2) pair of uprights of a runner chair."""
    labels = graph.part_labels
    seat = labels.index("seat")
    uprights = [i for i, label in enumerate(labels) if label == "upright"]
    nbr = part_neighbours(graph)
    for u1 in uprights:
        runner = next(j for j in nbr[u1] if labels[j] == "runner")
        for u2 in uprights:
            if u2 != u1:
                yield make_step(graph, [seat, u1, runner], u2), u2 in nbr[runner], seat, runner


def runner_end_first(where, graph, step, seat, end, seat_slot):
    """(exact, p_continue, p_next of u2's seat slot, p_next of the seat slot across) with the runner's end first.

    "Across" is the free seat slot at the same end of the seat (the same z) on the other side (the other x)."""
    free = step.unattached()

    def centre(v):  # a slot's box centre, in the seat's frame
        return 0.5 * (graph.features[v][:3] + graph.features[v][3:6])

    mine = centre(seat_slot)
    across = next(
        int(v)
        for v in free
        if graph.slot_part[v] == seat
        and v != seat_slot
        and np.sign(centre(v)[2]) == np.sign(mine[2])
        and np.sign(centre(v)[0]) != np.sign(mine[0])
    )
    rollout = where_rollout(where, graph, step.partial_slots, free, first=end)
    exact = set(rollout[-1].chosen) == {int(v) for v in step.target_slots}
    return exact, rollout[0].p_continue, rollout[0].p_next.get(seat_slot, 0.0), rollout[0].p_next.get(across, 0.0)


def runner_figures(where, graphs) -> dict:
    """The figures of every runner case of ``graphs`` (chairs without runners are skipped), as main prints them."""
    stats = {True: [], False: []}
    end_first = []
    for graph in graphs:
        if "runner" not in graph.part_labels:
            continue
        for step, two, seat, runner in runner_cases(graph):
            first = int(next(v for v in step.target_slots if graph.slot_part[v] == seat))
            free = step.unattached()
            end = int(next(v for v in free if graph.slot_part[v] == runner))
            rollout = where_rollout(where, graph, step.partial_slots, free, first=first)  # WhereModule.select's MAP
            after_seat = rollout[0]  # the state with only the seat slot chosen
            exact = set(rollout[-1].chosen) == {int(v) for v in step.target_slots}
            right = (after_seat.p_continue >= 0.5) == two
            stats[two].append((exact, after_seat.p_continue, after_seat.p_next.get(end, 0.0), right))
            if two:
                end_first.append(runner_end_first(where, graph, step, seat, end, first))
    out = {}
    for two, name in ((True, "same_side_two_slots"), (False, "other_uprights_one_slot")):
        rows = np.array(stats[two], float)
        out[name] = {
            "cases": len(rows),
            "exact": int(rows[:, 0].sum()),
            "mean_p_continue_after_seat_slot": round(float(rows[:, 1].mean()), 3),
            "mean_p_next_of_runner_end": round(float(rows[:, 2].mean()), 3),
            "p_continue_on_the_right_side_of_0.5": int(rows[:, 3].sum()),
        }
    rows = np.array(end_first, float)
    out["runner_end_first"] = {
        "cases": len(rows),
        "exact": int(rows[:, 0].sum()),
        "mean_p_continue_after_runner_end": round(float(rows[:, 1].mean()), 3),
        "mean_p_next_of_same_side_seat_slot": round(float(rows[:, 2].mean()), 3),
        "mean_p_next_of_across_seat_slot": round(float(rows[:, 3].mean()), 3),
    }
    return out


def main(argv=None) -> dict:
    ap = parser(__doc__, __file__)
    ap.add_argument("--checkpoint", default=None, help="modules.pt (default: the shipped chair checkpoint)")
    ap.add_argument("--split", default="test")
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    where = load_modules(args.checkpoint or checkpoint_path("chair"))[0]["where"]
    out = {"split": args.split, **runner_figures(where, toy_graphs("chair", args.split))}
    return finish(out, args.out)


if __name__ == "__main__":
    main()
