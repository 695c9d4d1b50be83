"""A researcher's runs record what they used, and can be scored from the command line or from Python."""

import hashlib
import json
import subprocess
import sys
from pathlib import Path

import pytest
from helpers import spsm_json

import spsm
from spsm.nn.checkpoint_path import checkpoint_path


def test_generate_records_options_checkpoint_and_data_and_scores_its_shapes(tmp_path):
    result = spsm_json(
        "generate", "--category", "lamp", "-n", "3", "--nll-margin", "40", "--out", str(tmp_path), "--score"
    )
    shipped = checkpoint_path("lamp")
    assert result["checkpoint"] == {
        "path": str(shipped.resolve()),
        "sha256": hashlib.sha256(shipped.read_bytes()).hexdigest(),
    }
    assert result["options"]["nll_margin"] == 40 and result["options"]["nll_margin_symmetry"] == 100
    assert result["data"]["chosen_by"] == "the packaged data" and result["seed"] == 0
    assert result["accepted_beyond_n"] == result["accepted"] - result["shapes"] >= 0
    score = result["score"]
    assert score["shapes"] == 3 and score["fd"] is None and score["fool"] is None  # basic: no PointNets
    low, high = score["intervals"]["stab"]
    assert low <= score["stab"] <= high and 0 <= score["root"] <= 100
    for graph in Path(result["out"]).glob("*.json"):  # every written shape carries the same record
        run = json.loads(graph.read_text())["run"]
        assert run["options"] == result["options"] and run["checkpoint"] == result["checkpoint"]


def test_no_assembly_reports_no_assembly_time(tmp_path):
    result = spsm_json("generate", "--category", "table", "-n", "2", "--no-assemble", "--out", str(tmp_path))
    assert result["assembly_s"] is None and result["hydration_s"] >= 0 and result["assembly"] is None


def test_score_refuses_no_assemble_in_one_sentence(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "spsm", "generate", "-n", "1", "--no-assemble", "--score", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert out.returncode == 2 and "--score needs assembled shapes" in out.stderr


def test_evaluate_takes_a_checkpoint_file_and_records_it(tmp_path):
    shipped = checkpoint_path("lamp")
    copy = tmp_path / "mine.pt"
    copy.write_bytes(shipped.read_bytes())
    row = spsm_json(
        "evaluate",
        "--category",
        "lamp",
        "-n",
        "2",
        "--no-fool",
        "--checkpoints",
        str(copy),
        "--out",
        str(tmp_path / "e"),
    )
    assert row["run"]["checkpoint"]["path"] == str(copy.resolve())
    assert row["run"]["checkpoint"]["sha256"] == hashlib.sha256(shipped.read_bytes()).hexdigest()
    assert row["shapes"] == 2 and row["fd"] is not None and row["fool"] is None


def test_score_report_from_python_matches_the_options_of_its_run():
    model = spsm.load_pretrained("lamp", device="cpu")
    report = model.run(2, seed=1, max_parts=6)
    row = spsm.score_report(report)
    assert row["run"]["options"]["max_parts"] == 6 and row["shapes"] == len(report.shapes)
    assert all(s.graph.num_parts <= 6 for s in report.shapes)
    with pytest.raises(spsm.SpsmError, match="scoring needs assembled shapes"):
        spsm.score_report(model.run(1, seed=1, assemble=False))
