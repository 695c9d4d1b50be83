"""Rows of Table 1 for generators: generate ``n`` shapes with a method, then score them (Sec. 7).

The methods are named sets of generation options (``spsm/generate/methods.py``).

Fool (Sec. 7) needs a real-vs-generated classifier per category.  Ours is trained here, on the
generated shapes being scored against as many shapes drawn from the category's train split (real);
Fool is then the share of the held-out *test* split it labels "generated", so no shape it is scored on
was seen in training.  ``held_out_real_row`` is the protocol's sanity check (not in the paper): the
"generated" shapes are train-split shapes the classifier is not shown as real, which no classifier can
tell from real ones, so a sound protocol gives it a Fool near 50.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from ..data.locate import data_dir, find
from ..data.toy import CATEGORIES
from ..data.toy_io import check_category, load_toy
from ..errors import SpsmError
from ..generate.methods import METHODS, method_options  # noqa: F401  (METHODS: benchmarks/table.py reads it here)
from .classifiers import PointNetConfig, train_realism_classifiers
from .splits import check_scoring_splits
from .table import evaluate_shapes

REALISM = PointNetConfig(steps=200)
"""Not in the paper: each real-vs-generated PointNet trains for 200 optimisation steps of 32 clouds, however
many shapes the row has (10 epochs were 20 steps on 32 shapes, after which it gave every test shape one answer)."""

REALISM_CLASSIFIERS = 3
"""Not in the paper: Fool is the mean over this many realism PointNets of successive seeds (each draws its own
real shapes); one classifier's Fool on the held-out-real row lies anywhere from 30 to 80."""

REALISM_BALANCE = "counts"
"""Not in the paper: the real-vs-generated PointNet sees as many real shapes as generated ones
(``train_realism_classifier``'s ``balance``); with every real shape and loss weights it calls even the
dataset shapes of ``held_out_real_row`` real (Fool 0-29 on 64 shapes, against 47-74 with equal counts)."""


def evaluate_method(
    category: str,
    method: str = "ours",
    n: int = 50,
    seed: int = 0,
    model=None,
    fool: bool = True,
    progress: bool = False,
    balance: str = REALISM_BALANCE,
    options: dict | None = None,
    max_attempts: int | None = None,
    details: bool = False,
    report_out: list | None = None,
) -> dict:
    """Generate ``n`` shapes of ``category`` with ``method`` and return their Table 1 row.

    ``options``: ``GenerationOptions`` fields set on top of the method's (``nll_margin=30``, ...).
    The row has ``root, stab, fool, fd, parts, novel`` (0-100 where a share) and the generation
    figures ``attempts``, ``accepted``, ``rejected`` (reason -> count), ``generate_s``, and ``run``:
    the options, checkpoint and data used (``generate/provenance.py``).  ``details`` as ``evaluate_shapes``
    takes it; ``report_out``: a list the ``GenerationReport`` is appended to (for the run's files).
    """
    from ..generate.model import load_pretrained

    check_category(category)
    fields = {**method_options(method), **(options or {})}
    model = load_pretrained(category) if model is None else model
    check_scoring_splits(category, model.data, fd=True, fool=fool)  # before the minutes of generation
    t0 = time.perf_counter()
    report = model.run(n, seed, progress=progress, max_attempts=max_attempts, **fields)
    generate_s = time.perf_counter() - t0
    if report_out is not None:
        report_out.append(report)
    if not report.shapes:
        raise SpsmError(f"{category} / {method}: no attempt was accepted in {report.attempts}; nothing to score.")
    row = score_report(report, fd=True, fool=fool, progress=progress, balance=balance, details=details)
    run = row.pop("run")  # last in the row, after the generation figures
    return {
        **row,
        "method": method,
        "how_decoys": run["options"]["how_decoys"],
        "attempts": report.attempts,
        "accepted": report.accepted,
        "rejected": report.rejected,
        "generate_s": generate_s,
        "run": run,
    }


def score_report(
    report,
    fd: bool = False,
    fool: bool = False,
    progress: bool = False,
    balance: str = REALISM_BALANCE,
    details: bool = False,
) -> dict:
    """Table 1's columns for the shapes of a ``GenerationReport`` (``model.run``), against its own data.

    Root, Stab (each with its 95 % interval), Parts, Novel and multi-source always; ``fd=True`` adds FD
    (the shipped category PointNet's features: the toy four only) and ``fool=True`` Fool (trains
    ``REALISM_CLASSIFIERS`` realism PointNets on the data's train split against these shapes: minutes).
    Novelty and the FD / Fool references are the report's own data folder's splits.  ``networks`` names the
    PointNets behind FD (file and SHA-256) and Fool (trained here: their settings); ``details`` as
    ``evaluate_shapes`` takes it.

    ``report`` may also be a run's record (a row with its ``run``, as ``spsm evaluate --json`` prints it or a
    run's ``run.json``): the run is made again from what the record says and scored as the record was.
    """
    from ..slots.cache import toy_graphs

    if isinstance(report, dict):
        from ..generate.from_record import report_from_record, scored_as

        fd, fool = scored_as(report)
        report = report_from_record(report, progress=progress)
    run = report.provenance
    category, data = run["category"], _data_folder(run)
    if not report.shapes:
        raise SpsmError(f"{category}: the report holds no shapes to score.")
    if any(s.assembled is None for s in report.shapes):
        raise SpsmError("scoring needs assembled shapes (Root and Stab test their meshes); run with assemble=True.")
    realism = None
    if fool and len(report.shapes) > 1:
        realism = train_realism_classifiers(
            load_toy(category, "train", root=data), report.shapes, REALISM, REALISM_CLASSIFIERS, progress, balance
        )
    reference = None if data is None else load_toy(category, "test", root=data)
    row = evaluate_shapes(
        category,
        report.shapes,
        reference=reference,
        training=toy_graphs(category, "train", root=data),
        realism=realism,
        seed=run["seed"],
        progress=progress,
        fd=fd and category in CATEGORIES,
        details=details,
    )
    row["networks"] = networks_record(row["fd"] is not None, realism is not None, balance)
    return {**row, "run": run}


def networks_record(fd: bool, fool: bool, balance: str = REALISM_BALANCE) -> dict:
    """Which PointNets gave FD (the category classifier's file and SHA-256) and Fool (trained in the run)."""
    from ..generate.provenance import file_sha256
    from .classifiers import CATEGORY_CHECKPOINT

    fd_file = find(CATEGORY_CHECKPOINT, what="category classifier") if fd else None
    return {
        "fd": None if fd_file is None else {"path": str(fd_file.resolve()), "sha256": file_sha256(fd_file)},
        "fool": None
        if not fool
        else {
            "trained": "in this run, on the data's train split against the scored shapes",
            "classifiers": REALISM_CLASSIFIERS,
            "config": REALISM.to_dict(),
            "balance": balance,
        },
    }


def _data_folder(run: dict):
    """The data folder a run read, or None when it is the one the defaults read (whose shipped test graphs
    then serve as they are)."""
    folder = Path(run["data"]["folder"])
    return None if folder == data_dir()[0].resolve() else folder


def held_out_real_row(
    category: str,
    n: int = 50,
    seed: int = 0,
    balance: str = REALISM_BALANCE,
    progress: bool = False,
    config: PointNetConfig = REALISM,
    classifiers: int = REALISM_CLASSIFIERS,
):
    """The Table 1 row of ``n`` dataset shapes scored as if generated: Fool's sanity check.

    ``2n`` distinct train-split shapes are drawn: the first ``n`` play the generated shapes, the realism
    PointNet is trained on them against the other ``n`` (and, with ``balance="weights"``, every other
    train shape) exactly as for a method's row, and Fool is read on the test split.  No classifier can tell
    the two halves apart, so a sound protocol gives this row about 50.  ``config`` and ``classifiers``: the
    realism PointNets' settings and how many Fool averages (default ``REALISM``, ``REALISM_CLASSIFIERS``, as
    every method's row).
    """
    check_category(category)
    train = load_toy(category, "train")
    if not 2 <= n <= len(train) // 2:
        raise SpsmError(
            f"held-out real row: n must lie in [2, {len(train) // 2}] (half the {category} train split); got {n}."
        )
    order = np.random.default_rng(seed).permutation(len(train))
    picked = [train[k] for k in np.sort(order[:n])]
    others = [train[k] for k in np.sort(order[n:] if balance == "weights" else order[n : 2 * n])]
    realism = train_realism_classifiers(others, picked, config, classifiers, progress, balance)
    row = evaluate_shapes(category, picked, realism=realism, seed=seed, progress=progress)
    return {**row, "method": "held-out-real"}
