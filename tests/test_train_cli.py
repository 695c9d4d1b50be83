"""`spsm train` / `spsm eval-modules` end to end on a tiny run."""

import json
import subprocess
import sys
from pathlib import Path

import pytest
import torch
from helpers import spsm_json

from spsm.data.locate import packaged_data
from spsm.errors import SpsmError
from spsm.nn.checkpoint_path import checkpoint_path
from spsm.nn.config import ModelConfig
from spsm.nn.modules_io import load_modules
from spsm.train.config import config_overrides

run = spsm_json


def test_train_writes_a_safe_checkpoint_that_eval_reproduces(tmp_path):
    trained = run(
        "train",
        "--category",
        "lamp",
        "--epochs",
        "1",
        "--steps",
        "2",
        "--val-steps",
        "4",
        "--eval-steps",
        "6",
        "--out",
        str(tmp_path),
    )
    for key in ("attach_acc", "avg_rank", "edge_acc"):
        assert 0 <= trained[key] <= 100
    payload = torch.load(trained["checkpoint"], weights_only=True)  # data, not code
    assert set(payload["states"]) == {"where", "what", "how"} and payload["config"]["model"]["rounds"] == 10
    evaluated = run("eval-modules", "--category", "lamp", "--checkpoints", str(tmp_path), "--eval-steps", "6")
    recipe = evaluated.pop("recipe")
    lookalike, ceiling = evaluated.pop("edge_acc_lookalike"), evaluated.pop("edge_ceiling")
    assert evaluated.pop("how_decoys") == 0  # V_target alone highlighted
    assert evaluated == {
        **{k: trained[k] for k in ("attach_acc", "avg_rank", "edge_acc")},
        "missing_modules": [],
        "note": None,
        "checkpoint": trained["checkpoint"],
        "checkpoints": str(tmp_path),
    }
    # a look-alike answer counts as right, so that figure is never below the exact one
    assert 0 <= trained["edge_acc"] <= lookalike <= 100 and 0 < ceiling <= 100
    # the recipe of every module is stored and printed: schedule, seed, rate, steps
    assert set(recipe) == {"where", "what", "how"}
    assert recipe["how"]["schedule"] == "default" and recipe["how"]["steps"] == 2
    assert recipe["where"]["config"]["seed"] == 0 and recipe["what"]["config"]["lr"] == 1e-3
    modules, config, metrics = load_modules(trained["checkpoint"])
    assert metrics["edge_acc"] == trained["edge_acc"] and not any(m.training for m in modules.values())


def test_train_refuses_unknown_modules_and_zero_steps():
    for argv, text in (
        (["--module", "when"], "unknown module 'when'"),
        (["--steps", "0"], "--steps must be a positive"),
    ):
        out = subprocess.run(
            [sys.executable, "-m", "spsm", "train", "--category", "lamp", *argv], capture_output=True, text=True
        )
        assert out.returncode == 2 and text in out.stderr and "Traceback" not in out.stderr


def test_update_replaces_one_module_and_keeps_the_others(tmp_path):
    first = run(
        "train",
        "--category",
        "lamp",
        "--epochs",
        "1",
        "--steps",
        "2",
        "--val-steps",
        "4",
        "--eval-steps",
        "6",
        "--out",
        str(tmp_path),
    )
    before = torch.load(first["checkpoint"], weights_only=True)["states"]
    second = run(
        "train",
        "--category",
        "lamp",
        "--module",
        "where",
        "--epochs",
        "1",
        "--steps",
        "3",
        "--val-steps",
        "4",
        "--eval-steps",
        "6",
        "--seed",
        "1",
        "--out",
        str(tmp_path),
        "--update",
    )
    after = torch.load(second["checkpoint"], weights_only=True)["states"]
    assert set(after) == {"where", "what", "how"}
    for name in ("what", "how"):  # kept bit for bit
        assert all(torch.equal(before[name][k], after[name][k]) for k in before[name])
    assert any(not torch.equal(before["where"][k], after["where"][k]) for k in before["where"])
    assert second["curves"].endswith("curves_where.png")
    # the stored metrics describe the merged file: eval-modules reproduces them
    # (at eval-modules' default seed, whichever seed trained)
    evaluated = run("eval-modules", "--category", "lamp", "--checkpoints", str(tmp_path), "--eval-steps", "6")
    assert {k: evaluated[k] for k in ("attach_acc", "avg_rank", "edge_acc")} == {
        k: second[k] for k in ("attach_acc", "avg_rank", "edge_acc")
    }


def test_update_into_a_new_folder_keeps_the_shipped_modules_beside_the_new_one(tmp_path):
    trained = run(
        "train",
        *("--category", "lamp", "--module", "where", "--update", "--out", str(tmp_path)),
        *("--epochs", "1", "--steps", "2", "--val-steps", "4", "--eval-steps", "6"),
    )
    shipped = torch.load(checkpoint_path("lamp"), weights_only=True)["states"]
    merged = torch.load(trained["checkpoint"], weights_only=True)["states"]
    assert trained["kept_modules_from"] == str(tmp_path / "lamp" / "modules.pt")
    for name in ("what", "how"):  # the shipped modules, bit for bit
        assert all(torch.equal(merged[name][k], shipped[name][k]) for k in shipped[name])
    assert any(not torch.equal(merged["where"][k], shipped["where"][k]) for k in shipped["where"])


def test_update_of_own_data_without_a_checkpoint_says_so(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "spsm", "train", "--category", "lamp", "--module", "where", "--update"]
        + ["--out", str(tmp_path), "--data", str(packaged_data())],
        capture_output=True,
        text=True,
    )
    assert out.returncode != 0 and "Traceback" not in out.stderr and "modules.pt" in out.stderr


def test_set_takes_any_train_config_field_and_refuses_others():
    assert config_overrides(["semi_hard=one", "batch_size=8", "what_in_batch=true", "lr=0.002"]) == {
        "semi_hard": "one",
        "batch_size": 8,
        "what_in_batch": True,
        "lr": 0.002,
    }
    with pytest.raises(
        SpsmError, match=r"--set 'batchsize=8': expected FIELD=VALUE with a TrainConfig field: batch_size"
    ):
        config_overrides(["batchsize=8"])
    with pytest.raises(SpsmError, match="batch_size must be a whole number >= 1, got 'eight'"):
        config_overrides(["batch_size=eight"])
    with pytest.raises(SpsmError, match="keep must be one of best, last"):
        config_overrides(["keep=first"])


def test_set_reaches_the_stored_recipe_and_epochs_print_a_line(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "spsm", "train", "--category", "lamp", "--module", "what", "--set", "semi_hard=one"]
        + ["--epochs", "2", "--steps", "2", "--val-steps", "4", "--eval-steps", "6", "--out", str(tmp_path), "--json"],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 0, out.stderr
    trained = json.loads(out.stdout.strip().splitlines()[-1])
    assert "what epoch 1/2: validation avg_rank" in out.stdout + out.stderr
    assert "what epoch 2/2: validation avg_rank" in out.stdout + out.stderr
    recipe = torch.load(trained["checkpoint"], weights_only=True)["extra"]["recipe"]
    assert recipe["what"]["config"]["semi_hard"] == "one"
    assert Path(trained["curves"]).name == "curves_what.png"  # named for the module trained
    evaluated = run("eval-modules", "--category", "lamp", "--checkpoints", str(tmp_path), "--eval-steps", "6")
    assert evaluated["missing_modules"] == ["where", "how"] and "holds no where, how module" in evaluated["note"]


def test_resume_continues_from_the_checkpoint_and_never_comes_back_worse(tmp_path):
    first = run(
        "train",
        "--category",
        "lamp",
        "--epochs",
        "1",
        "--steps",
        "2",
        "--val-steps",
        "4",
        "--eval-steps",
        "6",
        "--out",
        str(tmp_path),
    )
    before = torch.load(first["checkpoint"], weights_only=True)["states"]
    # at a vanishing rate no epoch beats the start on validation, so the start's weights come back as they were
    # (a run that ignored the checkpoint would return a fresh random start instead)
    resumed = run(
        "train",
        "--category",
        "lamp",
        "--module",
        "how",
        "--epochs",
        "2",
        "--steps",
        "2",
        "--val-steps",
        "4",
        "--eval-steps",
        "6",
        "--seed",
        "1",
        "--lr",
        "1e-12",
        "--out",
        str(tmp_path),
        "--resume",
    )
    assert resumed["curves"].endswith("curves_how_resumed.png")
    after = torch.load(first["checkpoint"], weights_only=True)["states"]
    for name in ("where", "what", "how"):
        assert all(torch.equal(before[name][k], after[name][k]) for k in before[name])


def test_resume_needs_one_named_module(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "spsm", "train", "--category", "lamp", "--resume", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 2 and "--resume continues one module" in out.stderr and "Traceback" not in out.stderr


def test_eval_modules_without_a_trained_checkpoint_scores_the_shipped_one(tmp_path):
    from spsm.nn.checkpoint_path import checkpoint_path

    out = subprocess.run(
        [sys.executable, "-m", "spsm", "eval-modules", "--category", "lamp", "--eval-steps", "4", "--json", "--quiet"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )  # no out/checkpoints here
    assert out.returncode == 0, out.stderr
    evaluated = json.loads(out.stdout.strip().splitlines()[-1])
    assert evaluated["checkpoints"] == "shipped" and evaluated["checkpoint"] == str(checkpoint_path("lamp"))
    assert 0 <= evaluated["edge_acc"] <= 100


def test_merging_runs_name_their_curves_so_the_earlier_ones_stay():
    from spsm.train.workflow import curves_name

    assert curves_name(["where", "what", "how"], merged=False, resume=False) == "curves_all_modules.png"
    assert curves_name(["where"], merged=True, resume=False) == "curves_where.png"
    assert curves_name(["how"], merged=True, resume=True) == "curves_how_resumed.png"


def test_a_chain_in_a_worker_reports_every_epoch_and_every_run():
    from spsm.slots.cache import toy_graphs
    from spsm.train.config import TrainConfig
    from spsm.train.workflow import train_chain

    train, val = toy_graphs("lamp", "train")[:20], toy_graphs("lamp", "val")[:10]
    lines = []
    runs = [
        TrainConfig(epochs=2, steps_per_epoch=2, val_steps=4),
        TrainConfig(epochs=1, steps_per_epoch=2, val_steps=4),
    ]
    train_chain("how", train, val, ModelConfig(rounds=2, clique_rounds=2), runs, report=lines.append)
    epochs = [line for line in lines if " epoch " in line]
    assert [line.split(":")[0] for line in epochs] == ["how epoch 1/2", "how epoch 2/2", "how epoch 1/1"]
    assert sum("run" in line and "done" in line for line in lines) == 2
