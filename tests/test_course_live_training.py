"""spsm.course.train_live: a lesson's short run, scored before, after and shipped on the protocol's test steps."""

import pytest
import torch

from spsm.course import LIVE_STEPS, train_live
from spsm.course.live_training import LiveRun
from spsm.metrics.protocol import test_steps
from spsm.nn.build import build_module
from spsm.nn.checkpoint_path import checkpoint_path
from spsm.nn.config import ModelConfig
from spsm.nn.modules_io import load_modules
from spsm.slots.cache import toy_graphs
from spsm.train.loop import METRIC, score_module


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


def _run_with(name, before, after, shipped, losses):
    return LiveRun(name, "chair", METRIC[name], None, [0.0] * 3, [0.0] * 3, before, after, shipped, losses, 1.0)


def test_claims_hold_for_a_run_that_learned():
    run = _run_with("how", 45.0, 72.0, 91.5, (0.68, 0.43, 0.16))
    assert all(holds for _, holds in run.claims())
    assert run.report().count(": True") == 4


def test_claims_fail_for_a_run_that_did_not_learn():
    stuck = _run_with("what", 47.0, 49.0, 97.8, (20.0, 19.5, 0.9))
    claims = dict(stuck.claims())
    assert not claims["the test loss fell by more than 30%"]
    assert not claims["Avg Rank rose by more than 20 points"]
    assert stuck.report().count(": False") == 2


def test_the_where_claim_is_a_band_not_a_rise():
    # an untrained where module already scores the one-slot share: a short run may land a little below it
    claims = dict(_run_with("where", 73.0, 68.5, 97.0, (4.7, 2.49, 1.46)).claims())
    assert claims["Attach Acc stays within 10 points of where it started"]
    assert not dict(_run_with("where", 73.0, 50.0, 97.0, (4.7, 2.49, 1.46)).claims())[
        "Attach Acc stays within 10 points of where it started"
    ]


def test_the_short_run_makes_every_claim(run):
    # the fixture's 12-step how run: the loss falls, the shipped module is better still
    claims = dict(run.claims())
    assert claims["the shipped module's test loss is lower still"]
    assert claims["the shipped module scores higher still on Edge Acc"]
