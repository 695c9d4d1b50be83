"""Teacher forcing (Sec. 5): one generation step cut out of a training shape's slot graph.

A sample is a random connected partial graph G' of one or more part cliques, a target clique
C_target attached to it, the slots V_target of G' it attaches to and the contact edges E_target.
Slots of G' whose partner lies outside G' are its unattached slots.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..slots.graph import SlotGraph


@dataclass
class Step:
    graph: SlotGraph
    partial_parts: np.ndarray  # parts of G'
    partial_slots: np.ndarray  # every slot of those parts (indices into graph)
    target_part: int  # the part of C_target
    target_slots: np.ndarray  # V_target: slots of G' whose partner is on the target part
    clique_slots: np.ndarray  # slots of the target part (indices into graph)
    target_edges: np.ndarray  # E_target as (slot in V_target, slot of C_target) pairs
    partners: np.ndarray  # (S,) the slot each slot of the graph touches (SlotGraph.partners)

    def unattached(self) -> np.ndarray:
        """Slots of G' with no contact edge inside G' (their partner is not in G')."""
        inside = np.isin(self.graph.slot_part[self.partners[self.partial_slots]], self.partial_parts)
        return self.partial_slots[~inside]


def part_neighbours(graph: SlotGraph) -> list[set[int]]:
    nbr = [set() for _ in range(graph.num_parts)]
    for i, j in graph.contacts:
        nbr[i].add(j)
        nbr[j].add(i)
    return nbr


def sample_step(graph: SlotGraph, rng: np.random.Generator) -> Step:
    """A random connected partial graph of 1..N-1 cliques and one clique attached to it (Sec. 5)."""
    n = graph.num_parts
    nbr = part_neighbours(graph)
    size = int(rng.integers(1, n))
    chosen = [int(rng.integers(n))]
    frontier = set(nbr[chosen[0]])
    while len(chosen) < size:
        nxt = int(rng.choice(sorted(frontier)))
        chosen.append(nxt)
        frontier |= nbr[nxt]
        frontier -= set(chosen)
    frontier = sorted(frontier - set(chosen))
    target = int(rng.choice(frontier))
    return make_step(graph, chosen, target)


def make_step(graph: SlotGraph, partial_parts, target: int) -> Step:
    partial_parts = np.array(sorted(partial_parts), np.int64)
    partial_slots = np.flatnonzero(np.isin(graph.slot_part, partial_parts))
    partner = graph.partners
    v_target = partial_slots[graph.slot_part[partner[partial_slots]] == target]
    clique = graph.slots_of(target)
    return Step(
        graph,
        partial_parts,
        partial_slots,
        target,
        v_target,
        clique,
        np.stack([v_target, partner[v_target]], 1),
        partner,
    )


def fixed_steps(graphs, n: int, seed: int) -> list[Step]:
    """``n`` reproducible steps (validation and test scoring use the same ones every time)."""
    samples = TeacherForcingSamples(graphs, seed=seed, length=n)
    return [samples[i] for i in range(n)]


class TeacherForcingSamples:
    """Item ``i`` is a fixed step from graph ``i % len(graphs)``, seeded by (seed, i): DataLoader-friendly."""

    def __init__(self, graphs, seed: int = 0, length: int | None = None):
        self.graphs = [g for g in graphs if g.num_parts >= 2]
        self.seed = seed
        self.length = length or len(self.graphs)

    def __len__(self) -> int:
        return self.length

    def __getitem__(self, i: int) -> Step:
        rng = np.random.default_rng([self.seed, i])
        return sample_step(self.graphs[i % len(self.graphs)], rng)
