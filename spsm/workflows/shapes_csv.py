"""``shapes.csv`` of a scored run: every accepted shape with its verdicts, every rejected attempt with its reason.

Columns: ``name`` (a shape's name, or ``attempt-K`` for rejected attempt K), ``seed``, ``sources`` (the source
shapes its parts came from, ``;``-separated; a rejected attempt: its start part's shape), ``parts``, ``root`` and
``stab`` (1 / 0; empty for a rejected attempt), ``failure`` (why Stab failed: not-rooted, tipped, drifted),
``rejection`` (the rule or test that ended a rejected attempt, as ``GenerationReport.rejected`` counts them).
"""

from __future__ import annotations

import csv
from pathlib import Path

from ..data.atomic import atomic_path

COLUMNS = ("name", "seed", "sources", "parts", "root", "stab", "failure", "rejection")


def shape_rows(row: dict, report, seed: int) -> list[dict]:
    """The CSV rows of one scored run: ``row`` from ``score_report(details=True)``, its ``GenerationReport``."""
    rows = [
        {
            "name": s["name"],
            "seed": seed,
            "sources": ";".join(s["sources"]),
            "parts": s["parts"],
            "root": int(s["root"]),
            "stab": int(s["stab"]),
            "failure": s["failure"] or "",
            "rejection": "",
        }
        for s in row["per_shape"]
    ]
    for trace in report.rejected_traces:
        rows.append(
            {
                "name": f"attempt-{trace.attempt}",
                "seed": seed,
                "sources": trace.start_source[0] if trace.start_source else "",
                "parts": trace.num_parts,
                "root": "",
                "stab": "",
                "failure": "",
                "rejection": trace.end,
            }
        )
    return rows


def write_shapes_csv(path, rows: list[dict]) -> Path:
    """Write the rows (``shape_rows``) to ``path`` atomically."""
    path = Path(path)
    with atomic_path(path, suffix=".csv") as tmp, open(tmp, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=COLUMNS)
        writer.writeheader()
        writer.writerows(rows)
    return path


def read_shapes_csv(path) -> list[dict]:
    with open(path, newline="") as f:
        return list(csv.DictReader(f))
