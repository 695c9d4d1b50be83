import functools
import os

import pytest

# The notebooks are executed and committed with one torch thread (notebooks/execute.py); nbval's kernels
# inherit this, so they recompute in the same floating-point order, and on a 2-core machine that is busy
# with anything else two spinning OpenMP threads per kernel no longer slow a cell tenfold.
os.environ.setdefault("OMP_NUM_THREADS", "1")

import spsm


@functools.cache
def _graphs(category: str, n: int):
    shapes = spsm.load_toy(category, "test")[:n]
    return shapes, [spsm.extract_slot_graph(s) for s in shapes]


@pytest.fixture(scope="session")
def toy_graphs():
    """A few extracted test shapes per category: (shapes, graphs), cached for the session."""
    return lambda category, n=8: _graphs(category, n)
