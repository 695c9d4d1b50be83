"""Several generation attempts in lockstep, their module queries answered in shared batches.

A single attempt spends most of its time in fixed per-call overhead of the encoders (ten rounds
of small MLPs on a graph of a few dozen slots), so answering the queries of a wave of attempts in
one disjoint-union batch makes generation several times faster on CPU (``benchmarks/generate.py``).

Waves are fixed: wave w holds attempts w * B ... (w + 1) * B - 1, each with its own random
generator seeded by (seed, attempt index).  What an attempt does therefore depends only on the
seed, its index and the wave size B -- not on how many shapes were asked for -- so asking for more
shapes extends the list of results without changing its beginning.
"""

from __future__ import annotations

KINDS = ("where", "what", "how")


def run_lockstep(generators, scorer) -> list:
    """Run attempt generators to completion; returns their ``AttemptResult`` values in order."""
    results = [None] * len(generators)
    pending: dict[int, tuple] = {}

    def advance(i, answer):
        try:
            pending[i] = generators[i].send(answer)
        except StopIteration as stop:
            pending.pop(i, None)
            results[i] = stop.value

    for i in range(len(generators)):
        advance(i, None)
    while pending:
        for kind in KINDS:
            ids = [i for i in sorted(pending) if pending[i][0] == kind]
            if ids:
                answers = scorer.answer(kind, [pending[i][1] for i in ids])
                for i, a in zip(ids, answers):
                    advance(i, a)
    return results
