"""Named recipes (``spsm train --recipe``): the shipped history as data, chains of runs, one tiny run end to end."""

import re
import subprocess
import sys
from pathlib import Path

import torch

from spsm.nn.checkpoint import round_to_stored
from spsm.nn.checkpoint_path import checkpoint_path
from spsm.nn.modules_io import load_modules
from spsm.slots.cache import toy_graphs
from spsm.train import recipes
from spsm.train.loop import train_module
from spsm.train.recipes import SHIPPED, Run, module_chains
from spsm.train.workflow import evaluate_checkpoint, train_recipe

README = Path(__file__).resolve().parents[1] / "toy_data" / "checkpoints" / "README.md"


def test_the_shipped_recipe_is_the_command_table_of_the_checkpoints_readme():
    rows = re.findall(r"^\| (?:\w+)? *\| `(spsm train [^`]+)` \| \d+ \|$", README.read_text(), re.M)
    assert rows == [run.command(category) for category, runs in SHIPPED.items() for run in runs]


def test_a_chain_starts_at_the_last_fresh_run_of_its_module():
    runs = (
        Run("all"),
        Run("what", "resume", epochs=5, seed=1),
        Run("what", epochs=60),  # --update: the two runs before no longer count for what
        Run("what", "resume", epochs=7, lr=3e-4, seed=1),
        Run("how", "resume", epochs=3, seed=2),
    )
    chains = module_chains(runs)
    assert chains["where"] == [Run("where")]
    assert chains["what"] == [Run("what", epochs=60), Run("what", "resume", epochs=7, lr=3e-4, seed=1)]
    assert chains["how"] == [Run("how"), Run("how", "resume", epochs=3, seed=2)]
    # every run of the shipped history draws its what negatives as the runs of the time did
    assert {r.config().negatives_from for rs in SHIPPED.values() for r in rs} == {"cliques"}


def test_a_tiny_recipe_trains_each_chain_and_stores_its_commands(tmp_path, monkeypatch, capsys):
    tiny = (
        Run("all", epochs=1, steps_per_epoch=2),
        Run("what", "resume", epochs=1, steps_per_epoch=2, lr=5e-4, seed=1),
        Run("how", epochs=1, steps_per_epoch=3),
    )
    monkeypatch.setitem(recipes.RECIPES, "tiny", {"lamp": tiny})
    result = train_recipe("lamp", tmp_path, "tiny", eval_steps=6, workers=1, progress=True)
    modules, _, metrics = load_modules(result["checkpoint"])
    stored = torch.load(result["checkpoint"], weights_only=True)["extra"]["recipe"]
    assert stored["what"]["runs"] == [
        "spsm train --category lamp --module what --epochs 1 --steps 2 --update",
        "spsm train --category lamp --module what --epochs 1 --steps 2 --seed 1 --lr 5e-4 --resume",
    ]
    assert stored["how"]["steps"] == 3 and stored["where"]["steps"] == 2
    assert {k: result[k] for k in ("attach_acc", "avg_rank", "edge_acc")} == metrics
    lines = capsys.readouterr().err.splitlines()  # one line per validated epoch and per run of each chain
    assert [line.split(":")[0].split(",")[0] for line in lines if line.startswith("lamp what")] == [
        "lamp what epoch 1/1",
        "lamp what",
        "lamp what epoch 1/1",
        "lamp what",
    ]
    assert [line.split(",")[0] for line in lines if line.startswith("lamp what: run")] == [
        "lamp what: run 1 of 2 done",
        "lamp what: run 2 of 2 done",
    ]

    # the same runs by hand: the what module continues from the first run's fp16 weights
    train, val = toy_graphs("lamp", "train"), toy_graphs("lamp", "val")
    first, _ = train_module("what", train, val, tc=tiny[0].config(), progress=False)
    round_to_stored(first)
    what, _ = train_module("what", train, val, tc=tiny[1].config(), progress=False, start_from=first)
    how, _ = train_module("how", train, val, tc=tiny[2].config(), progress=False)
    for mine, shipped in ((what, modules["what"]), (how, modules["how"])):
        round_to_stored(mine)
        for key, value in mine.state_dict().items():
            assert torch.equal(value, shipped.state_dict()[key]), key

    # eval-modules prints the stored recipe
    assert evaluate_checkpoint("lamp", tmp_path, eval_steps=4)["recipe"] == stored


def test_eval_modules_names_the_shipped_runs_of_a_file_that_stores_none():
    shipped = checkpoint_path("lamp", None).parent.parent
    recipe = evaluate_checkpoint("lamp", shipped, eval_steps=4)["recipe"]
    assert recipe["what"]["runs"] == [r.command("lamp") for r in SHIPPED["lamp"][1:]]
    assert recipe["where"]["runs"] == ["spsm train --category lamp --module where --update"]


def test_recipe_refuses_flags_it_would_override():
    for argv, text in (
        (["--recipe", "shipped", "--schedule", "class"], "drop --schedule class"),
        (["--recipe", "shipped", "--module", "how", "--lr", "1e-4"], "drop --module how, --lr"),
        (["--recipe", "newest"], "unknown recipe 'newest'"),
    ):
        out = subprocess.run(
            [sys.executable, "-m", "spsm", "train", "--category", "lamp", *argv], capture_output=True, text=True
        )
        assert out.returncode == 2 and text in out.stderr and "Traceback" not in out.stderr, out.stderr
