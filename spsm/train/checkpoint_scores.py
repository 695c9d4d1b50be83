"""The Sec. 7 module metrics of trained modules and of a checkpoint, on the protocol's test steps."""

from __future__ import annotations

from pathlib import Path

from ..metrics.edge_symmetry import symmetric_edge_scores
from ..metrics.modules import predicted_edges
from ..metrics.protocol import EVAL_SEED, EVAL_STEPS, test_steps
from ..nn.checkpoint import load_checkpoint
from ..nn.checkpoint_path import checkpoint_path
from ..nn.modules_io import load_modules
from ..slots.cache import toy_graphs
from .loop import METRIC, bank_of, score_module
from .recipes import module_chains, recipe_runs


def module_metrics(modules: dict, graphs, n: int = EVAL_STEPS, seed: int = EVAL_SEED) -> dict:
    """Sec. 7 module metrics (0-100, full precision: tables round them) of ``modules`` on the protocol's test
    steps of ``graphs``."""
    steps = test_steps(graphs, n, seed)
    bank = bank_of(graphs) if "what" in modules else None
    return {METRIC[name]: score_module(name, m, steps, bank) for name, m in modules.items()}


def recipe_of_file(category: str, path) -> dict | str:
    """The recipe of a checkpoint that stores none: the shipped file's runs (``spsm.train.recipes.SHIPPED``,
    written down before checkpoints stored them), else "not recorded"."""
    if Path(path).resolve() != checkpoint_path(category, None).resolve():
        return "not recorded in this checkpoint"
    chains = module_chains(recipe_runs("shipped", category))
    return {
        n: {"recipe": "shipped", "runs": [r.command(category) for r in runs], "stored": "not in the file"}
        for n, runs in chains.items()
    }


TRAINED = Path("out/checkpoints")
"""Where ``spsm train`` writes by default; ``evaluate_checkpoint`` prefers it to the shipped checkpoints."""


def evaluate_checkpoint(
    category: str,
    checkpoints=None,
    eval_steps: int = EVAL_STEPS,
    seed: int = EVAL_SEED,
    data=None,
    device="cpu",
    how_decoys: int = 0,
) -> dict:
    """Module metrics of a category's checkpoint on the protocol's test steps, and which checkpoint it was.

    ``checkpoints``: a folder (``spsm.nn.checkpoint_path`` rule); by default ``out/checkpoints`` if it
    holds this category (what ``spsm train`` wrote), else the shipped checkpoints.  Beside ``edge_acc``:
    ``edge_acc_lookalike`` (a look-alike step's answer counted as right) and ``edge_ceiling`` (no model's
    exact Edge Acc averages above it), both not in the paper (``spsm.metrics.edge_symmetry``); and the
    checkpoint's ``recipe`` (how each module was trained, when the file records it).  ``how_decoys``: the
    how module sees that many unattached slots highlighted beside V_target (not in the paper,
    ``spsm.nn.how_decoys``); its three edge figures are then of those inputs.
    """
    if checkpoints is None and (TRAINED / category / "modules.pt").exists():
        checkpoints = TRAINED
    path = checkpoint_path(category, checkpoints)
    modules, _, _ = load_modules(path, device=device, category=category)
    test = toy_graphs(category, "test", root=data)
    # the how module is scored once, below: its exact Edge Acc comes with the look-alike figures
    metrics = module_metrics({k: m for k, m in modules.items() if k != "how"}, test, eval_steps, seed)
    if "how" in modules:
        steps = test_steps(test, eval_steps, seed)
        scores = symmetric_edge_scores(steps, predicted_edges(modules["how"], steps, how_decoys), digits=None)
        metrics["edge_acc"] = scores["edge_acc"]
        metrics["how_decoys"] = how_decoys
        metrics["edge_acc_lookalike"] = scores["edge_acc_up_to_twins"]
        metrics["edge_ceiling"] = scores["exact_ceiling"]
    recipe = load_checkpoint(path).get("extra", {}).get("recipe") or recipe_of_file(category, path)
    missing = [n for n in ("where", "what", "how") if n not in modules]
    return {
        **metrics,
        # a file written by `spsm train --module what` holds that module alone: say so, not only by absence
        "missing_modules": missing,
        "note": None
        if not missing
        else f"{path} holds no {', '.join(missing)} module; merge one in with `spsm train --update`.",
        "checkpoint": str(path),
        "checkpoints": "shipped" if checkpoints is None else str(checkpoints),
        "recipe": recipe,
    }
