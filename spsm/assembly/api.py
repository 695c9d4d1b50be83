"""``spsm.assemble``: poses for the parts of a slot graph (Sec. 6), with restarts."""

from __future__ import annotations

import torch

from ..config import AssemblyConfig
from .gauss_newton import gauss_newton
from .optimize import one_thread, optimize
from .problem import check_graph
from .result import AssembledShape, placement_shift
from .starts import start


def solve(graphs, starts, config: AssemblyConfig, **options):
    """One attempt per graph from the given start translations, with ``config.solver``: "adam"
    (Adam on the paper's schedule, vectorised over the batch, ``optimize.py``) or "gauss-newton"
    (``gauss_newton.py``, one graph at a time, float64 on the CPU)."""
    if config.solver == "adam":
        return optimize(graphs, starts, config, **options)
    if config.solver == "gauss-newton":
        with one_thread():
            return gauss_newton(
                graphs, starts, config, record_every=options.get("record_every"), bar=options.get("bar")
            )
    raise ValueError(f"unknown assembly solver {config.solver!r}; use 'adam' or 'gauss-newton'.")


def assemble_many(
    graphs,
    seed: int = 0,
    config: AssemblyConfig | None = None,
    *,
    init: str | None = None,
    trajectory: bool = False,
    record_every: int = 10,
    dtype=torch.float32,
    device="cpu",
    progress: bool = False,
    label: str = "",
) -> list[AssembledShape]:
    """Assemble several slot graphs in one vectorised batch; results do not depend on the batch.

    Each graph gets attempt 0 from ``init`` ("slots": the least-squares slot start, the default;
    "random": the official code's random start; neither is in the paper).  A graph whose RMS residual
    stays above ``config.restart_rms`` gets up to ``config.restarts`` more attempts (jittered or new
    random starts, seeded by ``(seed, attempt)``); the attempt with the lowest objective is kept.
    ``config.solver`` picks the optimizer (``solve``); with "gauss-newton" every step is a
    trajectory frame and ``dtype`` / ``device`` do not apply (float64 numpy).  ``progress``: a bar
    (``assemble <label>``) over the schedule's iterations (Adam) or the graphs (Gauss-Newton).
    """
    from tqdm.auto import tqdm

    config = config or AssemblyConfig()
    init = init or config.init
    graphs = list(graphs)
    for g in graphs:
        check_graph(g)  # refuse bad graphs before any work, with the graph's name
    record = record_every if trajectory else None
    bar = tqdm(desc=f"assemble {label}".strip(), disable=not progress or not graphs, unit="it")
    best = solve(
        graphs,
        [start(g, init, 0, seed, config) for g in graphs],
        config,
        dtype=dtype,
        device=device,
        record_every=record,
        bar=bar,
    )
    attempts = [1] * len(graphs)
    for attempt in range(1, config.restarts + 1):
        stuck = [i for i, run in enumerate(best) if run.rms > config.restart_rms]
        if not stuck:
            break
        runs = solve(
            [graphs[i] for i in stuck],
            [start(graphs[i], init, attempt, seed, config) for i in stuck],
            config,
            dtype=dtype,
            device=device,
            record_every=record,
            bar=bar,
        )
        for i, run in zip(stuck, runs):
            attempts[i] += 1
            if run.objective < best[i].objective:
                best[i] = run
    bar.close()
    out = []
    for g, run, n in zip(graphs, best, attempts):
        shift = placement_shift(g, run.translations, run.scales)
        frames = [(it, t + shift, s) for it, t, s in run.frames]
        out.append(AssembledShape(g, run.translations + shift, run.scales, run.objective, run.curve, init, n, frames))
    return out


def assemble(graph, seed: int = 0, config: AssemblyConfig | None = None, **options) -> AssembledShape:
    """Poses (translation and anisotropic scale per part) that make ``graph``'s slots touch as in
    their source shapes (Sec. 6).  Parts start centred at the origin of their own frames, so the
    world pose of the source shape is forgotten.  Options as for ``assemble_many``; pass
    ``trajectory=True`` to keep snapshots every ``record_every`` iterations for animation."""
    return assemble_many([graph], seed, config, **options)[0]
