"""What a gallery marks on each shape: its Table 1 verdict (Sec. 7's Root and Stab tests) as a symbol and a
colour, its part count and its source count.

A mark is plain data (``shape_mark``), so that a run's record holds exactly what its picture draws and
a test reads the record, not pixels.  ``spsm.viz.still.gallery(..., marks=...)`` draws them.
"""

from __future__ import annotations

VERDICT_MARKS = {
    "stands": ("✓", "#2ca02c"),  # green: Stab holds
    "tips": ("⚠", "#ff7f0e"),  # orange: rooted, but falls over under gravity
    "drifts": ("~", "#bcbd22"),  # olive: slides rather than tips
    "not rooted": ("✗", "#d62728"),  # red: a part floats, unreachable from the ground
}
"""Verdict -> (symbol, colour); the verdicts are ``spsm.workflows.demo.VERDICTS``' values."""

UNTESTED = ("·", "#7f7f7f")
"""The mark of a shape whose Root and Stab were not tested (``spsm generate`` without ``--score``)."""


def shape_mark(verdict: str | None, parts: int, sources: int) -> dict:
    """The mark of one shape: ``verdict`` (None: not tested), its part and source-shape counts."""
    if verdict is not None and verdict not in VERDICT_MARKS:
        raise ValueError(f"unknown verdict {verdict!r}; one of {', '.join(VERDICT_MARKS)} or None.")
    symbol, colour = VERDICT_MARKS[verdict] if verdict is not None else UNTESTED
    return {
        "verdict": verdict,
        "symbol": symbol,
        "colour": colour,
        "parts": int(parts),
        "sources": int(sources),
    }


def graph_mark(graph, verdict: str | None = None) -> dict:
    """The mark of a generated slot graph: parts and distinct source shapes from ``graph.part_sources``."""
    return shape_mark(verdict, graph.num_parts, len({name for name, _ in graph.part_sources}))


def mark_caption(mark: dict) -> str:
    """The words beside the symbol: ``"stands · 9 parts from 4 shapes"``."""
    said = "not tested" if mark["verdict"] is None else mark["verdict"]
    shapes = "shape" if mark["sources"] == 1 else "shapes"
    return f"{said} · {mark['parts']} parts from {mark['sources']} {shapes}"
