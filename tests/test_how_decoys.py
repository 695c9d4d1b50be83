"""Test-time decoys of the how module (not in the paper): which slots, and the same numbers everywhere."""

import dataclasses

import numpy as np
import pytest
import torch

from spsm.generate.loop import GenerationOptions
from spsm.generate.model import load_pretrained
from spsm.generate.scoring import highlighted
from spsm.metrics.modules import edge_accuracy, predicted_edges
from spsm.metrics.protocol import test_steps
from spsm.nn.how_decoys import TEST_DECOYS, decoys
from spsm.slots.cache import toy_graphs


def test_decoys_are_other_unattached_slots_chosen_by_the_key():
    free, v = np.array([2, 3, 5, 8, 9]), np.array([3, 8])
    a = decoys(free, v, 2, b"step")
    assert len(a) == 2 and set(a) <= {2, 5, 9} and list(a) == sorted(a)
    assert np.array_equal(a, decoys(free, v, 2, b"step"))  # one step, one answer
    picks = {tuple(decoys(free, v, 1, bytes([k]))) for k in range(40)}
    assert picks == {(2,), (5,), (9,)}  # every other free slot can be drawn
    assert list(decoys(free, v, 9, b"")) == [2, 5, 9]  # no more than there are
    assert len(decoys(free, v, 0, b"step")) == 0 and len(decoys(v, v, 3, b"")) == 0
    with pytest.raises(ValueError, match="decoys"):
        decoys(free, v, -1)


@pytest.fixture(scope="module")
def table():
    torch.set_num_threads(1)
    return load_pretrained("table")


def test_generation_scores_with_decoys_as_the_module_does(table):
    g = toy_graphs("table", "test")[0]
    open_graph = dataclasses.replace(g, contact_edges=np.zeros((0, 2), np.int64))  # every slot unattached
    v, cands, how = np.array([0, 2]), [5, 17, 40], table.modules["how"]
    assert np.array_equal(highlighted(g, v, 1), v)  # no unattached slot to spare: V_target alone
    plain = table.scorer.how_probs([(open_graph, v, cands)])[0]
    slots = np.arange(g.num_slots)
    for count in (1, g.num_slots):
        lit = highlighted(open_graph, v, count)
        assert len(lit) == min(2 + count, g.num_slots) and set(v) < set(lit)
        mine = table.scorer.how_probs([(open_graph, v, cands, count)])[0]
        extra = np.setdiff1d(lit, v)
        with torch.no_grad():
            theirs = [
                torch.sigmoid(how.pair_logits([open_graph], [slots], [v], [table.bank.cliques[c]], [extra])[0]).numpy()
                for c in cands
            ]
        for a, b in zip(mine, theirs):
            assert np.allclose(a, b, rtol=1e-4, atol=1e-9)
    # every other slot highlighted: the module sees it (one far slot may not reach V_target's features)
    assert not all(np.allclose(a, c, rtol=1e-3, atol=0) for a, c in zip(mine, plain))


def test_edge_accuracy_without_decoys_is_the_papers_and_decoys_stay_off_the_rows(table):
    steps = test_steps(toy_graphs("table", "test"), n=30)
    how = table.modules["how"]
    plain = predicted_edges(how, steps)
    assert predicted_edges(how, steps, 0) == plain
    with_decoy = predicted_edges(how, steps, 1)
    for s, got in zip(steps, with_decoy):
        assert {a for a, _ in got} == set(int(x) for x in s.target_slots)  # rows are V_target only
    assert edge_accuracy(how, steps, 0) == edge_accuracy(how, steps)


def test_generation_highlights_the_default_decoys_and_zero_gives_the_papers_input(table, monkeypatch):
    assert GenerationOptions().how_decoys == TEST_DECOYS == 1  # the official code's number
    asked = []
    real = table.scorer.how_probs

    def recording(queries):
        asked.extend(len(q) for q in queries)
        return real(queries)

    monkeypatch.setattr(table.scorer, "how_probs", recording)
    for count, query_length in ((TEST_DECOYS, 4), (0, 3)):
        asked.clear()
        list(table.attempts(range(2), 0, GenerationOptions(how_decoys=count)))
        assert asked and set(asked) == {query_length}  # (graph, V_target, candidates[, decoys])
