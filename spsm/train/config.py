"""Training settings of the where / what / how modules (supp. D); their sizes are ``spsm.nn.config``.

Paper numbers: Adam, batch 32, 32 negatives per step.  The rest is ours, for CPU toy runs, and says so.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass


@dataclass(frozen=True)
class TrainConfig:
    batch_size: int = 32  # supp. D
    negatives: int = 32  # supp. D: negatives among 32 random cliques per step
    lr: float = 1e-3  # not in the paper (Adam's usual rate)
    epochs: int = 15  # toy scale: ours
    steps_per_epoch: int = 100  # toy scale: ours
    lr_floor: float = 0.05  # ours: cosine decay of the rate to lr_floor * lr over the run (1.0 = constant)
    val_steps: int = 100  # teacher-forcing steps scored after each epoch
    semi_hard: str = "all"  # ours: average over every semi-hard negative; supp. B takes "one" per step
    grad_clip: float = 5.0  # ours: gradient-norm clipping (lr 2e-3 diverged without it on toy chairs)
    how_extra_slots: int = 2  # Sec. 5 augments V_target with random unattached slots: how many is ours
    seed: int = 0

    def to_dict(self) -> dict:
        return asdict(self)
