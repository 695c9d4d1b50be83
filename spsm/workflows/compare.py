"""``spsm compare``: scored runs side by side, each figure's difference from the first run with its 95 % interval.

A run is a folder or its ``run.json`` (``manifest.py``; every variant of a sweep becomes a column), or a JSON
file ``spsm evaluate --json`` printed (one row, or one per category).  Differences are of each run against the
first, per category: Newcombe's interval for a share, a bootstrap over shapes for FD, Welch's for Parts
(``spsm.evaluation.differences``); the bootstrap needs the per-shape features that only ``run.json`` keeps.
"""

from __future__ import annotations

import csv
import io
from pathlib import Path

from ..data.atomic import read_json
from ..errors import SpsmError
from .manifest import MANIFEST, read_manifest

FIGURES = ("root", "stab", "fool", "fd", "parts", "novel")
NAMES = {"root": "Root", "stab": "Stab", "fool": "Fool", "fd": "FD", "parts": "Parts", "novel": "Novel"}
FORMATS = ("markdown", "csv")


def _is_row(obj) -> bool:
    return isinstance(obj, dict) and "root" in obj and "stab" in obj


def read_runs(path) -> list[tuple[str, dict]]:
    """[(label, {category: row})] of one file or folder: one entry per variant of a run."""
    path = Path(path)
    if path.is_dir() or path.name == MANIFEST:
        manifest = read_manifest(path)
        stem = (path if path.is_dir() else path.parent).name
        variants = [v for v in manifest["record"].get("variants", []) if v["rows"]]
        if not variants:
            raise SpsmError(f"{path}: the run ({manifest['command']}) holds no scored rows; score it with --score.")
        return [(f"{stem} {v['label']}".strip(), v["rows"]) for v in variants]
    data = read_json(path)
    if _is_row(data):
        return [(path.stem, {data.get("run", {}).get("category", data.get("category", "?")): data})]
    if isinstance(data, dict) and data and all(_is_row(v) for v in data.values()):
        return [(path.stem, data)]
    raise SpsmError(f"{path} is neither a run folder, its run.json, nor a row spsm evaluate --json printed.")


def _value(row: dict, key: str) -> str:
    value = row.get(key)
    if value is None:
        return "-"
    bounds = row.get("intervals", {}).get(key)
    return f"{value:.1f}" if bounds is None else f"{value:.1f} ({bounds[0]:.1f} to {bounds[1]:.1f})"


def _difference(d: dict | None) -> str:
    if d is None:
        return "-"
    if d["interval"] is None:
        return f"{d['value']:+.1f} (no interval: {d['how']})"
    low, high = d["interval"]
    return f"{d['value']:+.1f} ({low:+.1f} to {high:+.1f})"


def compare_runs(paths, fmt: str = "markdown") -> dict:
    """The runs of ``paths`` side by side: {"table": text, "runs": labels, "differences": {...}} (full precision)."""
    if fmt not in FORMATS:
        raise SpsmError(f"--format must be one of {', '.join(FORMATS)}, got {fmt!r}.")
    if not paths:
        raise SpsmError("spsm compare needs two or more runs to compare (run folders, run.json or JSON rows).")
    columns = [c for p in paths for c in read_runs(p)]
    if len(columns) < 2:
        raise SpsmError(f"spsm compare needs two or more runs to compare; {paths[0]} holds one.")
    labels = [label for label, _ in columns]
    if len(set(labels)) != len(labels):
        columns = [(f"{k + 1}: {label}", rows) for k, (label, rows) in enumerate(columns)]
    table, differences = rows_table(columns, fmt)
    return {"table": table, "runs": [label for label, _ in columns], "differences": differences}


def rows_table(columns: list[tuple[str, dict]], fmt: str = "markdown") -> tuple[str, dict]:
    """(table, differences) of scored columns [(label, {category: row})], each against the first, for the
    categories every column has."""
    from ..evaluation.differences import difference

    labels = [label or "run" for label, _ in columns]
    categories = [c for c in columns[0][1] if all(c in rows for _, rows in columns[1:])]
    if not categories:
        raise SpsmError(f"the runs share no category ({labels[0]} has {', '.join(columns[0][1])}).")
    header = ["category", "figure", *labels, *(f"{label} − {labels[0]}" for label in labels[1:])]
    lines, differences = [], {}
    for category in categories:
        for key in FIGURES:
            rows = [rows[category] for _, rows in columns]
            diffs = [difference(row, rows[0], key) for row in rows[1:]]
            differences.setdefault(category, {})[key] = dict(zip(labels[1:], diffs))
            lines.append([category, NAMES[key], *(_value(r, key) for r in rows), *map(_difference, diffs)])
    return _format(header, lines, fmt), differences


def _format(header: list[str], lines: list[list[str]], fmt: str) -> str:
    if fmt == "csv":
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        writer.writerow(header)
        writer.writerows(lines)
        return buffer.getvalue().rstrip("\n")
    out = ["| " + " | ".join(header) + " |", "| " + " | ".join("---" for _ in header) + " |"]
    out += ["| " + " | ".join(line) + " |" for line in lines]
    return "\n".join(out)
