"""A category's training run as ``spsm train`` does it, and the module metrics of a checkpoint.

``train_category`` trains the named modules, merges them into an existing checkpoint when asked
(``update``: fresh weights, ``resume``: continued weights), rounds the weights to fp16 as the file
stores them, scores the Sec. 7 module metrics on the protocol's test steps and writes the checkpoint
and the loss curves.  ``evaluate_checkpoint`` scores a checkpoint on the same steps.
"""

from __future__ import annotations

import shutil
import time
from pathlib import Path

import torch
from tqdm.auto import tqdm

from ..data.toy import SPLITS
from ..device import resolve_device
from ..errors import SpsmError, UnknownNameError
from ..metrics.protocol import EVAL_STEPS
from ..nn.build import MODULES
from ..nn.checkpoint import CheckpointError, PretrainedMissing, load_checkpoint, round_to_stored
from ..nn.checkpoint_path import checkpoint_path
from ..nn.config import ModelConfig
from ..nn.modules_io import load_modules
from ..slots.cache import toy_graphs
from .chains import stderr_lines, train_chain, train_parallel
from .checkpoint_scores import evaluate_checkpoint, module_metrics
from .config import SCHEDULES, TrainConfig, class_schedule
from .loop import train_module
from .recipes import module_chains, recipe_runs
from .saving import checkpoint_identity, save_trained

__all__ = ["check_splits", "evaluate_checkpoint", "module_metrics", "module_names", "train_category", "train_recipe"]


def module_names(module: str) -> list[str]:
    """The modules one run trains: one name, or all three for ``"all"``."""
    if module == "all":
        return list(MODULES)
    if module not in MODULES:
        raise UnknownNameError(f"unknown module {module!r}; choose one of {', '.join(MODULES)} or all.")
    return [module]


def check_splits(category: str, data=None) -> None:
    """Every split must hold a slot graph of two or more parts (a teacher-forcing step needs one), or training
    is refused in one sentence before it starts."""
    counts = {s: sum(g.num_parts >= 2 for g in toy_graphs(category, s, root=data)) for s in SPLITS}
    empty = [s for s, k in counts.items() if k == 0]
    if empty:
        held = ", ".join(f"{s} {k}" for s, k in counts.items())
        raise SpsmError(
            f"{category}: the {' and '.join(empty)} split{'s' if len(empty) > 1 else ''} of the data "
            f"{'hold' if len(empty) > 1 else 'holds'} no slot graph of two or more parts (graphs per split: {held}); "
            "training needs one in every split "
            "(convert more shapes, or move some into it)."
        )


def merge_base(category: str, target: Path, own: bool) -> tuple[Path, Path]:
    """(the checkpoint ``--update`` / ``--resume`` merges into, the file its kept modules come from): ``target``
    if it exists; for ``--update`` of the shipped data into a new folder, a copy of the category's shipped
    checkpoint (its other modules are kept: one retrained module beside the shipped others), which the kept
    modules then come from.  ``own``: --resume, or the user's own data."""
    if target.exists() or own:
        return target, target
    try:
        shipped = checkpoint_path(category)
    except PretrainedMissing:
        return target, target  # load_modules names the missing file
    target.parent.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(shipped, target)
    return target, shipped


def curves_name(names: list[str], merged: bool, resume: bool) -> str:
    """``curves_all_modules.png`` for a run of all three; any other run names its modules (a merging run so
    that the earlier curves stay)."""
    if not merged and sorted(names) == ["how", "what", "where"]:
        return "curves_all_modules.png"
    return "curves_" + "_".join(names) + ("_resumed" if resume else "") + ".png"


def module_configs(names: list[str], tc: TrainConfig | None, schedule: str | None, seed: int = 0) -> dict:
    """{module: TrainConfig} of a run: ``tc`` for every module, or the named schedule's per-module settings."""
    if schedule in (None, "default"):
        return {n: tc or TrainConfig(seed=seed) for n in names}
    if schedule == "class":
        table = class_schedule(seed)
        return {n: table[n] for n in names}
    raise UnknownNameError(f"unknown schedule {schedule!r}; choose one of {', '.join(SCHEDULES)}.")


def recipe_of(schedule, configs: dict, histories: dict, resume: bool, workers: int, threads: int) -> dict:
    """What made each trained module: schedule, its TrainConfig (seed, rate, steps), best epoch, seconds."""
    return {
        n: {
            "schedule": schedule or "default",
            "resumed": resume,
            "steps": configs[n].epochs * configs[n].steps_per_epoch,
            "best_epoch": histories[n].best_epoch,
            "seconds": round(histories[n].seconds, 1),
            "workers": workers,
            "threads": threads,
            "config": configs[n].to_dict(),
        }
        for n in configs
    }


def train_category(
    category: str,
    out,
    module: str = "all",
    tc: TrainConfig | None = None,
    mc: ModelConfig = ModelConfig(),
    update: bool = False,
    resume: bool = False,
    eval_steps: int = EVAL_STEPS,
    data=None,
    progress: bool = True,
    plot_curves=None,
    schedule: str | None = None,
    device="cpu",
    workers: int = 1,
    threads: int | None = None,
    seed: int = 0,
) -> dict:
    """Train ``module`` ("where", "what", "how" or "all") of ``category``; write ``<out>/<category>/modules.pt``.

    ``update`` replaces only the trained module(s) of the existing checkpoint; ``resume`` does the same
    but continues from their stored weights.  ``tc`` trains every module alike; ``schedule="class"``
    takes each module's settings from ``class_schedule`` instead (``tc`` must then be None).
    ``workers`` > 1 trains the modules in that many processes of ``threads`` torch threads each
    (not in the paper: both cores of a small machine); ``device`` is where the modules train.
    ``plot_curves``: a drawing function with ``spsm.viz.still.plot_training_curves``'s signature; when
    given, the loss curves are drawn beside the checkpoint (passed in, so that training never imports the
    picture layer).  The checkpoint stores each module's recipe (schedule, settings, steps, best epoch).
    Returns the metrics, timings and the files written.
    """
    names = module_names(module)
    if resume and module == "all":
        raise SpsmError("--resume continues one module of an existing checkpoint; name it with --module.")
    if tc is not None and schedule not in (None, "default"):
        raise SpsmError(f"schedule {schedule!r} sets every module's training; do not pass a TrainConfig too.")
    configs = module_configs(names, tc, schedule, seed)
    device = str(resolve_device(device))
    check_splits(category, data)  # before any training: one sentence, not a crash after it
    folder = Path(out) / category
    kept, kept_recipe, kept_from = {}, {}, None
    if update or resume:
        # read the checkpoint before any training: a run that cannot merge fails at once
        merged_into, kept_from = merge_base(category, folder / "modules.pt", resume or data is not None)
        kept, old_mc, _ = load_modules(merged_into, device=device, category=category)
        kept_recipe = load_checkpoint(merged_into).get("extra", {}).get("recipe", {})
        if old_mc != mc:
            raise CheckpointError(
                f"checkpoint {folder / 'modules.pt'} has another model configuration; "
                f"train every module instead of --update."
            )
    workers = max(1, min(workers, len(names))) if not (resume or device.startswith("cuda")) else 1
    threads = threads or (1 if workers > 1 else torch.get_num_threads())
    start_wall = time.perf_counter()
    modules, histories = dict(kept), {}
    if workers > 1:
        chains = {n: [configs[n]] for n in names}
        trained, runs = train_parallel(chains, category, data, mc, device, workers, threads, progress)
        modules.update(trained)
        histories = {n: h[-1] for n, h in runs.items()}
    else:
        previous = torch.get_num_threads()
        torch.set_num_threads(threads)
        try:
            train, val = (toy_graphs(category, s, root=data) for s in ("train", "val"))
            for name in names:
                start = kept[name] if resume else None
                modules[name], histories[name] = train_module(
                    name,
                    train,
                    val,
                    mc,
                    configs[name],
                    progress=progress,
                    device=device,
                    start_from=start,
                    report=tqdm.write if progress else None,
                )
        finally:
            torch.set_num_threads(previous)
    train_wall = time.perf_counter() - start_wall
    for name in names:
        round_to_stored(modules[name])  # the metrics below then describe the fp16 file
    recipe = {**kept_recipe, **recipe_of(schedule, configs, histories, resume, workers, threads)}
    identity = checkpoint_identity(category, data, seed if tc is None else tc.seed)
    save = lambda metrics: save_trained(folder / "modules.pt", category, modules, mc, metrics, recipe, identity)  # noqa: E731
    try:
        test = toy_graphs(category, "test", root=data)
        # the protocol's test steps whatever seed trained: the stored metrics are comparable across checkpoints,
        # also for one continued with --resume --seed 1
        metrics = module_metrics(modules, test, eval_steps)
    except Exception as exc:  # the training is not lost: the modules are written first
        path = save({})
        raise SpsmError(
            f"the modules trained, but scoring them on the test split failed ({type(exc).__name__}: {exc}); "
            f"they are saved without metrics in {path}."
        ) from exc
    path = save(metrics)
    curves = folder / curves_name(names, update or resume, resume) if plot_curves is not None else None
    if curves is not None:
        plot_curves(histories, path=curves)
    return {
        **metrics,
        "seconds": round(sum(h.seconds for h in histories.values()), 1),
        "seconds_per_module": {n: round(h.seconds, 1) for n, h in histories.items()},
        "validation": {
            n: {
                "epochs": h.val_epochs,
                "val": list(h.val),
                "train_cpu_s": [round(t, 1) for t in h.val_cpu_seconds],
            }
            for n, h in histories.items()
        },
        "wall_seconds": round(time.perf_counter() - start_wall, 1),
        "train_wall_seconds": round(train_wall, 1),
        "schedule": schedule or "default",
        "device": device,
        "workers": workers,
        "checkpoint": str(path),
        "kept_modules_from": None if kept_from is None else str(kept_from),
        "curves": None if curves is None else str(curves),
    }


def train_recipe(
    category: str,
    out,
    recipe: str = "shipped",
    eval_steps: int = EVAL_STEPS,
    data=None,
    plot_curves=None,
    device="cpu",
    workers: int = 2,
    progress: bool = False,
) -> dict:
    """Make ``<out>/<category>/modules.pt`` from scratch with a named recipe (``spsm.train.recipes``).

    Each module's chain of runs trains on its own, in ``workers`` processes of one thread (the longest chain
    first); the checkpoint stores, per module, the recipe's name and the commands of its chain.
    ``progress``: one line on stderr as each run of a chain ends.
    """
    chains = module_chains(recipe_runs(recipe, category))
    configs = {n: [r.config() for r in runs] for n, runs in chains.items()}
    device = str(resolve_device(device))
    workers = 1 if device.startswith("cuda") else max(1, min(workers, len(chains)))
    threads = 1 if workers > 1 else torch.get_num_threads()
    start_wall = time.perf_counter()
    if workers > 1:
        modules, histories = train_parallel(configs, category, data, ModelConfig(), device, workers, threads, progress)
    else:
        train, val = (toy_graphs(category, s, root=data) for s in ("train", "val"))
        report = stderr_lines(category) if progress else None
        modules, histories = {}, {}
        for n in chains:
            modules[n], histories[n] = train_chain(n, train, val, ModelConfig(), configs[n], device, report)
    for m in modules.values():
        round_to_stored(m.eval())
    metrics = module_metrics(modules, toy_graphs(category, "test", root=data), eval_steps)
    stored = {
        n: {
            "recipe": recipe,
            "runs": [r.command(category) for r in chains[n]],
            "steps": sum(tc.epochs * tc.steps_per_epoch for tc in configs[n]),
            "best_epoch": histories[n][-1].best_epoch,
            "seconds": round(sum(h.seconds for h in histories[n]), 1),
            "workers": workers,
            "threads": threads,
            "config": configs[n][-1].to_dict(),
        }
        for n in MODULES
    }
    identity = checkpoint_identity(category, data, seed=None)  # each run of the recipe names its own seed
    path = save_trained(
        Path(out) / category / "modules.pt", category, modules, ModelConfig(), metrics, stored, identity
    )
    curves = path.parent / f"curves_recipe_{recipe}.png" if plot_curves is not None else None
    if curves is not None:
        plot_curves({n: h[-1] for n, h in histories.items()}, path=curves)  # the last run of each chain
    return {
        **metrics,
        "recipe": recipe,
        "runs": {n: stored[n]["runs"] for n in MODULES},
        "seconds_per_module": {n: stored[n]["seconds"] for n in MODULES},
        "wall_seconds": round(time.perf_counter() - start_wall, 1),
        "device": device,
        "workers": workers,
        "checkpoint": str(path),
        "curves": None if curves is None else str(curves),
    }
