"""A category's training run as ``spsm train`` does it, and the module metrics of a checkpoint.

``train_category`` trains the named modules, merges them into an existing checkpoint when asked
(``update``: fresh weights, ``resume``: continued weights), rounds the weights to fp16 as the file
stores them, scores the Sec. 7 module metrics on the protocol's test steps and writes the checkpoint
and the loss curves.  ``evaluate_checkpoint`` scores a checkpoint on the same steps.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import SpsmError, UnknownNameError
from ..metrics.protocol import EVAL_SEED, EVAL_STEPS, test_steps
from ..nn.build import MODULES
from ..nn.checkpoint import CheckpointError, round_to_stored
from ..nn.checkpoint_path import checkpoint_path
from ..nn.config import ModelConfig
from ..nn.modules_io import load_modules, save_modules
from ..slots.cache import toy_graphs
from .config import TrainConfig
from .loop import METRIC, bank_of, score_module, train_module


def module_metrics(modules: dict, graphs, n: int = EVAL_STEPS, seed: int = EVAL_SEED) -> dict:
    """Sec. 7 module metrics (0-100, two decimals) of ``modules`` on the protocol's test steps of ``graphs``."""
    steps = test_steps(graphs, n, seed)
    bank = bank_of(graphs) if "what" in modules else None
    return {METRIC[name]: round(score_module(name, m, steps, bank), 2) for name, m in modules.items()}


def module_names(module: str) -> list[str]:
    """The modules one run trains: one name, or all three for ``"all"``."""
    if module == "all":
        return list(MODULES)
    if module not in MODULES:
        raise UnknownNameError(f"unknown module {module!r}; choose one of {', '.join(MODULES)} or all.")
    return [module]


def curves_name(names: list[str], merged: bool, resume: bool) -> str:
    """``curves_all_modules.png`` for a full run; a merging run names its modules, so the earlier curves stay."""
    if not merged:
        return "curves_all_modules.png"
    return "curves_" + "_".join(names) + ("_resumed" if resume else "") + ".png"


def train_category(
    category: str,
    out,
    module: str = "all",
    tc: TrainConfig = TrainConfig(),
    mc: ModelConfig = ModelConfig(),
    update: bool = False,
    resume: bool = False,
    eval_steps: int = EVAL_STEPS,
    data=None,
    progress: bool = True,
    plot_curves=None,
) -> dict:
    """Train ``module`` ("where", "what", "how" or "all") of ``category``; write ``<out>/<category>/modules.pt``.

    ``update`` replaces only the trained module(s) of the existing checkpoint; ``resume`` does the same
    but continues from their stored weights.  ``plot_curves``: a drawing function with
    ``spsm.viz.still.plot_training_curves``'s signature; when given, the loss curves are drawn beside
    the checkpoint (passed in, so that training never imports the picture layer).  Returns the metrics,
    timings and the files written.
    """
    names = module_names(module)
    if resume and module == "all":
        raise SpsmError("--resume continues one module of an existing checkpoint; name it with --module.")
    folder = Path(out) / category
    kept = {}
    if update or resume:
        # read the checkpoint before any training: a run that cannot merge fails at once
        kept, old_mc, _ = load_modules(folder / "modules.pt")
        if old_mc != mc:
            raise CheckpointError(
                f"checkpoint {folder / 'modules.pt'} has another model configuration; "
                f"train every module instead of --update."
            )
    train, val, test = (toy_graphs(category, s, root=data) for s in ("train", "val", "test"))
    modules, histories = dict(kept), {}
    for name in names:
        start = kept[name] if resume else None
        modules[name], histories[name] = train_module(name, train, val, mc, tc, progress=progress, start_from=start)
        round_to_stored(modules[name])  # the metrics below then describe the fp16 file
    # the protocol's test steps whatever seed trained: the stored metrics are comparable across checkpoints,
    # also for one continued with --resume --seed 1
    metrics = module_metrics(modules, test, eval_steps)
    path = save_modules(folder / "modules.pt", modules, mc, metrics)
    curves = folder / curves_name(names, update or resume, resume) if plot_curves is not None else None
    if curves is not None:
        plot_curves(histories, path=curves)
    return {
        **metrics,
        "seconds": round(sum(h.seconds for h in histories.values()), 1),
        "seconds_per_module": {n: round(h.seconds, 1) for n, h in histories.items()},
        "checkpoint": str(path),
        "curves": None if curves is None else str(curves),
    }


TRAINED = Path("out/checkpoints")
"""Where ``spsm train`` writes by default; ``evaluate_checkpoint`` prefers it to the shipped checkpoints."""


def evaluate_checkpoint(
    category: str, checkpoints=None, eval_steps: int = EVAL_STEPS, seed: int = EVAL_SEED, data=None
) -> dict:
    """Module metrics of a category's checkpoint on the protocol's test steps, and which checkpoint it was.

    ``checkpoints``: a folder (``spsm.nn.checkpoint_path`` rule); by default ``out/checkpoints`` if it
    exists (what ``spsm train`` wrote), else the shipped checkpoints.
    """
    if checkpoints is None and TRAINED.is_dir():
        checkpoints = TRAINED
    path = checkpoint_path(category, checkpoints)
    modules, _, _ = load_modules(path)
    metrics = module_metrics(modules, toy_graphs(category, "test", root=data), eval_steps, seed)
    return {**metrics, "checkpoint": str(path), "checkpoints": "shipped" if checkpoints is None else str(checkpoints)}
