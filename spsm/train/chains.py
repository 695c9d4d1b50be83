"""A module trained through a chain of runs, here or in worker processes (not in the paper: both cores of a
small machine), with one line of progress per validated epoch."""

from __future__ import annotations

import multiprocessing
import sys
from concurrent.futures import ProcessPoolExecutor

import torch

from ..nn.build import build_module
from ..nn.checkpoint import round_to_stored
from ..nn.config import ModelConfig
from ..slots.cache import toy_graphs
from .config import TrainConfig
from .loop import train_module


def train_chain(name: str, train, val, mc: ModelConfig, configs, device="cpu", report=None):
    """One module through a chain of runs (one ``TrainConfig`` each): each run after the first continues from
    the weights the one before it stored (rounded to fp16 as the checkpoint kept them).
    (module, History of every run).  ``report(line)``: called with one line per validated epoch and after each run."""
    module, histories = None, []
    for k, tc in enumerate(configs):
        if k:
            round_to_stored(module)
        module, hist = train_module(name, train, val, mc, tc, False, device, start_from=module, report=report)
        histories.append(hist)
        if report is not None:
            best = max(hist.val) if hist.val else float("nan")
            report(f"{name}: run {k + 1} of {len(configs)} done, best validation {best:.2f}, {hist.seconds:.0f} s")
    return module, histories


def stderr_lines(category: str):
    """A ``report`` for ``train_chain``: each line on stderr, after the category's name."""
    return lambda line: print(f"{category} {line}", file=sys.stderr, flush=True)


def _chain_in_worker(name, category, data, mc_dict, tc_dicts, device, threads, progress=False):
    """One module's chain trained in a worker process: its state dict and Histories.  ``progress``: one line
    on stderr per validated epoch and per finished run (bars from two processes would garble each other; a chain
    can run for an hour)."""
    torch.set_num_threads(threads)
    train, val = (toy_graphs(category, s, root=data) for s in ("train", "val"))
    report = stderr_lines(category) if progress else None
    configs = [TrainConfig(**d) for d in tc_dicts]
    module, histories = train_chain(name, train, val, ModelConfig.from_dict(mc_dict), configs, device, report)
    return {k: v.cpu() for k, v in module.state_dict().items()}, histories


def train_parallel(chains: dict, category, data, mc, device, workers, threads, progress=False):
    """Train each module's chain of TrainConfigs in ``workers`` processes, the longest first (each worker takes
    the next when free): ({name: module in eval mode}, {name: [History per run]})."""
    ctx = multiprocessing.get_context("spawn")
    cost = {n: COST[n] * sum(tc.epochs * tc.steps_per_epoch for tc in chain) for n, chain in chains.items()}
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
        futures = {}
        for n in sorted(chains, key=lambda n: -cost[n]):
            runs = [tc.to_dict() for tc in chains[n]]
            futures[n] = pool.submit(_chain_in_worker, n, category, data, mc.to_dict(), runs, device, threads, progress)
        results = {n: f.result() for n, f in futures.items()}
    modules, histories = {}, {}
    for n in chains:
        state, histories[n] = results[n]
        modules[n] = build_module(n, mc).to(device)
        modules[n].load_state_dict(state)
        modules[n].eval()
    return modules, histories


COST = {"where": 1.0, "what": 1.3, "how": 0.8}
"""Relative seconds per step of the modules at batch 32 (toy chairs, one thread): the parallel run starts the
longest module first."""
