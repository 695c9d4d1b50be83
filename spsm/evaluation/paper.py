"""The paper's Table 1 (Sec. 7), copied from ``spsm-paper.tex`` (``\\label{tab:quality}``), to show beside ours.

The paper measures PartNet shapes; ours are the toy data, so only the *pattern* (ours vs. ablations vs.
ground truth) is comparable, not the numbers themselves.  ``None`` is the paper's "-" (not reported).
The paper has no Novel column and no random-retrieval row.
"""

from __future__ import annotations

PAPER_COLUMNS = ("root", "stab", "fool", "fd", "parts")

# (category, method, Root, Stab, Fool, FD, Parts) in the paper's row order.
_ROWS = [
    ("chair", "Ours", 98.1, 70.1, 6.4, 61.1, 7.8),
    ("chair", "ComplementMe", 90.2, 41.1, 6.6, 83.0, 5.7),
    ("chair", "StructureNet", 81.0, 61.3, 4.0, 37.5, 12.1),
    ("chair", "Oracle", 94.5, 83.4, 25.8, 13.3, None),
    ("chair", "ComplementMe (w/sym)", 88.3, 79.1, 21.9, 21.6, 4.3),
    ("chair", "Ground Truth", 100.0, 100.0, None, None, 11.1),
    ("chair", "Ours (no symmetry)", 98.2, 68.0, 8.1, 58.9, 7.8),
    ("chair", "Ours (no duplicate)", 97.5, 67.4, 13.8, 61.2, 7.7),
    ("table", "Ours", 98.2, 82.8, 10.6, 61.6, 6.8),
    ("table", "ComplementMe", 90.2, 62.0, 7.7, 93.5, 4.7),
    ("table", "StructureNet", 82.8, 78.5, 2.3, 85.2, 7.8),
    ("table", "ComplementMe (w/sym)", 87.1, 84.0, 35.8, 18.7, 3.3),
    ("table", "Ground Truth", 100.0, 100.0, None, None, 9.3),
    ("storage", "Ours", 99.4, 90.8, 15.5, 42.6, 6.9),
    ("storage", "ComplementMe", 91.4, 72.4, 8.9, 89.8, 3.4),
    ("storage", "StructureNet", 89.6, 82.2, 6.8, 105.5, 8.3),
    ("storage", "ComplementMe (w/sym)", 85.3, 70.6, 11.5, 71.4, 3.3),
    ("storage", "Ground Truth", 100.0, 99.4, None, None, 13.6),
    ("lamp", "Ours", 89.6, None, 21.5, 42.4, 3.4),
    ("lamp", "ComplementMe", 62.0, None, 35.8, 26.0, 3.4),
    ("lamp", "Ground Truth", 92.6, None, None, None, 4.2),
]

PAPER_TABLE1: dict[str, dict[str, dict]] = {}
"""category -> the paper's method name -> {root, stab, fool, fd, parts} (None where the paper has "-")."""
for _c, _m, *_v in _ROWS:
    PAPER_TABLE1.setdefault(_c, {})[_m] = dict(zip(PAPER_COLUMNS, _v))

PAPER_NAME = {
    "ours": "Ours",
    "no-symmetry": "Ours (no symmetry)",
    "no-duplicate": "Ours (no duplicate)",
    "ground-truth": "Ground Truth",
}
"""Our method keys -> the paper's row names (the paper has no random-retrieval row)."""


def paper_row(category: str, method: str) -> dict | None:
    """The paper's Table 1 row for our method key (``ours``, ``no-symmetry``, ...), or None if it has none."""
    name = PAPER_NAME.get(method, method)
    return PAPER_TABLE1.get(category, {}).get(name)


def paper_markdown(categories=None) -> str:
    """The paper's Table 1 as Markdown (all its rows, including the baselines we do not run)."""
    lines = [
        "| Category | Method | Root ↑ | Stab ↑ | Fool ↑ | FD ↓ | Parts |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]
    for category, rows in PAPER_TABLE1.items():
        if categories is not None and category not in categories:
            continue
        for method, row in rows.items():
            cells = ["-" if row[k] is None else f"{row[k]:.1f}" for k in PAPER_COLUMNS]
            lines.append(f"| {category} | {method} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


def side_by_side_markdown(results: dict) -> str:
    """Ours (toy data) beside the paper's (PartNet) for each row both have: ``toy / paper`` per cell.

    ``results``: category -> method key -> row (as ``benchmarks/results/table.json``).
    """
    lines = [
        "| Category | Method | Root ↑ | Stab ↑ | Fool ↑ | FD ↓ | Parts |",
        "| --- | --- | --- | --- | --- | --- | --- |",
    ]

    def cell(v):
        return "-" if v is None else f"{v:.1f}"

    for category, methods in results.items():
        for method, row in methods.items():
            paper = paper_row(category, method)
            if paper is None or "missing" in row:
                continue
            cells = [f"{cell(row.get(k))} / {cell(paper[k])}" for k in PAPER_COLUMNS]
            lines.append(f"| {category} | {PAPER_NAME[method]} | " + " | ".join(cells) + " |")
    return "\n".join(lines)


PAPER_TABLE2: dict[str, dict[str, float]] = {
    "chair": {"attach_acc": 96.70, "avg_rank": 99.05, "edge_acc": 94.79},
    "table": {"attach_acc": 92.32, "avg_rank": 99.14, "edge_acc": 92.82},
    "storage": {"attach_acc": 87.46, "avg_rank": 99.08, "edge_acc": 85.38},
    "lamp": {"attach_acc": 98.87, "avg_rank": 91.36, "edge_acc": 91.89},
}
"""The paper's Table 2 (Sec. 7, ``\\label{tab:component_ablation}``): each module alone, per category."""
