"""Training settings of the where / what / how modules (supp. D); their sizes are ``spsm.nn.config``.

Paper numbers: Adam, batch 32, 32 negatives per step.  The rest is ours, for CPU toy runs, and says so.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, replace

from ..domains import FLAG, check_domains, choice, domains, positive, share, whole, within


@dataclass(frozen=True)
class TrainConfig:
    batch_size: int = within(32, whole(1))  # supp. D
    negatives: int = within(32, whole(1))  # supp. D: negatives "from 32 randomly selected slot graphs" per step ...
    # ... "graphs": every clique of 32 random slot graphs, as the official code's loader reads it (on toy chairs
    # 600 steps: Avg Rank 93.2 against 88.2, at 1.7x the CPU time; experiments/what_negatives.py); "cliques":
    # 32 random cliques (not in the paper)
    negatives_from: str = within("graphs", choice("graphs", "cliques"))
    lr: float = within(1e-3, positive())  # not in the paper (Adam's usual rate)
    epochs: int = within(15, whole(1))  # toy scale: ours
    steps_per_epoch: int = within(100, whole(1))  # toy scale: ours
    # ours: cosine decay of the rate to lr_floor * lr over the run (1.0 = constant)
    lr_floor: float = within(0.05, share())
    val_steps: int = within(100, whole(1))  # teacher-forcing steps scored after each epoch
    # ours: "all" averages over every semi-hard negative; supp. B takes "one" per step; "mean" (ours, for scoring)
    # averages every negative's loss
    semi_hard: str = within("all", choice("all", "one", "mean"))
    # ours: gradient-norm clipping (lr 2e-3 diverged without it on toy chairs)
    grad_clip: float = within(5.0, positive())
    # Sec. 5 augments V_target with random unattached slots: how many is ours
    how_extra_slots: int = within(2, whole(0))
    # not in the paper: "one" scores one random prefix of V_target's order per where step, weighted by
    # |V_target| + 1 (an unbiased estimate of the full loss at one encoder pass per step, WhereModule.loss)
    where_prefixes: str = within("all", choice("all", "one"))
    # not in the paper: the what loss also counts the other steps' target cliques as negatives (WhatModule.loss)
    what_in_batch: bool = within(False, FLAG)
    # not in the paper: per what step, this many extra negatives with the target's part label (WhatModule.loss)
    what_same_label: int = within(0, whole(0))
    # ours: validate after epoch val_from, val_from + 1, ..., and always after the last (0 = every epoch)
    val_from: int = within(0, whole(0))
    # ours: the weights a run returns, its "best" validated epoch's (spsm train) or its "last" (a lesson's short
    # run: 30 validation steps barely move in a few dozen steps, so choosing by them picks an epoch by chance)
    keep: str = within("best", choice("best", "last"))
    seed: int = within(0, whole(0))

    def __post_init__(self):
        check_domains(self)  # every field's domain, stated beside it

    def to_dict(self) -> dict:
        return asdict(self)


def config_overrides(pairs, base: TrainConfig | None = None) -> dict:
    """``key=value`` strings (``spsm train --set``) as TrainConfig fields, each read and checked by the field's
    stated domain; an unknown key, a key given twice or a value outside its domain is refused in one sentence."""
    from ..domains import read_pairs
    from ..errors import SpsmError

    out = read_pairs(pairs, TrainConfig, "--set")
    try:
        replace(base or TrainConfig(), **out)  # the config's own checks
    except ValueError as exc:
        raise SpsmError(f"--set: {exc}") from None
    return out


def flag_overrides(flags: dict, pairs, seed: int = 0) -> dict:
    """TrainConfig fields of the command line: ``flags`` {field: (flag, value or None)} (``--epochs 3``) and
    ``pairs`` (``--set FIELD=VALUE``), each value checked by its field's domain.  A field set by both routes
    (``--epochs 3 --set epochs=1``), ``--set seed`` (the seed has ``--seed``) or a bad ``seed`` is refused
    in one sentence, before any work."""
    from ..errors import SpsmError

    known = domains(TrainConfig)
    if not known["seed"].admits(seed):
        raise SpsmError(f"--seed must be {known['seed'].describe()}, got {seed!r}.")
    out = {}
    for key, (flag, value) in flags.items():
        if value is not None and not known[key].admits(value):
            raise SpsmError(f"{flag} must be {known[key].describe()}, got {value!r}.")
        if value is not None:
            out[key] = value
    pairs = list(pairs or ())
    set_keys = [pair.partition("=")[0] for pair in pairs]
    if "seed" in set_keys:
        raise SpsmError("the seed is given with --seed; drop --set seed.")
    for key in set_keys:
        if key in out:
            raise SpsmError(
                f"{key} is given twice, by {flags[key][0]} {out[key]} and --set {pairs[set_keys.index(key)]}; "
                "give it once."
            )
    out.update(config_overrides(pairs, TrainConfig(seed=seed)))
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
