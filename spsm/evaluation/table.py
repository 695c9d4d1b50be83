"""One row of Table 1 (Sec. 7): Root, Stab, Fool, FD, Parts and novelty for a set of shapes.

``evaluate_shapes`` is what ``spsm evaluate`` will call on generated shapes; ``ground_truth_row``
is the reference row, the toy test split itself.  Shares are percentages (0-100).
"""

from __future__ import annotations

import time
from collections import Counter

import numpy as np

from ..data.toy_io import check_category, load_toy
from .classifiers import Classifier, load_category_classifier
from .frechet import frechet_distance
from .intervals import share_interval
from .novelty import multi_source, novelty
from .root import RootConfig, root_check
from .shapes import as_eval_shapes
from .stability import StabilityConfig, stability_checks

KEYS = ("root", "stab", "fool", "fd", "parts", "novel")
SHARES = ("root", "stab", "fool", "novel")  # the columns that are shares of shapes, with a 95 % interval


def _training_graphs(category: str):
    from ..slots.cache import toy_graphs

    return toy_graphs(category, "train")


def _test_split(category: str):
    """The toy test shapes with their shipped slot graphs (re-extracted where none is shipped)."""
    from ..slots.cache import toy_graphs

    shapes = load_toy(category, "test")
    by_name = {g.name: g for g in toy_graphs(category, "test")}
    return as_eval_shapes(shapes, [by_name.get(s.name) for s in shapes])


def evaluate_shapes(
    category: str,
    shapes,
    *,
    reference=None,
    training=None,
    classifier: Classifier | None = None,
    realism: Classifier | list[Classifier] | None = None,
    fool_shapes=None,
    root: RootConfig = RootConfig(),
    stability: StabilityConfig = StabilityConfig(),
    seed: int = 0,
    progress: bool = False,
    fd: bool = True,
    details: bool = False,
) -> dict:
    """The Table 1 row of ``shapes`` (generated or dataset shapes of ``category``).

    - ``reference``: the dataset shapes FD compares against (default: the category's toy test split);
    - ``training``: the structures novelty compares against (default: the shipped train-split graphs);
    - ``classifier``: the category PointNet whose features FD reads (default: the shipped one);
    - ``realism``: a real-vs-generated classifier of this category (``train_realism_classifier``),
      trained on other generated shapes than these, or a list of them (``train_realism_classifiers``:
      ``fool`` is then their mean, ``fool_by_classifier`` each one's); without one ``fool`` is None;
    - ``fool_shapes``: the held-out dataset shapes Fool classifies (default: ``reference``);
    - ``fd=False``: no Frechet distance (``fd`` is None; nor is the category PointNet loaded);
    - ``details=True``: also ``per_shape`` (each shape's name, sources, parts, Root, Stab and its failure) and,
      with FD, ``fd_sets``: each scored shape's features and the reference set's feature mean and covariance, what
      a bootstrap of FD over the shapes needs (``spsm.evaluation.compare``).

    Returns ``root, stab, fool, fd, parts, novel`` plus ``multi_source`` (% using parts of two or more
    source shapes), ``shapes``, ``stab_failures`` (reason -> count), ``seconds`` and ``intervals``: the
    95 % Wilson interval ``[low, high]`` of each share (Fool's over the shapes it classifies, pooled over
    the classifiers: it covers the test shapes' draw, not the spread between classifiers).
    """
    check_category(category)
    start = time.perf_counter()
    items = as_eval_shapes(shapes)
    needs_reference = (fd and len(items) > 1) or (realism is not None and fool_shapes is None)
    ref = None if not needs_reference else _test_split(category) if reference is None else as_eval_shapes(reference)
    roots = [root_check(s.meshes, root) for s in items]
    stabs = stability_checks(items, stability, root, rooted=[r.rooted for r in roots], progress=progress)
    if fd and len(items) > 1:
        classifier = load_category_classifier() if classifier is None else classifier
        features, ref_features = classifier.features(items, seed), classifier.features(ref, seed)
        fd = frechet_distance(features, ref_features)
    else:
        fd = features = None
    fool, fooled = None, ref if fool_shapes is None else as_eval_shapes(fool_shapes)
    judges = [realism] if isinstance(realism, Classifier) else list(realism or [])  # one classifier, or several
    fools = [judge.fool(fooled, seed) for judge in judges]
    if fools:
        fool = float(np.mean(fools))
    failures = Counter(s.reason for s in stabs if not s.stable)
    row = {
        "root": 100.0 * float(np.mean([r.rooted for r in roots])),
        "stab": 100.0 * float(np.mean([s.stable for s in stabs])),
        "fool": fool,
        "fd": fd,
        "parts": float(np.mean([s.num_parts for s in items])),
        "novel": novelty(items, _training_graphs(category) if training is None else training),
        "multi_source": multi_source(items),
        "shapes": len(items),
        "stab_failures": dict(sorted(failures.items())),
        "seconds": round(time.perf_counter() - start, 1),
    }
    if len(fools) > 1:
        row["fool_by_classifier"] = fools
    # Fool's share is over the held-out shapes, pooled over the classifiers; every other over the scored shapes
    trials = {"fool": len(fooled) * max(len(fools), 1)} if fooled is not None else {}
    row["intervals"] = {
        k: list(share_interval(row[k], trials.get(k, len(items)))) for k in SHARES if row[k] is not None
    }
    row["trials"] = {k: trials.get(k, len(items)) for k in SHARES if row[k] is not None}
    if details:
        row["per_shape"] = [
            {
                "name": s.name,
                "sources": sorted({src for src, _ in s.sources or ()}),
                "parts": s.num_parts,
                "root": bool(r.rooted),
                "stab": bool(st.stable),
                "failure": None if st.stable else st.reason,
            }
            for s, r, st in zip(items, roots, stabs)
        ]
        if features is not None:
            row["fd_sets"] = {
                "features": features.tolist(),
                "reference_mean": ref_features.mean(0).tolist(),
                "reference_cov": np.atleast_2d(np.cov(ref_features, rowvar=False)).tolist(),
            }
    return row


def ground_truth_row(
    category: str, *, classifier: Classifier | None = None, seed: int = 0, progress: bool = False
) -> dict:
    """The reference row: the toy test split scored like generated shapes.

    Differences from ``evaluate_shapes`` on the same shapes: ``fd`` is FD(val split, test split), the
    floor that sampling alone gives (FD of the test split against itself is 0); ``fool`` is None
    (as in the paper); ``root_floor_y0`` adds Root with the floor fixed at the toy data's y = 0
    instead of each shape's lowest point (hanging lamps float above it).
    """
    check_category(category)
    classifier = load_category_classifier() if classifier is None else classifier
    test = _test_split(category)
    row = evaluate_shapes(category, test, reference=test, classifier=classifier, seed=seed, progress=progress)
    val = as_eval_shapes(load_toy(category, "val"))
    row["fd"] = frechet_distance(classifier.features(val, seed), classifier.features(test, seed))
    row["root_floor_y0"] = 100.0 * float(np.mean([root_check(s.meshes, ground=0.0).rooted for s in test]))
    return row


def rounded(row: dict, digits: int = 1) -> dict:
    """The row with its floats rounded (its intervals' bounds too), for printing and JSON."""

    def r(v):
        if isinstance(v, float):
            return round(v, digits)
        if isinstance(v, dict):
            return {k: r(x) for k, x in v.items()}
        if isinstance(v, list):
            return [r(x) for x in v]
        return v

    return {k: r(v) for k, v in row.items()}


def cell(row: dict, key: str) -> str:
    """One Table 1 cell: the value, and for a share its 95 % interval when the row has one."""
    value = row.get(key)
    if value is None:
        return "-"
    bounds = row.get("intervals", {}).get(key)
    return f"{value:.1f}" if bounds is None else f"{value:.1f} ({bounds[0]:.0f}–{bounds[1]:.0f})"


def markdown_table(rows: dict) -> str:
    """{(category, method): row} as a Markdown table in the paper's column order; a share's cell holds its
    95 % interval in parentheses when the row has one."""
    lines = [
        "| Category | Method | Root ↑ | Stab ↑ | Fool ↑ | FD ↓ | Parts | Novel (not in the paper) |",
        "| --- | --- | --- | --- | --- | --- | --- | --- |",
    ]
    for (category, method), row in rows.items():
        cells = [cell(row, k) for k in KEYS]
        lines.append(f"| {category} | {method} | " + " | ".join(cells) + " |")
    return "\n".join(lines)
