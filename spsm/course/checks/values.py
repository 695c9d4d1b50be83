"""Answers in other containers, read as the checks compare them: a few words naming a value, one value out of a
size-1 tensor or array, booleans, numbers and (row, column) pairs, a value as a message prints it, and the
difference of two tensors.  ``Refused`` is an answer of the wrong form."""

from __future__ import annotations

import numbers

import numpy as np
import torch


class Refused(Exception):
    """An answer of the wrong form; its text completes "your function returned ..." (or "your step returned ...")."""


def kind_of(value) -> str:
    """A few words naming a value's type, to complete a sentence."""
    if value is None:
        return "None"
    if isinstance(value, torch.Tensor):
        return f"a torch tensor of shape {tuple(value.shape)}"
    if isinstance(value, np.ndarray):
        return f"a numpy array of shape {value.shape}"
    if isinstance(value, (tuple, list)):
        return f"a {type(value).__name__} of {len(value)} items"
    return f"a {type(value).__name__}"


def one_value(value):
    """The single element of a size-1 tensor or array (any container of one value), else the value itself."""
    if isinstance(value, torch.Tensor) and value.numel() == 1:
        return value.item()  # a Python bool, int or float
    if isinstance(value, np.ndarray) and value.size == 1:
        return value.item()
    return value


def as_bool(value, how: str = "return the comparison itself (distance < tau)") -> bool:
    one = one_value(value)
    if isinstance(one, (bool, np.bool_)):
        return bool(one)
    raise Refused(f"{kind_of(value)}, not True or False: {how}")


def as_number(value) -> float:
    one = one_value(value)
    if isinstance(one, numbers.Real) and not isinstance(one, (bool, np.bool_)):
        return float(one)
    raise Refused(f"{kind_of(value)}, not one number")


def as_pairs(value, rows: int) -> list[tuple[int, int]]:
    """(row, column) pairs from a list of tuples or lists, an (n, 2) array or tensor, or any iterable of pairs."""
    if isinstance(value, torch.Tensor):
        value = value.detach().cpu().numpy()
    if not isinstance(value, np.ndarray):
        try:
            value = list(value)
        except TypeError:
            raise Refused(f"{kind_of(value)}, not a list of (row, column) pairs") from None
    try:
        a = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise Refused("something that is not a list of (row, column) pairs of integers") from None
    if a.ndim != 2 or a.shape[1] != 2:
        got = f"{len(a)} items" if a.ndim == 1 else f"shape {a.shape}"
        raise Refused(f"{got}, not one (row, column) pair for each of the {rows} rows")
    if not np.all(np.isfinite(a) & (a == np.round(a))):
        raise Refused("pairs that are not whole numbers: a pair is a (row, column) index")
    return [(int(r), int(c)) for r, c in a]


def describe(value, depth: int = 0) -> str:
    """A value as the messages print it: small inputs in full, big arrays by shape and first values."""
    try:
        if isinstance(value, torch.nn.Module):
            return f"<{type(value).__name__}>"
        if isinstance(value, torch.Tensor):
            value = value.detach().cpu().numpy()
        if isinstance(value, np.ndarray):
            if value.size > 12:  # big inputs by shape and first values: spsm.course.case rebuilds them
                return (
                    f"array{value.shape} starting {np.array2string(value.reshape(-1)[:4], precision=3, separator=', ')}"
                )
            return np.array2string(value, precision=4, suppress_small=True, separator=", ").replace("\n", "")
        if isinstance(value, np.generic):
            return repr(value.item())
        if isinstance(value, (list, tuple)) and depth < 2 and len(value) <= 12:
            inner = ", ".join(describe(v, depth + 1) for v in value)
            return f"({inner}{',' if len(value) == 1 else ''})" if isinstance(value, tuple) else f"[{inner}]"
        text = repr(value)
    except Exception:  # a student's object whose repr fails still gets a name
        text = f"<{type(value).__name__}>"
    return text if len(text) <= 300 else text[:300] + " ..."


def tensor_difference(got, want, rtol: float = 1e-4) -> str | None:
    """None when the student's tensor ``got`` agrees with spsm's ``want``, else why not (shared by the step checks)."""
    if not isinstance(got, torch.Tensor):
        return f"yours is {type(got).__name__}, not a torch tensor"
    if not want.is_floating_point():  # choices (slot ids, edge pairs): show both
        same = got.shape == want.shape and bool((got.cpu() == want.cpu()).all())
        return None if same else f"yours {got.tolist()}, spsm's {want.tolist()}"
    got, want = got.detach().double().cpu(), want.detach().double().cpu()
    if got.shape != want.shape:
        return f"shape {tuple(got.shape)}, spsm's {tuple(want.shape)}"
    if not want.numel():
        return None
    if torch.isnan(got).any():
        return "yours holds NaN"
    worst = float((got - want).abs().max())
    scale = 1.0 + float(want.abs().max())
    return None if worst <= rtol * scale else f"off by up to {worst:.3g} (spsm's values reach {scale - 1:.3g})"


class NoGradient(Exception):
    """A loss that autograd cannot differentiate (numpy, ``.item()`` or a detached tensor inside it)."""


def gradient(loss, module, parameter: str) -> torch.Tensor:
    """d loss / d ``parameter`` of ``module`` (zeros where the loss does not depend on it); raises NoGradient."""
    if not isinstance(loss, torch.Tensor) or loss.grad_fn is None:
        raise NoGradient()
    weight = dict(module.named_parameters())[parameter]
    (grad,) = torch.autograd.grad(loss, weight, allow_unused=True)
    return torch.zeros_like(weight) if grad is None else grad
