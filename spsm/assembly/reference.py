"""The straightforward optimizer: a Python loop over contacts, autograd and ``torch.optim.Adam``.

It runs the same schedule (Sec. 6) from the same start as the vectorised optimizer, with exact
nearest neighbours at every iteration.  It is slow; tests and ``benchmarks/assembly.py`` compare
the vectorised optimizer against it.
"""

from __future__ import annotations

import numpy as np
import torch

from .objective import reference_objective, scale_prior
from .schedule import TRANSLATION, phase, total_iterations


def reference_optimize(graph, start_translations, config, dtype=torch.float64):
    """(translations, scales, loss curve) after the full schedule, single graph, no restarts."""
    t = torch.tensor(np.asarray(start_translations), dtype=dtype, requires_grad=True)
    s = torch.ones_like(t, requires_grad=True)
    opt_t = torch.optim.Adam([t], lr=config.learning_rate)
    opt_s = torch.optim.Adam([s], lr=config.learning_rate)
    curve = []
    for it in range(total_iterations(config)):
        loss = reference_objective(graph, t, s) + scale_prior(s, config.scale_prior_weight).sum()
        curve.append(float(loss.detach()))
        opt = opt_t if phase(it, config) == TRANSLATION else opt_s
        opt.zero_grad()
        loss.backward()
        opt.step()
        with torch.no_grad():
            s.clamp_(min=config.min_scale)
    return t.detach().numpy(), s.detach().numpy(), np.array(curve)
