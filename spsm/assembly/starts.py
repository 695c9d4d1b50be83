"""Where the parts start (not in the paper): a random start, or a least-squares start from the slots.

Sec. 6 says nothing about the initial poses.  Both starts forget the world pose: every part starts
centred at the origin of its own frame, plus an offset.  The official code offsets parts at random
(``init="random"``); that start falls into local minima where the margin band of a slot pushes back
as hard as the off-patch points pull (1-2 % errors on benches, chairs, ladders).  The slot start
(``init="slots"``, ``AssemblyConfig``'s default) instead solves, in least squares over all contacts
(i, j),  core(S_ij) + t_i = core(S_ji) + t_j,  using only part-frame slot data, where core(S) is the
centroid of the slot's points that actually touch (lowest d_o).  It lands within about 1 % of the
truth, and the Sec. 6 objective finishes the job.
"""

from __future__ import annotations

import numpy as np

from ..slots.graph import SlotGraph


def contact_core(points: np.ndarray, d_o: np.ndarray, share: float) -> np.ndarray:
    """Centroid of the slot points whose d_o is in the lowest ``share`` of the slot's d_o range."""
    d_o = np.asarray(d_o, np.float64)
    core = d_o <= d_o.min() + share * (d_o.max() - d_o.min())
    return np.asarray(points, np.float64)[core].mean(0)


def contact_translations(slot_part, anchors: np.ndarray, contacts, num_parts: int) -> tuple[np.ndarray, np.ndarray]:
    """Least squares over contacts (a, b) of parts i, j:  anchors[a] + t_i = anchors[b] + t_j.

    Returns the (N, 3) translations and the (C, 3) gap each contact is left with (zeros for a layout in
    which every contact can hold).  ``anchors`` are per-slot points in their parts' frames."""
    if len(contacts) == 0:
        return np.zeros((num_parts, 3)), np.zeros((0, 3))
    rows = np.zeros((len(contacts), num_parts))
    rhs = np.empty((len(contacts), 3))
    for k, (a, b) in enumerate(contacts):
        rows[k, int(slot_part[a])], rows[k, int(slot_part[b])] = 1.0, -1.0
        rhs[k] = anchors[b] - anchors[a]
    # lstsq returns the minimum-norm solution: the free global translation comes out as "centred".
    t, *_ = np.linalg.lstsq(rows, rhs, rcond=None)
    return t, rows @ t - rhs


def slot_centroid_start(graph: SlotGraph, core_share: float = 0.3) -> np.ndarray:
    """(N, 3) translations that best make every pair of touching slots share a contact-core centroid."""
    cores = np.zeros((graph.num_slots, 3))
    for v in {int(v) for v in np.asarray(graph.contact_edges).ravel()}:  # only slots that touch need one
        cores[v] = contact_core(graph.slot_points[v], graph.slot_dists[v], core_share)
    return contact_translations(graph.slot_part, cores, graph.contact_edges, graph.num_parts)[0]


def random_start(num_parts: int, std: float, rng: np.random.Generator) -> np.ndarray:
    """(N, 3) offsets drawn from N(0, std^2), the official code's random start."""
    return rng.normal(0.0, std, size=(num_parts, 3))


def start(graph: SlotGraph, init: str, attempt: int, seed: int, config) -> np.ndarray:
    """The translations of one attempt; attempt 0 of the slot start is not jittered."""
    rng = np.random.default_rng([seed, attempt])
    if init == "random":
        return random_start(graph.num_parts, config.random_offset_std, rng)
    if init == "slots":
        t = slot_centroid_start(graph, config.start_core_share)
        if attempt > 0:
            t = t + rng.normal(0.0, config.restart_jitter, size=t.shape)
        return t
    raise ValueError(f"unknown assembly start {init!r}; use 'slots' or 'random'.")
