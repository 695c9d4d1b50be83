"""The random-retrieval baseline of Table 1: the what module replaced by a uniform order over the bank."""

import numpy as np
import pytest

import spsm
from spsm.errors import SpsmError
from spsm.generate.loop import GenerationOptions


@pytest.fixture(scope="module")
def table_model():
    return spsm.load_pretrained("table")


def test_random_retrieval_scores_are_uniform_draws_and_graphs_stay_valid(table_model):
    report = table_model.run(4, seed=3, retrieval="random", assemble=False, max_attempts=64)
    assert report.accepted >= 1
    for trace in [s.trace for s in report.shapes] + report.rejected_traces:
        for step in trace.steps:
            scores = [c.nll for c in step.candidates]
            # the "NLL" of the baseline is a uniform draw, and no symmetry tier re-orders it
            assert all(0.0 <= x < 1.0 for x in scores) and all(c.tier == 0 for c in step.candidates)
    for shape in report.shapes:
        ends = np.bincount(np.asarray(shape.graph.contact_edges).ravel(), minlength=shape.graph.num_slots)
        assert (ends == 1).all()


def test_random_retrieval_differs_from_the_what_module(table_model):
    ours = table_model.run(4, seed=1, assemble=False, max_attempts=64)
    rand = table_model.run(4, seed=1, retrieval="random", assemble=False, max_attempts=64)

    def key(rep):
        return [tuple(s.part_bank) for s in rep.shapes]

    assert key(ours) != key(rand)


def test_an_unknown_retrieval_is_refused(table_model):
    with pytest.raises(SpsmError, match="retrieval must be one of what, random"):
        table_model.run(2, retrieval="nearest")
    with pytest.raises(ValueError, match="retrieval must be"):
        GenerationOptions(retrieval="nearest")
