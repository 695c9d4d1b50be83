"""Slot graphs of whole splits saved without their point samples (what the networks read).

Extraction takes ~0.1 s per shape; training and evaluation read the same graphs many times, so
``toy_data/graphs/<category>.npz`` ships them: features, edges, labels, symmetry groups, part boxes.
A graph loaded from here has empty ``slot_points`` / ``slot_dists`` and no meshes.  The file keeps
each contact's cut radius tau, so the assembly stage rebuilds a slot's points from its two parts'
surface samples alone (``rehydrate.py``) instead of extracting the shape again.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from tqdm.auto import tqdm

from .._version import __version__
from ..data.locate import data_path, find
from ..data.npz import offsets, read_npz, write_npz
from ..data.toy import SPLITS
from ..data.toy_io import check_category, check_category_in, check_split, load_toy
from ..errors import ShapeRejected
from .extract import extract_slot_graph
from .graph import SlotGraph

CACHE_FORMAT = 1


def save_graphs(graphs: list[SlotGraph], splits: list[str], path) -> Path:
    """Write graphs (without points) to one npz file, atomically."""
    labels = sorted({l for g in graphs for l in g.part_labels})
    kinds = sorted({k for g in graphs for k, _ in g.symmetry_groups})
    groups = [(k, m) for g in graphs for k, m in g.symmetry_groups]
    meta = {
        "format": CACHE_FORMAT,
        "spsm": __version__,
        "names": [g.name for g in graphs],
        "splits": splits,
        "labels": labels,
        "kinds": kinds,
    }
    arrays = {
        "meta": np.array(json.dumps(meta)),
        "part_start": offsets([g.num_parts for g in graphs]),
        "part_centres": np.concatenate([g.part_centres for g in graphs]),
        "part_extents": np.concatenate([g.part_extents for g in graphs]),
        "part_label": np.array([labels.index(l) for g in graphs for l in g.part_labels], np.int16),
        "slot_start": offsets([g.num_slots for g in graphs]),
        "slot_part": np.concatenate([g.slot_part for g in graphs]).astype(np.int16),
        "slot_other": np.concatenate([g.slot_other for g in graphs]).astype(np.int16),
        "features": np.concatenate([g.features for g in graphs]).astype(np.float32),
        "contact_start": offsets([len(g.contact_edges) for g in graphs]),
        "contact_edges": np.concatenate([g.contact_edges for g in graphs]).astype(np.int16),
        "group_start": offsets([len(g.symmetry_groups) for g in graphs]),
        "group_kind": np.array([kinds.index(k) for k, _ in groups], np.int8),
        "group_member_start": offsets([len(m) for _, m in groups]),
        "group_members": np.array([p for _, m in groups for p in m], np.int16),
        "contact_tau": np.array([_tau(g, c) for g in graphs for c in range(len(g.contact_edges))], np.float64),
    }
    return write_npz(arrays, path)


def _tau(graph: SlotGraph, contact: int) -> float:
    """The radius contact ``contact``'s slots were cut at (NaN when the graph does not know it)."""
    a = int(graph.contact_edges[contact][0])
    i, j = int(graph.slot_part[a]), int(graph.slot_other[a])
    return float(graph.taus.get((min(i, j), max(i, j)), np.nan))


def _taus_of(arrays, c0, c1, slot_part, slot_other, edges) -> dict:
    """(i, j) -> tau of a loaded graph's contacts; empty for files written without them."""
    if "contact_tau" not in arrays:
        return {}
    out = {}
    for (a, _), tau in zip(edges, arrays["contact_tau"][c0:c1]):
        if np.isfinite(tau):
            i, j = int(slot_part[a]), int(slot_other[a])
            out[(min(i, j), max(i, j))] = float(tau)
    return out


def load_graphs(path, split: str | None = None) -> list[SlotGraph]:
    a = read_npz(path, "slot-graph file", "write it with `spsm graphs`")
    meta = a["meta"]
    from ..slots.graph import part_edges_for

    out = []
    for k, name in enumerate(meta["names"]):
        if split is not None and meta["splits"][k] != split:
            continue
        p0, p1 = a["part_start"][k : k + 2]
        s0, s1 = a["slot_start"][k : k + 2]
        c0, c1 = a["contact_start"][k : k + 2]
        g0, g1 = a["group_start"][k : k + 2]
        slot_part = a["slot_part"][s0:s1].astype(np.int64)
        groups = [
            (
                meta["kinds"][a["group_kind"][g]],
                tuple(int(v) for v in a["group_members"][a["group_member_start"][g] : a["group_member_start"][g + 1]]),
            )
            for g in range(g0, g1)
        ]
        n = int(p1 - p0)
        slot_other = a["slot_other"][s0:s1].astype(np.int64)
        edges = a["contact_edges"][c0:c1].astype(np.int64)
        out.append(
            SlotGraph(
                part_centres=a["part_centres"][p0:p1],
                part_extents=a["part_extents"][p0:p1],
                part_labels=[meta["labels"][i] for i in a["part_label"][p0:p1]],
                part_meshes=[None] * n,
                part_sources=[(name, i) for i in range(n)],
                slot_part=slot_part,
                slot_other=slot_other,
                features=a["features"][s0:s1],
                slot_points=[],
                slot_dists=[],
                contact_edges=edges,
                part_edges=part_edges_for(slot_part),
                symmetry_groups=groups,
                taus=_taus_of(a, c0, c1, slot_part, slot_other, edges),
                name=name,
            )
        )
    return out


def graphs_path(category: str, root=None) -> Path:
    """Where ``write_toy_graphs`` writes a category's graphs: ``graphs/<category>.npz`` of the data folder."""
    return data_path(Path("graphs") / f"{check_category(category)}.npz", root)


def write_toy_graphs(category: str, root=None, progress: bool = True) -> Path:
    """Extract every toy shape of a category and save the graphs (the shipped cache)."""
    graphs, splits = [], []
    for split in SPLITS:
        for shape in tqdm(load_toy(category, split, root=root), desc=f"{category}/{split}", disable=not progress):
            try:
                graphs.append(extract_slot_graph(shape))
            except ShapeRejected:
                continue  # rejected shapes have no slot graph (supp. A filters)
            splits.append(split)
    return save_graphs(graphs, splits, graphs_path(category, root))


def toy_graphs(category: str, split: str, root=None) -> list[SlotGraph]:
    """The shipped slot graphs (without points) of one toy split."""
    check_split(split)
    check_category_in(category, root)
    path = find(Path("graphs") / f"{category}.npz", root, "slot-graph file", "write it with `spsm graphs`")
    return load_graphs(path, split)
