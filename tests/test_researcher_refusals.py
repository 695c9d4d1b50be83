"""A researcher's twenty bad inputs: each is one sentence naming its cause and exit 2, before any work.

The work a refusal must come before (training, generating, scoring) is replaced by a function that fails the
test if it is reached, so "before" is checked, not timed.  A folder even root cannot write is a path under
/proc; a read-only folder is also tried where the tests do not run as root.
"""

import json
import os
import sys
from pathlib import Path

import pytest
import torch
from partnet_fixture import write_chair

from spsm.cli import main
from spsm.nn.checkpoint_path import checkpoint_path

UNWRITABLE = "/proc/spsm-cannot-write/out"  # /proc takes no new folders, not even from root
TINY_TRAIN = ["--epochs", "1", "--steps", "2", "--val-steps", "4", "--eval-steps", "6", "--quiet"]


def refusal(argv, capsys) -> str:
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2, err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1, err
    return err


def never(what):
    def reached(*args, **kwargs):
        raise AssertionError(f"{what} started before the refusal")

    return reached


@pytest.fixture
def no_work(monkeypatch):
    """Training, generation and scoring fail the test if any of them starts."""
    from spsm.evaluation import rows
    from spsm.generate import model, to_folder
    from spsm.train import workflow
    from spsm.workflows import demo

    monkeypatch.setattr(workflow, "train_category", never("training"))
    monkeypatch.setattr(to_folder, "generate_to_folder", never("generation"))
    monkeypatch.setattr(demo, "run_demo", never("the demo"))
    monkeypatch.setattr(model, "load_pretrained", never("loading the modules"))
    monkeypatch.setattr(rows, "evaluate_method", never("evaluation"))


def _a_file(tmp_path) -> str:
    path = tmp_path / "a-file"
    path.write_text("in the way")
    return str(path)


# ------------------------------------------------------------------ 1-6: output folders, before any work
@pytest.mark.parametrize("command", ["train", "generate", "demo"])
def test_an_output_that_is_a_file_is_refused_before_work(command, tmp_path, capsys, no_work):
    err = refusal([command, "--out", _a_file(tmp_path)], capsys)
    assert "is a file, not a folder" in err
    err = refusal([command, "--out", str(Path(_a_file(tmp_path)) / "below")], capsys)
    assert "cannot be made" in err and "is a file" in err


@pytest.mark.parametrize("command", ["train", "generate", "demo"])
def test_an_output_that_cannot_be_written_is_refused_before_work(command, capsys, no_work):
    err = refusal([command, "--out", UNWRITABLE], capsys)
    assert f"--out {UNWRITABLE} cannot be written" in err


@pytest.mark.skipif(sys.platform == "win32" or os.geteuid() == 0, reason="root writes into read-only folders")
def test_a_read_only_output_is_refused_before_training(tmp_path, capsys, no_work):
    folder = tmp_path / "ro"
    folder.mkdir()
    folder.chmod(0o555)
    try:
        assert "cannot be written" in refusal(["train", "--out", str(folder)], capsys)
    finally:
        folder.chmod(0o755)


def test_a_save_that_fails_after_training_keeps_the_modules_beside_the_working_directory(tmp_path, capsys, monkeypatch):
    out = tmp_path / "out"
    (out / "lamp" / "modules.pt").mkdir(parents=True)  # writable folder, but the file's place is taken
    monkeypatch.chdir(tmp_path)
    err = refusal(["train", "--category", "lamp", "--module", "how", "--out", str(out), *TINY_TRAIN], capsys)
    rescued = tmp_path / "spsm-lamp-modules.pt"
    assert f"saved in {rescued} instead" in err
    payload = torch.load(rescued, weights_only=True)
    assert set(payload["states"]) == {"how"} and payload["extra"]["identity"]["category"] == "lamp"


# ---------------------------------------------------------------- 7-8: checkpoints of another category
def test_another_categorys_checkpoint_is_refused_by_generate(tmp_path, capsys):
    table = str(checkpoint_path("table"))
    err = refusal(["generate", "--category", "chair", "--checkpoints", table, "--out", str(tmp_path)], capsys)
    assert "trained for 'table', not 'chair'" in err
    assert not (tmp_path / "chair").exists()


def test_a_bench_checkpoint_is_refused_by_eval_modules(tmp_path, capsys):
    payload = torch.load(checkpoint_path("chair"), weights_only=True)
    payload["extra"]["identity"] = {**payload["extra"]["identity"], "category": "bench"}
    bench = tmp_path / "bench.pt"
    torch.save(payload, bench)
    err = refusal(["eval-modules", "--category", "chair", "--checkpoints", str(bench)], capsys)
    assert "trained for 'bench', not 'chair'" in err and str(bench) in err


# ------------------------------------------------------------------------ 9-15: training values
@pytest.mark.parametrize(
    "argv, words",
    [
        (["--set", "how_extra_slots=-1"], "how_extra_slots must be a whole number >= 0"),
        (["--set", "lr=-1"], "lr must be a number > 0"),
        (["--lr", "-1"], "--lr must be a number > 0"),
        (["--set", "epochs=0"], "epochs must be a whole number >= 1"),
        (["--set", "semi_hard=banana"], "semi_hard must be one of all, one, mean"),
        (["--set", "semi_hard=banana", "--module", "how"], "semi_hard must be one of"),
        (["--set", "grad_clip=nan"], "grad_clip must be a number > 0, got 'nan'"),
        (["--epochs", "3", "--set", "epochs=1"], "epochs is given twice, by --epochs 3 and --set epochs=1"),
    ],
)
def test_training_values_are_refused_before_training(argv, words, tmp_path, capsys, no_work):
    assert words in refusal(["train", *argv, "--out", str(tmp_path / "out")], capsys)
    assert not (tmp_path / "out").exists()


# ----------------------------------------------------------------------- 16-17: generation inputs
def test_a_probability_above_one_is_refused(tmp_path, capsys, no_work):
    err = refusal(["generate", "--where-continue-min", "1.5", "--out", str(tmp_path)], capsys)
    assert "where_continue_min must be a number in [0, 1], got 1.5" in err


@pytest.mark.parametrize("command", ["generate", "evaluate", "train", "eval-modules"])
def test_a_missing_data_folder_is_named_as_such(command, tmp_path, capsys, no_work):
    err = refusal([command, "--data", str(tmp_path / "nowhere")], capsys)
    assert f"--data {tmp_path / 'nowhere'}: the data folder does not exist" in err
    assert "checkpoint" not in err


# ----------------------------------------------------------------- 18: an empty split a score reads
@pytest.fixture(scope="module")
def no_test_split(tmp_path_factory):
    """Own data ("bench") whose test split is empty."""
    from helpers import spsm_json

    root = tmp_path_factory.mktemp("own")
    made = spsm_json("partnet", "--example", str(root / "pn"))
    splits = root / "splits"
    splits.mkdir()
    for split in ("train", "val", "test"):
        records = json.loads((Path(made["splits"]) / f"Chair.{split}.json").read_text())
        (splits / f"Chair.{split}.json").write_text(json.dumps([] if split == "test" else records))
    data = root / "data"
    args = ["--root", str(root / "pn"), "--splits", str(splits), "--category", "Chair", "--name", "bench"]
    spsm_json("partnet", *args, "--out", str(data))
    spsm_json("graphs", "--data", str(data), "--category", "bench")
    return data


def test_an_empty_test_split_is_named_with_what_needs_it(no_test_split, capsys, no_work):
    err = refusal(["evaluate", "--category", "bench", "--data", str(no_test_split)], capsys)
    assert "the test split of the data holds no shape" in err and "needs it for Fool" in err
    assert "--no-fool" in err


def test_an_empty_test_split_is_named_by_generate_score_full(no_test_split, tmp_path, capsys, no_work):
    argv = ["generate", "--category", "bench", "--data", str(no_test_split), "--score", "full", "--out", str(tmp_path)]
    err = refusal(argv, capsys)
    assert "generate --score needs it for Fool" in err


# --------------------------------------------------------- 19-20: the converter names each rejected folder
def test_the_converter_names_each_rejected_folder_with_its_reason(tmp_path, capsys):
    root = tmp_path / "pn"
    write_chair(root, "2001")
    (write_chair(root, "2002") / "objs" / "new-4.obj").write_text("")  # a corrupt .obj
    hierarchy = write_chair(root, "2003") / "result_after_merging.json"
    hierarchy.write_text(hierarchy.read_text()[:50])  # a corrupt hierarchy JSON
    argv = ["partnet", "--root", str(root), "--category", "Chair", "--out", str(tmp_path / "out")]
    assert main([*argv, "--json", "--quiet", "--verbose"]) == 0
    captured = capsys.readouterr()
    result = json.loads(captured.out.strip().splitlines()[-1])
    named = {r["folder"]: r["reason"] for r in result["rejected_folders"]}
    assert named == {"2002": "bad-mesh", "2003": "malformed-json"}, result["rejected_folders"]
    lines = captured.err.strip().splitlines()
    assert [line.split()[1] for line in lines] == ["2002", "2003"] and "(bad-mesh)" in lines[0]


@pytest.mark.parametrize("command", ["train", "generate", "evaluate", "demo", "eval-modules"])
def test_a_negative_seed_is_refused_by_every_command(command, capsys, no_work):
    assert "a seed is a whole number >= 0, got '-1'" in refusal([command, "--seed=-1"], capsys)
