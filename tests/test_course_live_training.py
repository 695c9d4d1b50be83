"""spsm.course.train_live: a lesson's short run, scored before, after and shipped on the protocol's test steps."""

import pytest
import torch

from spsm.course import LIVE_STEPS, train_live
from spsm.metrics.protocol import test_steps
from spsm.nn.build import build_module
from spsm.nn.checkpoint_path import checkpoint_path
from spsm.nn.config import ModelConfig
from spsm.nn.modules_io import load_modules
from spsm.slots.cache import toy_graphs
from spsm.train.loop import score_module


@pytest.fixture(scope="module")
def run():
    threads = torch.get_num_threads()
    result = train_live("how", "chair", steps=12, seed=3, progress=False)
    assert torch.get_num_threads() == threads  # the lesson's run gives the kernel its thread count back
    return result


def test_the_run_takes_the_steps_asked_for(run):
    assert len(run.losses) == 12
    assert 0 < run.seconds < run.total_seconds
    assert len(run.val) == 3 and all(0 <= v <= 100 for v in run.val)


def test_before_is_the_untrained_module_training_starts_from(run):
    torch.manual_seed(3)
    fresh = build_module("how", ModelConfig()).eval()
    steps = test_steps(toy_graphs("chair", "test"))
    assert run.before == pytest.approx(score_module("how", fresh, steps))


def test_shipped_is_the_checkpoints_stored_metric(run):
    # the checkpoint stores its metrics on the same 200 protocol test steps (fp16 weights, as scored here)
    _, _, stored = load_modules(checkpoint_path("chair"))
    assert run.shipped == pytest.approx(stored["edge_acc"], abs=0.01)


def test_a_dozen_steps_already_lower_the_test_loss(run):
    before, after, shipped = run.test_loss
    assert after < before
    assert shipped < after  # 6000 steps beat 12


def test_summary_names_the_metric_and_the_three_modules(run):
    text = run.summary()
    assert "edge_acc" in text and "test loss" in text
    assert f"{run.shipped:.1f}" in text


def test_bad_arguments_are_refused():
    with pytest.raises(ValueError, match="unknown module 'when'"):
        train_live("when")
    with pytest.raises(ValueError, match="too few"):
        train_live("how", steps=2)
    assert set(LIVE_STEPS) == {"where", "what", "how"}
