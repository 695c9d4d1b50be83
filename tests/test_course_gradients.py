"""The module checks see learning: the answer key with any one intermediate tensor of its methods detached is refused.

A ``TorchFunctionMode`` counts the torch calls made inside each call of a method the student writes (calls made in
a nested method count for that one) and detaches the output of the k-th, in every call of that method.  Every k
whose output requires a gradient is tried, for the encoder and the where / what / how modules.  A detach that cannot
change any gradient the check computes is skipped with the reason computed: in the check's own run of the answer key,
a tensor hook on each output sees whether any of the check's backward passes sends it a non-zero gradient (one that
feeds only a comparison, a mask or a clamped region gets none).
"""

from __future__ import annotations

import pytest
import torch
from torch.overrides import TorchFunctionMode

from spsm.course import check
from spsm.course.checks.answers import MyEncoder, MyHow, MyWhat, MyWhere
from spsm.course.checks.scaffolds import HOOKS


class DetachOne(TorchFunctionMode):
    """Detaches the output of torch call ``site = (method, k)`` made inside each call of the student's ``method``;
    records every (method, k) whose output requires a gradient, and (``site`` None) those sent a non-zero one."""

    def __init__(self, site=None):
        super().__init__()
        self.site, self.frames, self.sites, self.live = site, [], {}, set()

    def _watch(self, out, key):
        def seen(grad):
            if bool(grad.detach().abs().gt(0).any()):
                self.live.add(key)

        out.register_hook(seen)

    def __torch_function__(self, func, types, args=(), kwargs=None):
        out = func(*args, **(kwargs or {}))
        if self.frames:
            frame = self.frames[-1]
            frame[1] += 1
            if isinstance(out, torch.Tensor) and out.requires_grad:
                key = (frame[0], frame[1])
                self.sites.setdefault(key, getattr(func, "__name__", repr(func)))
                if key == self.site:
                    return out.detach()
                if self.site is None:
                    self._watch(out, key)
        return out


def instrumented(cls, module: str, mode: DetachOne) -> type:
    """``cls`` with each method the student writes wrapped so that ``mode`` knows which one runs."""

    def wrap(name):
        method = getattr(cls, name)

        def call(self, *args, **kwargs):
            mode.frames.append([name, 0])
            try:
                return method(self, *args, **kwargs)
            finally:
                mode.frames.pop()

        return call

    return type(cls.__name__, (cls,), {name: wrap(name) for name in HOOKS[module]})


CASES = {"encoder": ("encoder-module", MyEncoder), "where": ("where-module", MyWhere)}
CASES |= {"what": ("what-module", MyWhat), "how": ("how-module", MyHow)}


@pytest.mark.parametrize("module", ["where", "what", "how", "encoder"])
def test_every_detached_intermediate_is_refused(capsys, module):
    exercise_id, cls = CASES[module]
    recorder = DetachOne()
    with recorder:
        assert check(exercise_id, instrumented(cls, module, recorder), verbose=False)
    skipped = [
        f"{method} call {k} ({op}): no backward pass of the check sends its output a non-zero gradient"
        for (method, k), op in recorder.sites.items()
        if (method, k) not in recorder.live
    ]
    refused = []
    for site in sorted(recorder.live):
        mode = DetachOne(site)
        capsys.readouterr()
        with mode:
            ok = check(exercise_id, instrumented(cls, module, mode))
        out = capsys.readouterr().out
        assert ok is False, f"{site} ({recorder.sites[site]}) detached passes the check:\n{out}"
        assert "gradient" in out and f"spsm.course.hint({exercise_id!r}, 1)" in out, out
        refused.append(site)
    assert len(refused) >= 5, f"too few detaches of {module} to try: {skipped}"
    print(f"{module}: {len(refused)} detaches refused; skipped: {skipped}")
