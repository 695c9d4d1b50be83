"""The seed protocol of every held-out score: a run's seed draws training data, seed + 1 validation
data, seed + 2 test data (teacher-forcing steps for the module metrics, point clouds for the PointNet).

``spsm train`` stores the metrics of ``test_steps(test graphs)`` at ``EVAL_SEED`` whatever seed trained,
and ``spsm eval-modules`` (and the notebooks) score the same steps, so every checkpoint's metrics are
comparable.
"""

from __future__ import annotations

SPLIT_OFFSET = {"train": 0, "val": 1, "test": 2}
EVAL_SEED = 0
"""The seed whose test steps the module metrics of checkpoints, the README and the notebooks use."""
EVAL_STEPS = 200
"""Teacher-forcing test steps behind a module metric."""


def split_seed(seed: int, split: str) -> int:
    """The seed of ``split``'s data in a run of seed ``seed``."""
    return seed + SPLIT_OFFSET[split]


def test_steps(graphs, n: int = EVAL_STEPS, seed: int = EVAL_SEED) -> list:
    """The ``n`` fixed teacher-forcing steps on which the module metrics score held-out ``graphs``."""
    from ..train.samples import fixed_steps

    return fixed_steps(graphs, n, split_seed(seed, "test"))


test_steps.__test__ = False  # a protocol function, not a pytest test
