"""Can the where module learn the runner rule at all?  Train it on runner chairs only, then ask where_runner.py's cases.

    .venv/bin/python experiments/where_runner_learn.py              # 1500 steps, about 8 min on one thread
    .venv/bin/python experiments/where_runner_learn.py --cases-only --lr 3e-4    # about 5 min

``where_runner.py`` shows the shipped chair where module stopping after the seat slot whether or not the next
upright shares the runner already in G'. Here every training shape is a runner chair, so these cases are common in
teacher forcing (not 2% of the steps, as on all chairs). Prints one JSON object: the validation Attach Acc of each
epoch (runner chairs of the val split) and the where_runner.py figures of the module trained here. If the
two-slot case stays at 0 exact with one p_continue for both cases, the encoder does not carry, to the chosen
seat slot, which side of the seat the runner's free end lies on, however often it is shown.

``--cases-only`` trains a fresh where module on nothing but the one decision in question: where_runner.py's
states on the train split (G' = {seat, u1, u1's runner}, u2's seat slot chosen), with the binary cross-entropy of
p_continue against "u2 shares the runner" as the loss, batch 32, Adam at ``--lr``, no schedule. Its f_next and
its later p_continue are never trained, so only the p_continue figures speak for it, not "exact".
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
import torch
from where_runner import runner_cases, runner_figures

from spsm.nn.config import ModelConfig
from spsm.nn.where import WhereModule
from spsm.slots.cache import toy_graphs
from spsm.train.config import TrainConfig
from spsm.train.loop import train_module

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))  # the shared command-line tail
from _common import finish, parser  # noqa: E402


def runner_chairs(split: str) -> list:
    return [g for g in toy_graphs("chair", split) if "runner" in g.part_labels]


def case_states(split: str) -> list:
    """(graph, partial slots, [local index of u2's seat slot], 1.0 if u2 shares u1's runner) of every runner case."""
    out = []
    for graph in runner_chairs(split):
        for step, two, seat, _ in runner_cases(graph):
            first = int(next(v for v in step.target_slots if graph.slot_part[v] == seat))
            out.append((graph, step.partial_slots, [int(np.flatnonzero(step.partial_slots == first)[0])], float(two)))
    return out


def train_on_cases(steps: int, lr: float, seed: int) -> tuple[WhereModule, list]:
    """A fresh where module fit to p_continue of the runner cases alone; (module, train accuracy every 100 steps)."""
    torch.manual_seed(seed)
    rng = np.random.default_rng(seed)
    states = case_states("train")
    where = WhereModule()
    opt = torch.optim.Adam(where.parameters(), lr=lr)
    accuracy = []
    for k in range(steps):
        batch = [states[i] for i in rng.integers(len(states), size=32)]
        cont, _, _ = where.score(*zip(*[s[:3] for s in batch]))
        loss = torch.nn.functional.binary_cross_entropy_with_logits(cont, torch.tensor([s[3] for s in batch]))
        opt.zero_grad()
        loss.backward()
        opt.step()
        if k % 100 == 99:
            with torch.no_grad():
                cont, _, _ = where.score(*zip(*[s[:3] for s in states]))
            accuracy.append(
                round(100.0 * float(((cont > 0).float() == torch.tensor([s[3] for s in states])).float().mean()), 1)
            )
    where.eval()
    return where, accuracy


def main(argv=None) -> dict:
    ap = parser(__doc__, __file__)
    ap.add_argument("--steps", type=int, default=1500, help="training steps, in epochs of 100 (default 1500)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--lr", type=float, default=TrainConfig.lr, help="Adam's rate (default: spsm train's)")
    ap.add_argument("--cases-only", action="store_true", help="train on the runner cases' p_continue alone (see above)")
    args = ap.parse_args(argv)
    torch.set_num_threads(1)
    tc = TrainConfig(epochs=max(1, args.steps // 100), seed=args.seed, lr=args.lr)
    if args.cases_only:
        where, curve = train_on_cases(tc.epochs * tc.steps_per_epoch, args.lr, args.seed)
        trained = {"training": "runner cases, p_continue only", "train_accuracy_per_100_steps": curve}
    else:
        where, hist = train_module(
            "where", runner_chairs("train"), runner_chairs("val"), ModelConfig(), tc, progress=False
        )
        trained = {"training": "teacher forcing on runner chairs", "val_attach_acc_per_epoch": hist.val}
    out = {
        "train_shapes": len(runner_chairs("train")),
        "steps": tc.epochs * tc.steps_per_epoch,
        "lr": tc.lr,
        **trained,
        **runner_figures(where, runner_chairs("test")),
    }
    return finish(out, args.out)


if __name__ == "__main__":
    main()
