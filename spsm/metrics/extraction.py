"""How well slot-graph extraction recovers the toy ground truth.

Pooled over a split: a detected symmetry group counts as correct only when a true group has the
same kind and exactly the same parts; a contact pair is compared after adjacency pruning.  A
rejected shape contributes nothing detected and all of its truth as missed.  Shapes without
ground truth (real data) count as shapes and rejections only; with none scored, the four ratios
are None.
"""

from __future__ import annotations

import time
from collections import Counter
from dataclasses import dataclass, field

from tqdm.auto import tqdm

from ..config import ExtractionConfig
from ..errors import ShapeRejected
from ..slots.extract import extract_slot_graph


def _ratio(hit: int, total: int) -> float:
    return 1.0 if total == 0 else hit / total


@dataclass
class ExtractionScore:
    shapes: int = 0
    scored: int = 0  # shapes with ground truth
    parts: int = 0
    sym_true: int = 0
    sym_found: int = 0
    sym_hit: int = 0
    adj_true: int = 0
    adj_found: int = 0
    adj_hit: int = 0
    seconds: float = 0.0
    rejected: Counter = field(default_factory=Counter)
    misses: list = field(default_factory=list)  # (shape name, what differs)

    def add(self, shape, graph) -> None:
        truth = shape.truth
        self.shapes += 1
        self.parts += shape.num_parts
        if truth is None:
            return
        self.scored += 1
        true_groups = set(truth.symmetry_groups)
        true_contacts = set(truth.contacts)
        found_groups = set(graph.symmetry_groups) if graph else set()
        found_contacts = set(graph.contacts) if graph else set()
        self.sym_true += len(true_groups)
        self.sym_found += len(found_groups)
        self.sym_hit += len(true_groups & found_groups)
        self.adj_true += len(true_contacts)
        self.adj_found += len(found_contacts)
        self.adj_hit += len(true_contacts & found_contacts)
        if graph is not None and (true_groups != found_groups or true_contacts != found_contacts):
            self.misses.append(
                (
                    shape.name,
                    {
                        "missing_contacts": sorted(true_contacts - found_contacts),
                        "extra_contacts": sorted(found_contacts - true_contacts),
                        "missing_groups": sorted(true_groups - found_groups),
                        "extra_groups": sorted(found_groups - true_groups),
                    },
                )
            )

    def summary(self) -> dict:
        """The JSON object ``spsm data`` prints for one category."""

        def score(hit, total):
            return round(_ratio(hit, total), 4) if self.scored else None

        return {
            "shapes": self.shapes,
            "parts_mean": round(self.parts / max(self.shapes, 1), 3),
            "symmetry_precision": score(self.sym_hit, self.sym_found),
            "symmetry_recall": score(self.sym_hit, self.sym_true),
            "adjacency_precision": score(self.adj_hit, self.adj_found),
            "adjacency_recall": score(self.adj_hit, self.adj_true),
            "rejected": dict(sorted(self.rejected.items())),
            "seconds": round(self.seconds, 2),
        }


def score_extraction(
    shapes, config: ExtractionConfig | None = None, progress: bool = True, desc: str = "extracting"
) -> ExtractionScore:
    """Extract every shape's slot graph and compare it with the shape's ground truth (if it has one)."""
    score = ExtractionScore()
    start = time.perf_counter()
    for shape in tqdm(shapes, desc=desc, disable=not progress, leave=False):
        try:
            graph = extract_slot_graph(shape, config)
        except ShapeRejected as exc:
            score.rejected[exc.reason] += 1
            graph = None
        score.add(shape, graph)
    score.seconds = time.perf_counter() - start
    return score
