"""Test-time decoys for the how module: unattached slots highlighted beside V_target (not in the paper).

Sec. 5 trains the how module with V_target "augmented with random unattached slots" of G'
(``TrainConfig.how_extra_slots``, 2 by default), so in training the highlighted slots are nearly always
more than the rows it must join; at test time the paper highlights V_target alone.  The official code
(brownvc/spsm) highlights one random decoy at test time too, so that test inputs look like training
inputs.  ``decoys`` picks them; the pairs of a decoy are never scored.  Generation highlights ``TEST_DECOYS`` of
them by default (``--how-decoys 0`` gives the paper's test input); the module metrics keep the paper's input
unless asked (``spsm eval-modules --how-decoys K``), so that Edge Acc stays comparable with Table 2 and with
every training run.

The choice is a pure function of G' and V_target (a generator seeded by their bytes), so a generation
run and the metrics give the same answer for the same step whatever the order of queries.
"""

from __future__ import annotations

import zlib

import numpy as np

TEST_DECOYS = 1
"""Not in the paper: decoys at test time by default, the official code's number.  The paper is silent on the
test input; with one decoy, MAP generation stood more often in 7 of 8 chair and table Table 1 rows (Stab
77.1 -> 82.6 on average, n = 64, seeds 1-4), and Edge Acc moved within its 200-step noise."""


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
