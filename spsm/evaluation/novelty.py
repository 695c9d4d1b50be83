"""Novelty (not in Table 1; after Sec. 7 "Generalization Capacity"): new structures, parts from several shapes.

- A shape's *structure* is its contact graph with part labels on the nodes (part order forgotten).
  Two structures are equal when their Weisfeiler-Lehman keys are: colours start as the part labels,
  each round a part's colour becomes a hash of its colour and the sorted colours of the parts it
  touches, until a round splits no class of parts (that round included); the key is the part and
  contact counts plus the sorted colours of every round.  Isomorphic graphs always share a key; WL
  can (rarely, for regular graphs) give two non-isomorphic graphs one key, which can only make
  novelty look lower, never higher.
- ``novel``: % of shapes whose key is no training shape's key.
- ``multi_source``: % of shapes whose parts come from at least two source shapes
  (``SlotGraph.part_sources``; a dataset shape has one source, itself).
"""

from __future__ import annotations

import hashlib
import json


def _h(text: str) -> str:
    return hashlib.blake2b(text.encode(), digest_size=8).hexdigest()


def structure_key(labels, contacts) -> str:
    """The WL key of a labelled contact graph; ``contacts`` are (i, j) part pairs in any order."""
    n = len(labels)
    edges = sorted({(min(int(i), int(j)), max(int(i), int(j))) for i, j in contacts if i != j})
    nbrs = [[] for _ in range(n)]
    for i, j in edges:
        nbrs[i].append(j)
        nbrs[j].append(i)
    colours = [str(l) for l in labels]
    rounds = [sorted(colours)]
    for _ in range(n):
        new = [_h(colours[i] + "|" + ",".join(sorted(colours[k] for k in nbrs[i]))) for i in range(n)]
        stable = len(set(new)) == len(set(colours))  # no class split: later rounds add nothing
        colours = new
        rounds.append(sorted(colours))
        if stable:
            break
    return _h(json.dumps([n, len(edges), rounds]))


def shape_key(shape) -> str:
    """The structure key of an ``EvalShape`` or a ``SlotGraph``."""
    if hasattr(shape, "part_labels"):  # a SlotGraph
        return structure_key(shape.part_labels, shape.contacts)
    return structure_key(shape.labels, shape.structure_contacts())


def novelty(shapes, training) -> float:
    """% of ``shapes`` whose structure equals no structure of ``training`` (graphs or EvalShapes)."""
    shapes = list(shapes)
    seen = {shape_key(t) for t in training}
    return 100.0 * sum(shape_key(s) not in seen for s in shapes) / max(len(shapes), 1)


def source_count(shape) -> int:
    """How many distinct source shapes the parts come from (1 when unknown)."""
    sources = getattr(shape, "sources", None) or getattr(shape, "part_sources", None)
    return len({name for name, _ in sources}) if sources else 1


def multi_source(shapes) -> float:
    """% of shapes using parts from at least two source shapes."""
    shapes = list(shapes)
    return 100.0 * sum(source_count(s) >= 2 for s in shapes) / max(len(shapes), 1)
