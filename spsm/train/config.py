"""Training settings of the where / what / how modules (supp. D); their sizes are ``spsm.nn.config``.

Paper numbers: Adam, batch 32, 32 negatives per step.  The rest is ours, for CPU toy runs, and says so.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace


@dataclass(frozen=True)
class TrainConfig:
    batch_size: int = 32  # supp. D
    negatives: int = 32  # supp. D: negatives "from 32 randomly selected slot graphs" per step ...
    # ... "graphs": every clique of 32 random slot graphs, as the official code's loader reads it (on toy chairs
    # 600 steps: Avg Rank 93.2 against 88.2, at 1.7x the CPU time; experiments/what_negatives.py); "cliques":
    # 32 random cliques (not in the paper)
    negatives_from: str = "graphs"
    lr: float = 1e-3  # not in the paper (Adam's usual rate)
    epochs: int = 15  # toy scale: ours
    steps_per_epoch: int = 100  # toy scale: ours
    lr_floor: float = 0.05  # ours: cosine decay of the rate to lr_floor * lr over the run (1.0 = constant)
    val_steps: int = 100  # teacher-forcing steps scored after each epoch
    semi_hard: str = "all"  # ours: average over every semi-hard negative; supp. B takes "one" per step
    grad_clip: float = 5.0  # ours: gradient-norm clipping (lr 2e-3 diverged without it on toy chairs)
    how_extra_slots: int = 2  # Sec. 5 augments V_target with random unattached slots: how many is ours
    # not in the paper: "one" scores one random prefix of V_target's order per where step, weighted by
    # |V_target| + 1 (an unbiased estimate of the full loss at one encoder pass per step, WhereModule.loss)
    where_prefixes: str = "all"
    # not in the paper: the what loss also counts the other steps' target cliques as negatives (WhatModule.loss)
    what_in_batch: bool = False
    # not in the paper: per what step, this many extra negatives with the target's part label (WhatModule.loss)
    what_same_label: int = 0
    # ours: validate after epoch val_from, val_from + 1, ..., and always after the last (0 = every epoch)
    val_from: int = 0
    # ours: the weights a run returns, its "best" validated epoch's (spsm train) or its "last" (a lesson's short
    # run: 30 validation steps barely move in a few dozen steps, so choosing by them picks an epoch by chance)
    keep: str = "best"
    seed: int = 0

    def __post_init__(self):
        if self.negatives_from not in ("cliques", "graphs"):
            raise ValueError(f"negatives_from must be 'cliques' or 'graphs', got {self.negatives_from!r}.")
        if self.keep not in ("best", "last"):
            raise ValueError(f"keep must be 'best' or 'last', got {self.keep!r}.")

    def to_dict(self) -> dict:
        return asdict(self)


def config_overrides(pairs, base: TrainConfig | None = None) -> dict:
    """``key=value`` strings (``spsm train --set``) as TrainConfig fields, each value read with the type of
    the field's default; an unknown key or a value of the wrong kind is refused in one sentence."""
    from ..errors import SpsmError

    base = base or TrainConfig()
    known = list(asdict(base))
    out = {}
    for pair in pairs or ():
        key, sep, value = pair.partition("=")
        if not sep or key not in known:
            raise SpsmError(f"--set {pair!r}: expected FIELD=VALUE with a TrainConfig field: {', '.join(known)}.")
        kind = type(getattr(base, key))
        try:
            if kind is bool:
                if value.lower() not in ("true", "false", "1", "0", "yes", "no"):
                    raise ValueError(value)
                out[key] = value.lower() in ("true", "1", "yes")
            else:
                out[key] = kind(value)
        except ValueError:
            raise SpsmError(f"--set {pair!r}: {key} takes a {kind.__name__}, got {value!r}.") from None
    try:
        replace(base, **out)  # the config's own checks (negatives_from, keep, ...)
    except ValueError as exc:
        raise SpsmError(f"--set: {exc}") from None
    return out


SCHEDULES = ("default", "class")
"""``default``: every module with ``TrainConfig()``.  ``class``: ``class_schedule``."""


def class_schedule(seed: int = 0) -> dict[str, TrainConfig]:
    """Per module, the settings of ``spsm train --schedule class``: all three modules of a category in
    about five minutes on two CPU cores (``spsm train`` runs them in two processes of one thread each,
    the what module in one, where then how in the other).

    Not in the paper (it gives no schedule): the step counts, the rates, the where module's one-prefix
    loss and the what module's in-batch negatives, chosen by time-to-accuracy runs on toy chairs
    (``benchmarks/train.py --curve``; one thread, validation metric against CPU seconds).  The step counts
    are sized by the time: each process gets about 280 s of one core on the 2-core machine, which is less
    than the shipped modules' accuracy needs (docs/results.md, *Training speed*).  The paper's numbers stay:
    Adam, batch 32, 32 random negatives per step (drawn as 32 cliques, not from 32 slot graphs: the schedule
    was timed so).  Validation runs on the last three epochs only (``val_from``), so that it costs little
    of the budget; the best of them is kept.
    """
    base = dict(seed=seed, lr_floor=0.05, val_steps=100, epochs=10, val_from=7)
    return {
        "where": TrainConfig(**base, lr=3e-4, steps_per_epoch=120, where_prefixes="one"),
        # the recipe as it was timed: 32 random cliques per step (graphs' negatives cost 1.7x per step)
        "what": TrainConfig(**base, lr=1e-3, steps_per_epoch=150, what_in_batch=True, negatives_from="cliques"),
        "how": TrainConfig(**base, lr=5e-4, steps_per_epoch=110),
    }
