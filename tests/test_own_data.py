"""Your own shapes, end to end: a PartNet-layout folder -> spsm partnet -> graphs -> train -> generate -> evaluate,
under a category name of the data's own ("bench"), with every input folder accounted for."""

import hashlib
import json

import pytest
import torch
from helpers import spsm_json

from spsm.cli import main
from spsm.train import workflow


@pytest.fixture(scope="module")
def example(tmp_path_factory):
    root = tmp_path_factory.mktemp("partnet")
    return root, spsm_json("partnet", "--example", str(root / "pn"))


def convert(root, splits, out):
    args = ["--root", str(root / "pn"), "--splits", str(splits), "--category", "Chair", "--name", "bench"]
    converted = spsm_json("partnet", *args, "--out", str(out))
    spsm_json("graphs", "--data", str(out), "--category", "bench")
    return converted


TRAIN = ["--epochs", "1", "--steps", "2", "--val-steps", "4", "--eval-steps", "6"]
USABLE = ["--epochs", "1", "--steps", "25", "--val-steps", "8", "--eval-steps", "20", "--set", "negatives=8"]
"""Modules trained this little stop at once (rule 1) or attach; 25 steps make shapes (2 steps: none)."""


def test_every_folder_is_kept_rejected_skipped_or_outside_the_splits(example, tmp_path):
    root, made = example
    converted = convert(root, made["splits"], tmp_path / "data")
    assert converted["category"] == "bench" and (tmp_path / "data" / "bench.npz").is_file()
    kept = sum(converted["splits"].values())
    accounted = kept + sum(converted["rejected"].values()) + sum(converted["skipped"].values())
    assert accounted + len(converted["not_in_any_split"]) == made["folders"]
    assert set(made["not_in_any_split"]) <= set(converted["not_in_any_split"])
    assert set(converted["rejected"]) == set(made["broken"]) - {"other-category"}


def test_an_empty_split_is_one_sentence_before_training(example, tmp_path):
    root, made = example
    splits = tmp_path / "splits"
    splits.mkdir()
    for split in ("train", "val", "test"):
        records = json.loads((root / "pn" / "splits" / f"Chair.{split}.json").read_text())
        (splits / f"Chair.{split}.json").write_text(json.dumps([] if split == "test" else records))
    convert(root, splits, tmp_path / "data")
    out = spsm_json(
        "train", "--category", "bench", "--data", str(tmp_path / "data"), "--out", str(tmp_path / "c"), *TRAIN, ok=False
    )
    assert out.returncode == 2 and "Traceback" not in out.stderr and len(out.stderr.strip().splitlines()) == 1
    assert "the test split of the data holds no slot graph of two or more parts" in out.stderr
    assert not (tmp_path / "c").exists()  # refused before anything was trained or written


def test_a_failure_after_training_keeps_the_checkpoint_and_says_where(example, tmp_path, monkeypatch, capsys):
    root, made = example
    convert(root, made["splits"], tmp_path / "data")

    def broken(*args, **kwargs):
        raise RuntimeError("scoring broke")

    monkeypatch.setattr(workflow, "module_metrics", broken)
    argv = ["train", "--category", "bench", "--module", "how", "--data", str(tmp_path / "data")]
    assert main([*argv, "--out", str(tmp_path / "c"), *TRAIN, "--quiet"]) == 2
    saved = tmp_path / "c" / "bench" / "modules.pt"
    assert f"they are saved without metrics in {saved}" in capsys.readouterr().err
    assert set(torch.load(saved, weights_only=True)["states"]) == {"how"}


def test_an_own_category_trains_generates_and_evaluates(example, tmp_path):
    root, made = example
    data = tmp_path / "data"
    convert(root, made["splits"], data)
    trained = spsm_json(
        "train", "--category", "bench", "--data", str(data), "--out", str(data / "checkpoints"), *USABLE
    )
    assert trained["checkpoint"] == str(data / "checkpoints" / "bench" / "modules.pt")
    record = trained["record"]  # what ran: the file written, its seed and data
    assert (
        record["checkpoint"]["sha256"]
        == hashlib.sha256((data / "checkpoints" / "bench" / "modules.pt").read_bytes()).hexdigest()
    )
    assert record["seed"] == 0 and record["data"]["folder"] == str(data.resolve())
    assert (
        record["data"]["files"]["graphs/bench.npz"]
        == hashlib.sha256((data / "graphs/bench.npz").read_bytes()).hexdigest()
    )
    made_shapes = spsm_json(
        "generate",
        "--category",
        "bench",
        "--data",
        str(data),
        "-n",
        "2",
        "--max-attempts",
        "40",
        "--out",
        str(tmp_path / "g"),
        "--score",
    )
    assert made_shapes["data"]["folder"] == str(data.resolve())
    assert made_shapes["checkpoint"]["path"] == trained["checkpoint"]
    assert made_shapes["category"] == "bench" and made_shapes["score"]["fd"] is None  # no PointNet for benches
    row = spsm_json(
        "evaluate", "--category", "bench", "--data", str(data), "-n", "2", "--no-fool", "--max-attempts", "40",
        "--out", str(tmp_path / "evaluate"),
    )  # fmt: skip
    assert row["run"]["category"] == "bench" and row["shapes"] == 2 and row["fd"] is None


def test_a_category_the_data_does_not_hold_names_what_it_holds(tmp_path):
    out = spsm_json("generate", "--category", "sofa", "-n", "1", "--out", str(tmp_path), ok=False)
    assert out.returncode == 2 and "unknown category 'sofa'" in out.stderr
    assert "holds chair, table, storage, lamp" in out.stderr
