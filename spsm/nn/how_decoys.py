"""Test-time decoys for the how module: unattached slots highlighted beside V_target (not in the paper).

In training, Sec. 5 says "we augment V_target with random unattached slots in G'" (``TrainConfig.how_extra_slots``,
2 by default); their pairs are not in E_target, so they are negatives (p = 0).  For test time the paper says only
that it queries the three modules: neither Sec. 5 nor supp. C says whether such slots are highlighted then.
The official code (brownvc/spsm) highlights one random unattached slot at test time, as it adds one in
training.  ``decoys`` picks them; the pairs of a decoy are never scored.  Generation highlights
``TEST_DECOYS`` of them by default (``--how-decoys 0``: V_target alone); the module metrics highlight V_target
alone unless asked (``spsm eval-modules --how-decoys K``), as training's validation does, so that Edge Acc
stays comparable with every training run.

The choice is a pure function of G' and V_target (a generator seeded by their bytes), so a generation
run and the metrics give the same answer for the same step whatever the order of queries.
"""

from __future__ import annotations

import zlib

import numpy as np

TEST_DECOYS = 1
"""Not in the paper: decoys at test time by default, the official code's number.  The paper does not say whether
test time highlights any; with one decoy, MAP generation stood more often in 7 of 8 chair and table Table 1 rows
(Stab 77.1 -> 82.6 on average, n = 64, seeds 1-4), and Edge Acc moved within its 200-step noise."""


def decoys(unattached, v_target, count: int, key: bytes = b"") -> np.ndarray:
    """``count`` slots of ``unattached`` not in ``v_target`` (fewer if fewer exist), sorted; ``key`` seeds
    the choice (the bytes of G' and V_target, so that one step always gets the same decoys)."""
    if count < 0:
        raise ValueError(f"the number of decoys must be >= 0, got {count}.")
    free = np.setdiff1d(np.asarray(unattached, np.int64), np.asarray(v_target, np.int64))
    if not count or not len(free):
        return free[:0]
    v = np.asarray(v_target, np.int64)
    rng = np.random.default_rng(zlib.crc32(key + v.tobytes() + free.tobytes()))
    return np.sort(rng.choice(free, size=min(count, len(free)), replace=False))
