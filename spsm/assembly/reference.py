"""The straightforward optimizer: a Python loop over contacts, autograd and ``torch.optim.Adam``.

It runs the same algorithm as the vectorised optimizer (``optimize.py``) from the same start: the
schedule of Sec. 6, the scale prior, the same rule for when the nearest partner points are
searched again (every iteration with ``rematch_every=1``, the objective exactly as written; by
default when some part has moved, as ``AssemblyConfig`` says), searching by brute force, and the
same choice of the pose it returns (the lowest-loss one, or the last).  It is
slow; tests and ``benchmarks/assembly.py`` compare the vectorised optimizer against it.
"""

from __future__ import annotations

import numpy as np
import torch

from .objective import reference_matches, reference_objective, scale_prior
from .schedule import TRANSLATION, phase, total_iterations


def reference_optimize(graph, start_translations, config, dtype=torch.float64):
    """(translations, scales, loss curve) after the full schedule, single graph, no restarts; with
    ``config.keep_best`` the pose is the lowest-loss one seen or the last, whichever is lower."""
    t = torch.tensor(np.asarray(start_translations), dtype=dtype, requires_grad=True)
    s = torch.ones_like(t, requires_grad=True)
    opt_t = torch.optim.Adam([t], lr=config.learning_rate)
    opt_s = torch.optim.Adam([s], lr=config.learning_rate)
    # how far a scale change can move a part's slot points: the largest |p| per axis of the part
    reach = torch.zeros_like(t)
    for k, pts in enumerate(graph.slot_points):
        i = int(graph.slot_part[k])
        reach[i] = torch.maximum(reach[i], torch.as_tensor(np.abs(pts).max(0), dtype=dtype))
    curve, matches, since, at = [], None, 0, None
    best = (np.inf, None, None)
    for it in range(total_iterations(config)):
        if matches is None or _search_due(config, since, t, s, at, reach):
            matches, since, at = reference_matches(graph, t, s), 0, (t.detach().clone(), s.detach().clone())
        loss = reference_objective(graph, t, s, matches) + scale_prior(s, config.scale_prior_weight).sum()
        curve.append(float(loss.detach()))
        if curve[-1] < best[0]:
            best = (curve[-1], t.detach().clone(), s.detach().clone())
        opt = opt_t if phase(it, config) == TRANSLATION else opt_s
        opt.zero_grad()
        loss.backward()
        opt.step()
        with torch.no_grad():
            s.clamp_(min=config.min_scale)
        since += 1
    t, s = t.detach(), s.detach()
    if config.keep_best and best[1] is not None:  # the lower of the best pose seen and the last one
        if _exact_loss(graph, *best[1:], config) < _exact_loss(graph, t, s, config):
            t, s = best[1], best[2]
    return t.numpy(), s.numpy(), np.array(curve)


def _exact_loss(graph, t, s, config) -> float:
    """Objective (nearest neighbours searched) plus scale prior."""
    return float(reference_objective(graph, t, s) + scale_prior(s, config.scale_prior_weight).sum())


def _search_due(config, since, t, s, at, reach) -> bool:
    """The vectorised optimizer's rule: every ``rematch_every`` iterations, or after ``rematch_gap``
    once some part's slot points may have moved by more than ``rematch_shift``."""
    if config.rematch_every <= 1 or since >= config.rematch_every:
        return True
    if since < config.rematch_gap:
        return False
    with torch.no_grad():
        moved = (t - at[0]).norm(dim=1) + ((s - at[1]) * reach).norm(dim=1)
    return float(moved.max()) > config.rematch_shift
