"""Files of a generation run: one JSON per accepted slot graph, one .glb per assembled shape, a gallery.

``<name>.json`` holds the generated slot graph as data (parts with their source, slots with their
12 features and provenance, contact edges), its trace, and the assembled pose when there is one.
It is plain JSON -- nothing to unpickle -- and ``read_generated`` turns it back into a (point-free)
``SlotGraph`` with identical features and edges.  Every file is written atomically.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..data.atomic import atomic_path, read_json
from ..errors import DataFormatError
from ..slots.graph import SlotGraph, part_edges_for

FORMAT = 1


def graph_dict(shape, category: str = "") -> dict:
    """A GeneratedShape as JSON-ready data."""
    g = shape.graph
    out = {
        "format": FORMAT,
        "name": shape.name,
        "category": category,
        "parts": [
            {
                "label": g.part_labels[i],
                "source": list(g.part_sources[i]),
                "bank_entry": int(shape.part_bank[i]),
                "centre": [float(x) for x in g.part_centres[i]],
                "extent": [float(x) for x in g.part_extents[i]],
            }
            for i in range(g.num_parts)
        ],
        "slots": [
            {
                "part": int(g.slot_part[s]),
                "other_in_source": int(g.slot_other[s]),
                "bank_entry": int(shape.slot_bank[s]),
                "clique_slot": int(shape.slot_local[s]),
                "features": [float(x) for x in g.features[s]],
            }
            for s in range(g.num_slots)
        ],
        "contact_edges": [[int(a), int(b)] for a, b in g.contact_edges],
        "trace": shape.trace.to_dict(),
    }
    if shape.assembled is not None:
        a = shape.assembled
        out["assembled"] = {
            "translations": np.asarray(a.translations, float).tolist(),
            "scales": np.asarray(a.scales, float).tolist(),
            "loss": float(a.loss),
        }
    return out


def graph_from_dict(d: dict, where: str = "generated graph") -> SlotGraph:
    """The point-free SlotGraph of a ``graph_dict``."""
    try:
        parts, slots = d["parts"], d["slots"]
        slot_part = np.array([s["part"] for s in slots], np.int64)
        return SlotGraph(
            part_centres=np.array([p["centre"] for p in parts], float).reshape(-1, 3),
            part_extents=np.array([p["extent"] for p in parts], float).reshape(-1, 3),
            part_labels=[p["label"] for p in parts],
            part_meshes=[None] * len(parts),
            part_sources=[(p["source"][0], int(p["source"][1])) for p in parts],
            slot_part=slot_part,
            slot_other=np.array([s["other_in_source"] for s in slots], np.int64),
            features=np.array([s["features"] for s in slots], np.float32).reshape(-1, 12),
            slot_points=[],
            slot_dists=[],
            contact_edges=np.array(d["contact_edges"], np.int64).reshape(-1, 2),
            part_edges=part_edges_for(slot_part),
            name=d.get("name", ""),
        )
    except (KeyError, TypeError, ValueError, IndexError) as exc:
        raise DataFormatError(f"{where} is not a generated slot graph ({type(exc).__name__}: {exc}).") from None


def write_json(data: dict, path) -> Path:
    with atomic_path(path, suffix=".json") as tmp:
        Path(tmp).write_text(json.dumps(data))
    return Path(path)


def read_generated(path) -> SlotGraph:
    """A generated slot graph written by ``write_generated`` (point-free)."""
    path = Path(path)
    return graph_from_dict(read_json(path, "generated graph ", error=DataFormatError), str(path))


def write_generated(
    shapes,
    out,
    category: str = "",
    gallery=None,
    gallery_title: str | None = None,
    provenance: dict | None = None,
    verdicts=None,
) -> dict:
    """Write each shape's JSON and (if assembled) .glb, atomically; returns the paths.

    ``provenance``: the run's record (``GenerationReport.provenance``: options, checkpoint, data),
    stored in every shape's JSON under ``"run"``.

    ``gallery``: a drawing function with ``spsm.viz.still.gallery``'s signature; when given, one
    ``gallery.png`` of the shapes is drawn too.  It is passed in (the command line passes it) so that
    generation never imports the picture layer.  Each shape is marked with its part and source counts and,
    given ``verdicts`` (one Root / Stab verdict per shape, ``spsm.workflows.demo.VERDICTS``' values), its verdict.
    """
    out = Path(out)
    files = {"graphs": [], "meshes": [], "gallery": None}
    for s in shapes:
        record = graph_dict(s, category)
        if provenance:
            record["run"] = provenance
        files["graphs"].append(str(write_json(record, out / f"{s.name}.json")))
        if s.assembled is not None:
            files["meshes"].append(str(s.assembled.export(out / f"{s.name}.glb")))
    if shapes and gallery is not None:
        import matplotlib.pyplot as plt

        items = [s.assembled if s.assembled is not None else s.graph for s in shapes]
        said = list(verdicts) if verdicts is not None else [None] * len(shapes)
        marks = [
            {"verdict": v, "parts": s.graph.num_parts, "sources": len({n for n, _ in s.graph.part_sources})}
            for s, v in zip(shapes, said)
        ]
        titles = [s.name for s in shapes]
        fig = gallery(items, ncols=4, titles=titles, path=out / "gallery.png", suptitle=gallery_title, marks=marks)
        plt.close(fig)
        files["gallery"] = str(out / "gallery.png")
    return files
