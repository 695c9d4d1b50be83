"""The machine a benchmark ran on, recorded beside its figures: the same code differs by 2x between two
machines of one kind (CPU model, clock, a busy neighbour), so every figure names its machine and load."""

from __future__ import annotations

import os
import platform
import re
from pathlib import Path


def _cpuinfo() -> dict:
    """The first processor's fields of ``/proc/cpuinfo`` (empty off Linux)."""
    try:
        text = Path("/proc/cpuinfo").read_text()
    except OSError:
        return {}
    first = text.split("\n\n")[0]
    return {k.strip(): v.strip() for k, _, v in (line.partition(":") for line in first.splitlines()) if k.strip()}


def load_average() -> list[float] | None:
    """``/proc/loadavg``'s 1, 5 and 15 minute figures (None off Linux)."""
    try:
        return [float(x) for x in Path("/proc/loadavg").read_text().split()[:3]]
    except OSError:
        return None


def machine() -> dict:
    """CPU model, family / model numbers, cores, clock, AVX-512 flags, hypervisor, torch and BLAS threads."""
    import torch

    info = _cpuinfo()
    flags = info.get("flags", "").split()
    env = {k: os.environ[k] for k in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS") if k in os.environ}
    return {
        "cpu_model": info.get("model name", platform.processor()),
        "cpu_family": info.get("cpu family"),
        "cpu_model_number": info.get("model"),
        "cpu_mhz": info.get("cpu MHz"),
        "cores": os.cpu_count(),
        "avx512": sorted(f for f in flags if f.startswith("avx512")),
        "avx2": "avx2" in flags,
        "hypervisor": "hypervisor" in flags,
        "torch": torch.__version__,
        "torch_threads": torch.get_num_threads(),
        "torch_cpu_capability": torch.backends.cpu.get_cpu_capability(),
        "thread_env": env,
        "kernel": platform.release(),
        "python": re.sub(r"\s.*", "", platform.python_version()),
    }
