"""The npz files spsm writes (toy data, slot graphs): ragged arrays by offsets, a JSON ``meta``,
atomic writes, and one clear error for a missing or damaged file."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from ..errors import DataFormatError
from .atomic import atomic_path


def offsets(counts) -> np.ndarray:
    """Start of each run in a flat array: item k owns rows ``offsets[k]:offsets[k+1]``."""
    return np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)


def write_npz(arrays: dict[str, np.ndarray], path) -> Path:
    """Write arrays as one compressed npz, atomically (no pickles)."""
    path = Path(path)
    with atomic_path(path, suffix=".npz") as tmp:
        with open(tmp, "wb") as f:
            np.savez_compressed(f, **arrays)
    return path


def read_npz(path, what: str, make: str) -> dict:
    """The arrays of an spsm npz file with ``meta`` parsed; ``what`` names the file kind, ``make`` the fix."""
    path = Path(path)
    if not path.exists():
        raise DataFormatError(f"{what} {path} does not exist; {make}.")
    try:
        with np.load(path, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
        arrays["meta"] = json.loads(str(arrays["meta"]))
    except Exception as exc:  # zip, npy and json errors all mean one thing here
        raise DataFormatError(f"{what} {path} is damaged or not an spsm file ({type(exc).__name__}).") from None
    return arrays
