"""Slot graphs of a whole toy split, with rejections counted by reason (supp. A filters)."""

from __future__ import annotations

from collections import Counter

from tqdm.auto import tqdm

from ..config import ExtractionConfig
from ..data.toy_io import load_toy
from ..errors import ShapeRejected
from .extract import extract_slot_graph


def extract_shapes(shapes, config: ExtractionConfig | None = None, progress: bool = True, desc: str = "slot graphs"):
    """(graphs, shapes kept, rejections by reason) for a list of shapes."""
    graphs, kept, rejected = [], [], Counter()
    for shape in tqdm(shapes, desc=desc, disable=not progress, leave=False):
        try:
            graphs.append(extract_slot_graph(shape, config))
            kept.append(shape)
        except ShapeRejected as exc:
            rejected[exc.reason] += 1
    return graphs, kept, dict(rejected)


def extract_split(
    category: str,
    split: str,
    config: ExtractionConfig | None = None,
    progress: bool = True,
    limit: int | None = None,
    root=None,
):
    """Slot graphs of one toy split: (graphs, shapes kept, rejections by reason)."""
    shapes = load_toy(category, split, root=root)[:limit]
    return extract_shapes(shapes, config, progress, desc=f"{category}/{split} slot graphs")
