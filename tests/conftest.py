import functools

import pytest

import spsm


@functools.lru_cache(maxsize=None)
def _graphs(category: str, n: int):
    shapes = spsm.load_toy(category, "test")[:n]
    return shapes, [spsm.extract_slot_graph(s) for s in shapes]


@pytest.fixture(scope="session")
def toy_graphs():
    """A few extracted test shapes per category: (shapes, graphs), cached for the session."""
    return lambda category, n=8: _graphs(category, n)
