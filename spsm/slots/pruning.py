"""Adjacency pruning (supp. A, "Pruning Adjacency"): keep the contacts that describe the structure.

Applied in order, each deletion only if it keeps the adjacency graph connected:

1. edges between parts of one symmetry group (groups before pruning);
2. for every triplet of pairwise-adjacent parts that overlap at one region, a candidate edge from
   the first of three heuristics that fires (hierarchy, vertical order, surface area);
3. candidates sorted by heuristic, then by the surface area of their parts, deleted together with
   their symmetric copies if the graph stays connected, no symmetry group loses its most frequent
   neighbour, and the triplet's parts stay connected through the overlap region.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations, permutations

import numpy as np

from ..config import ExtractionConfig


def _key(a: int, b: int) -> tuple[int, int]:
    return (a, b) if a < b else (b, a)


def is_connected(n: int, edges) -> bool:
    """Whether the graph on parts 0..n-1 with these edges is connected."""
    if n <= 1:
        return True
    nbr = {i: set() for i in range(n)}
    for a, b in edges:
        nbr[a].add(b)
        nbr[b].add(a)
    seen, stack = {0}, [0]
    while stack:
        for v in nbr[stack.pop()] - seen:
            seen.add(v)
            stack.append(v)
    return len(seen) == n


def _path(a: int, b: int, edges, allowed: set) -> bool:
    nbr: dict[int, set] = {}
    for x, y in edges:
        if x in allowed and y in allowed:
            nbr.setdefault(x, set()).add(y)
            nbr.setdefault(y, set()).add(x)
    seen, stack = {a}, [a]
    while stack:
        v = stack.pop()
        if v == b:
            return True
        for w in nbr.get(v, set()) - seen:
            seen.add(w)
            stack.append(w)
    return False


@dataclass
class PartFacts:
    """Per-part facts the heuristics read."""

    parent: list[str]  # hierarchy node of each part
    centroid: np.ndarray  # (n, 3)
    area: np.ndarray  # (n,) surface area


def _greater(a: float, b: float, ratio: float) -> bool:
    return a > ratio * b


def _roughly_equal(a: float, b: float, ratio: float) -> bool:
    return max(a, b) <= ratio * min(a, b)


def triplet_candidate(tri, edges, facts: PartFacts, config: ExtractionConfig):
    """(heuristic number, edge) that the triplet's heuristics store for deletion, or None.

    Supp. A, the three triplet heuristics, tried in order over every labelling (A, B, C).
    """
    degree = {}
    for a, b in edges:
        degree[a] = degree.get(a, 0) + 1
        degree[b] = degree.get(b, 0) + 1
    sig, eq = config.significant_ratio, config.roughly_equal_ratio
    area, cen, par = facts.area, facts.centroid, facts.parent
    # 1. B and C share a parent that A does not: delete AB or AC where the tie can be broken.
    for a, b, c in permutations(tri):
        if b > c or not (par[b] == par[c] != par[a]):
            continue
        db, dc = np.linalg.norm(cen[b] - cen[a]), np.linalg.norm(cen[c] - cen[a])
        for far_b, far_c in (
            (_greater(db, dc, sig), _greater(dc, db, sig)),  # significantly farther from A
            (_greater(area[c], area[b], sig), _greater(area[b], area[c], sig)),  # smaller surface area
            (degree.get(b, 0) < degree.get(c, 0), degree.get(c, 0) < degree.get(b, 0)),  # fewer neighbours
        ):
            if far_b != far_c:
                return 1, _key(a, b) if far_b else _key(a, c)
    # 2. B lies between A and C in height, at least ``centroid_gap`` from each: delete AC.
    g = config.centroid_gap
    for a, b, c in permutations(tri):
        ya, yb, yc = cen[a][1], cen[b][1], cen[c][1]
        if min(ya, yc) + g <= yb <= max(ya, yc) - g:
            return 2, _key(a, c)
    # 3. B and C both much smaller than A, or B and C alike in area while A is not: delete BC.
    for a, b, c in permutations(tri):
        if b > c:
            continue
        both_smaller = _greater(area[a], area[b], sig) and _greater(area[a], area[c], sig)
        alike = _roughly_equal(area[b], area[c], eq) and not _roughly_equal(area[a], area[b], eq)
        if both_smaller or alike:
            return 3, _key(b, c)
    return None


def most_frequent_neighbours(group, edges, grouped: set) -> set[int]:
    """The neighbours a symmetry group must stay connected to (supp. A, second condition)."""
    members = set(group)
    count: dict[int, int] = {}
    for a, b in edges:
        for x, y in ((a, b), (b, a)):
            if x in members and y not in members:
                count[y] = count.get(y, 0) + 1
    if not count:
        return set()
    if all(v == 1 for v in count.values()):
        # Special case: every neighbour touches exactly one member (e.g. legs and their wheels):
        # every part of the adjacent symmetry group counts as a most frequent neighbour.
        in_groups = {y for y in count if y in grouped}
        if in_groups:
            return in_groups
    best = max(count.values())
    top = sorted(y for y, v in count.items() if v == best)
    ungrouped = [y for y in top if y not in grouped]
    return {(ungrouped or top)[0]}  # still several: keep one of them


def prune_adjacency(
    n: int, edges: set, raw_groups, groups, facts: PartFacts, overlaps, config: ExtractionConfig
) -> tuple[set, list]:
    """The pruned edge set and a log of (edge, rule) deletions.

    ``overlaps(a, b, c)`` tells whether three pairwise-adjacent parts overlap at one region.
    ``raw_groups`` are the symmetry groups before pruning, ``groups`` after.
    """
    edges = set(edges)
    log = []
    # 1. Edges inside a symmetry group (groups before symmetry pruning).
    for kind, members in raw_groups:
        for e in sorted(combinations(members, 2)):
            if e in edges and is_connected(n, edges - {e}):
                edges.discard(e)
                log.append((e, f"same {kind} group"))
    # 2. Candidates from the triplets.
    nbr = {i: set() for i in range(n)}
    for a, b in edges:
        nbr[a].add(b)
        nbr[b].add(a)
    candidates = []
    for a, b, c in combinations(range(n), 3):
        if b in nbr[a] and c in nbr[a] and c in nbr[b] and overlaps(a, b, c):
            found = triplet_candidate((a, b, c), edges, facts, config)
            if found:
                h, e = found
                third = ({a, b, c} - set(e)).pop()
                candidates.append((h, float(facts.area[e[0]] + facts.area[e[1]]), e, third))
    candidates.sort(key=lambda t: (t[0], t[1], t[2]))
    # 3. Delete, respecting symmetry.
    group_of = {p: members for _, members in groups for p in members}
    grouped = set(group_of)
    for h, _, (a, b), c in candidates:
        if (a, b) not in edges:
            continue
        remove = {(a, b)}
        for x, y in ((a, b), (b, a)):
            for x2 in group_of.get(x, ()):
                if _key(x2, y) in edges:
                    remove.add(_key(x2, y))
        after = edges - remove
        if not is_connected(n, after):
            continue
        keeps_neighbours = all(
            any((_key(g, m) in after) for g in members)
            for _, members in groups
            for m in most_frequent_neighbours(members, edges, grouped)
        )
        if not keeps_neighbours:
            continue
        still_via_c = _key(a, c) in after and _key(b, c) in after
        region = {x for x in range(n) if x not in (a, b, c) and sum(_key(x, y) in edges for y in (a, b, c)) >= 2}
        if not (still_via_c or _path(a, b, after, region | {a, b})):
            continue
        edges = after
        log.extend((e, f"triplet heuristic {h}") for e in sorted(remove))
    return edges, log
