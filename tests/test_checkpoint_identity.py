"""Checkpoints know what they are: category, data, the hash of their slot graphs, recipe, seed, versions; one made
for another category is refused in one sentence naming both, by every loader."""

import hashlib
import subprocess
from pathlib import Path

import pytest
import torch

import spsm
from spsm.cli import main
from spsm.data.locate import packaged_data
from spsm.errors import SpsmError
from spsm.nn.checkpoint_path import checkpoint_path
from spsm.nn.modules_io import load_modules

ROOT = Path(__file__).resolve().parents[1]
BEFORE = "e067ebb"
"""The last commit whose shipped checkpoints recorded no identity (their weights are compared with it)."""


def _stored(category: str) -> dict:
    return torch.load(checkpoint_path(category), weights_only=True)


@pytest.mark.parametrize("category", spsm.CATEGORIES)
def test_each_shipped_checkpoint_records_what_it_is(category):
    payload = _stored(category)
    identity = payload["extra"]["identity"]
    graphs = packaged_data() / "graphs" / f"{category}.npz"
    assert identity["category"] == category and identity["data"] == "toy_data"
    assert identity["graphs_sha256"] == hashlib.sha256(graphs.read_bytes()).hexdigest()
    assert identity["spsm"] == payload["spsm"] and "weights are unchanged" in identity["added"]
    recipe = payload["extra"]["recipe"]
    assert set(recipe) == {"where", "what", "how"} and all(
        r["recipe"] == "shipped" and r["runs"] for r in recipe.values()
    )


def _old_payload(category: str, tmp_path):
    path = f"toy_data/checkpoints/{category}/modules.pt"
    try:
        blob = subprocess.run(["git", "show", f"{BEFORE}:{path}"], cwd=ROOT, capture_output=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError):
        pytest.skip("the repository's history is not here (an installed package or a shallow clone)")
    (tmp_path / "old.pt").write_bytes(blob)
    return torch.load(tmp_path / "old.pt", weights_only=True), len(blob)


@pytest.mark.parametrize("category", spsm.CATEGORIES)
def test_the_shipped_weights_are_those_before_the_identity_was_added(category, tmp_path):
    old, old_size = _old_payload(category, tmp_path)
    new = _stored(category)
    assert new["states"].keys() == old["states"].keys()
    for module, state in old["states"].items():
        assert new["states"][module].keys() == state.keys()
        for key, tensor in state.items():
            stored = new["states"][module][key]
            assert stored.dtype == tensor.dtype and torch.equal(stored, tensor), (module, key)
    assert new["config"] == old["config"] and new["extra"]["metrics"] == old["extra"]["metrics"]
    assert "identity" not in old["extra"]
    assert abs(checkpoint_path(category).stat().st_size - old_size) < 4096  # metadata only


def test_another_categorys_checkpoint_is_refused_by_every_loader(tmp_path, capsys):
    chair = checkpoint_path("chair")
    with pytest.raises(SpsmError, match=r"trained for 'chair', not 'table'; give a table checkpoint"):
        spsm.load_pretrained(chair, category="table")
    with pytest.raises(SpsmError, match="trained for 'chair', not 'lamp'"):
        load_modules(chair, category="lamp")
    assert set(load_modules(chair, category="chair")[0]) == {"where", "what", "how"}
    # --update merges into the checkpoint of --out: one of another category is refused before training
    (tmp_path / "lamp").mkdir()
    (tmp_path / "lamp" / "modules.pt").write_bytes(chair.read_bytes())
    argv = ["train", "--category", "lamp", "--module", "how", "--update", "--out", str(tmp_path), "--quiet"]
    assert main(argv) == 2
    assert "trained for 'chair', not 'lamp'" in capsys.readouterr().err


def test_a_trained_checkpoint_records_its_category_data_seed_and_versions(tmp_path, capsys):
    argv = ["train", "--category", "lamp", "--module", "how", "--seed", "3", "--out", str(tmp_path)]
    tiny = ["--epochs", "1", "--steps", "2", "--val-steps", "4", "--eval-steps", "6", "--quiet", "--json"]
    assert main([*argv, *tiny]) == 0
    payload = torch.load(tmp_path / "lamp" / "modules.pt", weights_only=True)
    identity = payload["extra"]["identity"]
    graphs = packaged_data() / "graphs" / "lamp.npz"
    assert identity["category"] == "lamp" and identity["seed"] == 3
    assert Path(identity["data"]) == packaged_data().resolve() and identity["data_chosen_by"] == "the packaged data"
    assert identity["graphs_sha256"] == hashlib.sha256(graphs.read_bytes()).hexdigest()
    assert identity["spsm"] == spsm.__version__ and identity["torch"] == str(torch.__version__)
    assert payload["extra"]["recipe"]["how"]["config"]["seed"] == 3
