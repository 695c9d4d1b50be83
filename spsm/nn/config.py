"""Sizes of the where / what / how modules (supp. D), stored in every checkpoint.

Paper numbers: T = 10 rounds on partial graphs, T = 4 on cliques, node 64, graph 128, 10 Gaussians,
margin m = 20.  The clique embedding size is ours and says so.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, fields

from ..errors import SpsmError


@dataclass(frozen=True)
class ModelConfig:
    rounds: int = 10  # supp. D: T = 10 on partial slot graphs
    clique_rounds: int = 4  # supp. D: T = 4 on part cliques
    node_dim: int = 64  # supp. D
    graph_dim: int = 128  # supp. D
    components: int = 10  # supp. D: a mixture of 10 Gaussians
    margin: float = 20.0  # supp. D: triplet margin m = 20
    emb_dim: int = 32  # not in the paper: size of the clique embedding space

    def to_dict(self) -> dict:
        return asdict(self)

    @classmethod
    def from_dict(cls, d: dict) -> ModelConfig:
        names = {f.name for f in fields(cls)}
        unknown = set(d) - names
        if unknown:
            raise SpsmError(f"model config has unknown fields {sorted(unknown)}.")
        return cls(**d)
