"""Step exercise of notebook 07: the assembly optimizer's loop (Sec. 6), replayed beside ``reference_optimize``
from the same random start: both runs traced (``assembly_trace.py``) and compared iteration by iteration, the first
iteration and phase where they part named, then the final poses compared in float64.
"""

from __future__ import annotations

import functools
from dataclasses import replace

import numpy as np
import torch

from .assembly_trace import first_divergence, traced
from .kinds import StepExercise
from .values import Refused, kind_of, tensor_difference

# ------------------------------------------------------------------------------ 07: the optimizer loop
ASSEMBLY_GRAPHS = ((0, {}), (2, {"min_scale": 0.95}))
"""Toy table test shapes the check assembles (index, config changes): a 5-part table, and a 6-part one with a
min_scale that the scale turns reach, so that the clamp changes the result."""

ASSEMBLY_RTOL = 1e-6  # float64 and the same operations: the same poses to rounding


def assembly_check_config():
    """The short schedule the check runs (Sec. 6's schedule, 60 + 40 iterations in turns of 10), the nearest
    partner points searched at every iteration, the last pose returned, one attempt."""
    from ...config import AssemblyConfig

    return replace(
        AssemblyConfig(),
        translation_iterations=60,
        alternating_iterations=40,
        alternate_every=10,
        rematch_every=1,
        keep_best=False,
        restarts=0,
    )


@functools.lru_cache(maxsize=4)
def _table_graph(index: int):
    from ...data.toy_io import load_toy
    from ...slots.extract import extract_slot_graph

    return extract_slot_graph(load_toy("table", "test")[index])


@functools.lru_cache(maxsize=8)
def _reference_assembly(index: int, seed: int, changes: tuple):
    from ...assembly import reference
    from ...assembly.reference import reference_optimize
    from ...assembly.starts import start

    graph, config = _table_graph(index), replace(assembly_check_config(), **dict(changes))
    t0 = start(graph, "random", 0, seed, config)
    with traced([reference.__dict__]) as trace:
        t, s, _ = reference_optimize(graph, t0, config)
    return t0, torch.as_tensor(t), torch.as_tensor(s), trace


def _as_pose(value, name: str):
    """The student's final translations or scales (Sec. 6's T_i) as a float64 tensor; raises Refused."""
    if isinstance(value, torch.Tensor):
        return value.detach().cpu().double()
    try:
        return torch.as_tensor(np.asarray(value, dtype=np.float64))
    except (TypeError, ValueError):
        raise Refused(f"{kind_of(value)} as the {name}, not an (N, 3) tensor or array") from None


def _replay_assembly_loop(answer, seed: int, say) -> bool:
    """The student's optimizer loop (Sec. 6) and ``reference_optimize`` from the same random start on each graph of
    ``ASSEMBLY_GRAPHS``: the final translations, then the scales, compared in float64."""
    ex_id = "assembly-loop"
    for index, changes in ASSEMBLY_GRAPHS:
        graph = _table_graph(index)
        config = replace(assembly_check_config(), **changes)
        t0, want_t, want_s, want_trace = _reference_assembly(index, seed, tuple(sorted(changes.items())))
        case = f"{graph.name} (random start of seed {seed}{''.join(f', {k} = {v}' for k, v in changes.items())})"
        try:
            spaces, cells = [getattr(answer, "__globals__", {})], getattr(answer, "__closure__", None) or ()
            with traced(spaces, cells) as trace:
                got = answer(graph, torch.tensor(t0, dtype=torch.float64), config)
        except Exception as exc:  # the student's code: report it, never raise
            say(f"{ex_id} — your loop raised {type(exc).__name__} on {case}: {exc}")
            return False
        try:
            if not isinstance(got, (tuple, list)) or len(got) != 2:
                raise Refused(f"{kind_of(got)}, not (t, s): return the final translations and scales")
            t, s = _as_pose(got[0], "translations"), _as_pose(got[1], "scales")
        except Refused as refused:
            say(f"{ex_id} — on {case} your loop returned {refused}.")
            return False
        why = first_divergence(trace, want_trace, config, ASSEMBLY_RTOL)
        if why is not None:
            say(f"{ex_id} — on {case}, {why}.")
            return False
        for name, mine, theirs in (("translations t", t, want_t), ("scales s", s, want_s)):
            why = tensor_difference(mine, theirs, rtol=ASSEMBLY_RTOL)
            if why is not None:
                still = " (yours never moved from 1)" if name[0] == "s" and bool((mine == 1).all()) else ""
                say(f"{ex_id} — on {case} your final {name} differ from spsm's: {why}{still}.")
                return False
    say(
        f"{ex_id} — your loop ends at spsm's poses on {len(ASSEMBLY_GRAPHS)} toy tables "
        f"({assembly_check_config().translation_iterations} + {assembly_check_config().alternating_iterations} "
        "iterations from a random start)."
    )
    return True


ASSEMBLY_LOOP = StepExercise(
    "assembly-loop",
    "07",
    "optimize(graph, t0, config) -> (t, s): Sec. 6's objective minimised on Sec. 6's schedule. graph is a SlotGraph "
    "(its parts' slot points and contacts); t0 an (N, 3) float64 torch tensor, the N parts' start translations; "
    "config an AssemblyConfig (learning_rate, scale_prior_weight, min_scale and the schedule that "
    "total_iterations(config) and phase(it, config) read). Start from t0 and unit scales; return the final "
    "translations t and scales s, each (N, 3), as torch tensors or numpy arrays",
    "Two torch.optim.Adam (one for t, one for s) at config.learning_rate. At every iteration of "
    "range(total_iterations(config)): matches = reference_matches(graph, t, s) (searched again every time), "
    "loss = reference_objective(graph, t, s, matches) + scale_prior(s, config.scale_prior_weight).sum(), "
    "then zero_grad, backward and step of the optimiser that phase(it, config) names only, and clamp s at "
    "config.min_scale under torch.no_grad().",
    _replay_assembly_loop,
)
