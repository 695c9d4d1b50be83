"""Judges of the function exercises: ``judge(yours, spsm's, args, tolerance)`` is None when yours agrees, else the
end of a sentence saying why not; an answer of the wrong form raises ``Refused``."""

from __future__ import annotations

import numbers
from collections.abc import Callable

import numpy as np
import torch

from .values import Refused, as_bool, as_number, as_pairs, kind_of, one_value


def same_bool(got, want, args, tolerance) -> str | None:
    got, want = as_bool(got), bool(want)
    return None if got == want else f"yours says {got}, spsm's says {want}"


def same_rooted(got, want, args, tolerance) -> str | None:
    got, want = as_bool(got, "return whether every part is reached (len(reached) == num_parts)"), bool(want)
    return None if got == want else f"yours says {got}, spsm's says {want}"


def same_distance(got, want, args, tolerance) -> str | None:
    """A distance as one real number; a complex one is refused with the reason (sqrtm's rounding noise)."""
    one = one_value(got)
    if isinstance(one, numbers.Complex) and not isinstance(one, numbers.Real):
        raise Refused(
            f"{kind_of(got)}, not a real distance: scipy.linalg.sqrtm can return complex values whose imaginary "
            "parts are rounding noise; keep the real part (np.real)"
        )
    return same_number(got, want, args, tolerance)


def same_number(got, want, args, tolerance) -> str | None:
    got = as_number(got)
    if not np.isfinite(got):
        return f"yours is {got}"
    off = abs(got - want)
    return None if off <= tolerance * (1 + abs(want)) else f"off by {off:.3g}"


def same_tensor(why_torch: str) -> Callable:
    """A judge for answers the package differentiates: a torch tensor carrying autograd, else refused."""

    def judge(got, want, args, tolerance) -> str | None:
        if not isinstance(got, torch.Tensor):
            raise Refused(f"{kind_of(got)}, not a torch tensor: {why_torch}")
        if want.requires_grad and not got.requires_grad:
            raise Refused(f"a torch tensor without autograd (detached, or built under torch.no_grad): {why_torch}")
        if got.is_complex() or got.dtype == torch.bool:
            raise Refused(f"a {got.dtype} tensor, not real numbers")
        got_a, want_a = got.detach().cpu().double().numpy(), want.detach().cpu().double().numpy()
        if got_a.shape != want_a.shape:
            return f"shape {got_a.shape}, expected {want_a.shape}"
        if not np.all(np.isfinite(got_a)):
            return f"yours has {np.count_nonzero(~np.isfinite(got_a))} NaN or infinite values"
        worst = float(np.max(np.abs(got_a - want_a), initial=0.0))
        scale = 1 + float(np.max(np.abs(want_a), initial=0.0))
        return None if worst <= tolerance * scale else f"off by up to {worst:.3g}"

    return judge


def same_assignment(got, want, args, tolerance) -> str | None:
    """Any one-to-one choice with the best sum of log p agrees (ties may pick another), in any order."""
    p = np.asarray(args[0], float)
    rows, cols = p.shape
    pairs = as_pairs(got, rows)
    if len(pairs) != rows:
        return f"{len(pairs)} pairs for {rows} rows"
    column_of, row_of = {}, {}
    for r, c in sorted(pairs):
        if not (0 <= r < rows and 0 <= c < cols):
            return f"pair ({r}, {c}) is outside the {rows} x {cols} matrix"
        if r in column_of:
            return f"row {r} appears twice"
        if c in row_of:
            return f"rows {row_of[c]} and {r} share column {c}"
        column_of[r], row_of[c] = c, r
    log_p = np.log(np.clip(p, 1e-9, 1))
    yours, best = sum(log_p[r, c] for r, c in pairs), sum(log_p[r, c] for r, c in want)
    if yours >= best - tolerance * (1 + abs(best)):
        return None
    why = f"your pairs' sum of log p is {yours:.4g}, the best is {best:.4g}"
    if sum(p[r, c] for r, c in pairs) > sum(p[r, c] for r, c in want):
        why += "; yours has the larger sum of p, which is not what MAP maximises"
    return why
