"""Sizes and training settings of the where / what / how modules (supp. D).

Paper numbers: T = 10 rounds on partial graphs, T = 4 on cliques, node 64, graph 128, 10 Gaussians,
margin m = 20, Adam, batch 32, 32 negatives per step.  The rest is ours, for CPU toy runs, and says so.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields

from ..errors import SpsmError


@dataclass(frozen=True)
class ModelConfig:
    rounds: int = 10                 # supp. D: T = 10 on partial slot graphs
    clique_rounds: int = 4           # supp. D: T = 4 on part cliques
    node_dim: int = 64               # supp. D
    graph_dim: int = 128             # supp. D
    components: int = 10             # supp. D: a mixture of 10 Gaussians
    margin: float = 20.0             # supp. D: triplet margin m = 20
    emb_dim: int = 32                # not in the paper: size of the clique embedding space

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> "ModelConfig":
        names = {f.name for f in fields(cls)}
        unknown = set(d) - names
        if unknown:
            raise SpsmError(f"model config has unknown fields {sorted(unknown)}.")
        return cls(**d)


@dataclass(frozen=True)
class TrainConfig:
    batch_size: int = 32             # supp. D
    negatives: int = 32              # supp. D: negatives among 32 random cliques per step
    lr: float = 1e-3                 # not in the paper (Adam's usual rate)
    epochs: int = 15                 # toy scale: ours
    steps_per_epoch: int = 100       # toy scale: ours
    lr_floor: float = 0.05           # ours: cosine decay of the rate to lr_floor * lr over the run (1.0 = constant)
    val_steps: int = 100             # teacher-forcing steps scored after each epoch
    semi_hard: str = "all"           # ours: average over every semi-hard negative; supp. B takes "one" per step
    grad_clip: float = 5.0           # ours: gradient-norm clipping (lr 2e-3 diverged without it on toy chairs)
    how_extra_slots: int = 2         # Sec. 5 augments V_target with random unattached slots: how many is ours
    seed: int = 0

    def to_dict(self) -> dict:
        return asdict(self)
