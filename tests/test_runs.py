"""Runs that say what ran and own their folder: ``run.json``, full-precision records read back into
``spsm.score_report``, ``shapes.csv``, refusal of a reused ``--out`` (``--force`` to replace), ``--seeds``,
``--sweep`` and ``spsm compare`` on real small runs of tables."""

import csv
import functools
import json

import pytest
from helpers import spsm_json

import spsm
from spsm.evaluation.intervals import wilson
from spsm.workflows.manifest import read_manifest, run_files


@functools.cache
def _run(tmp, *argv):
    return spsm_json(*argv, "--out", str(tmp))


@pytest.fixture(scope="module")
def scored(tmp_path_factory):
    """One scored generate run (3 tables) and one evaluate run (3 tables, FD, a rule-1 threshold of 0.999)."""
    gen, ev = tmp_path_factory.mktemp("gen"), tmp_path_factory.mktemp("ev")
    summary = _run(gen, "generate", "--category", "table", "-n", "3", "--score")
    row = _run(ev, "evaluate", "--category", "table", "-n", "3", "--no-fool", "--where-continue-min", "0.999")
    return gen, summary, ev, row


def test_a_run_lists_exactly_the_files_it_made(scored):
    gen, summary, _, _ = scored
    manifest = read_manifest(gen)
    on_disk = sorted(str(p.relative_to(gen)) for p in gen.rglob("*") if p.is_file() and p.name != "run.json")
    assert manifest["files"] == on_disk
    assert manifest["command"] == "generate" and manifest["argv"][:2] == ["spsm", "generate"]
    assert len(run_files(gen, ".json")) == summary["shapes"] == 3


def test_records_keep_full_precision_and_say_what_ran(scored):
    _, _, ev, row = scored
    run = row["run"]
    assert run["options"]["where_continue_min"] == 0.999  # rounded to 2 digits it read 1.0
    assert (run["n"], run["max_attempts"]) == (3, 75)
    assert set(run["versions"]) == {"spsm", "torch", "numpy", "python"} and run["versions"]["torch"]
    from spsm.generate.provenance import file_sha256

    folder = run["data"]["folder"]
    assert run["data"]["files"]["graphs/table.npz"] == file_sha256(f"{folder}/graphs/table.npz")
    fd_net = row["networks"]["fd"]
    assert fd_net["sha256"] == file_sha256(fd_net["path"]) and row["networks"]["fool"] is None
    assert row["fd"] != round(row["fd"], 2) or row["fd"] == 0  # not rounded
    assert read_manifest(ev)["record"]["variants"][0]["rows"]["table"]["run"] == run


@pytest.mark.parametrize("which", ["evaluate --json", "generate run.json"])
def test_a_record_read_back_into_score_report_gives_the_same_row(scored, which):
    gen, _, _, row = scored
    record = row if which == "evaluate --json" else read_manifest(gen)
    expected = row if which == "evaluate --json" else record["record"]["variants"][0]["rows"]["table"]
    again = spsm.score_report(record)
    for key in ("root", "stab", "fool", "fd", "parts", "novel", "multi_source", "shapes"):
        assert again[key] == (expected[key] if expected[key] is None else pytest.approx(expected[key], rel=1e-9)), key
    assert again["intervals"].keys() == expected["intervals"].keys()
    assert all(again["intervals"][k] == pytest.approx(v) for k, v in expected["intervals"].items())
    assert again["run"]["options"] == expected["run"]["options"]


def test_shapes_csv_has_every_shape_and_every_rejected_attempt(scored):
    gen, summary, _, _ = scored
    rows = list(csv.DictReader(open(gen / "table" / "shapes.csv")))
    kept = [r for r in rows if not r["rejection"]]
    per_shape = read_manifest(gen)["record"]["variants"][0]["rows"]["table"]["per_shape"]
    assert [r["name"] for r in kept] == [s["name"] for s in per_shape]
    assert [int(r["stab"]) for r in kept] == [int(s["stab"]) for s in per_shape]
    assert all(r["sources"] and int(r["parts"]) == s["parts"] for r, s in zip(kept, per_shape))
    reasons = {}
    for r in rows:
        if r["rejection"]:
            reasons[r["rejection"]] = reasons.get(r["rejection"], 0) + 1
    assert reasons == summary["rejected"]


def test_a_reused_out_is_refused_and_force_leaves_only_the_new_runs_files(tmp_path):
    first = spsm_json("generate", "--category", "table", "-n", "3", "--no-assemble", "--out", str(tmp_path))
    assert first["shapes"] == 3
    again = spsm_json("generate", "--category", "table", "-n", "2", "--out", str(tmp_path), ok=False)
    assert again.returncode == 2 and "--force" in again.stderr and len(again.stderr.strip().splitlines()) == 1
    assert len(list((tmp_path / "table").glob("*.json"))) == 3  # nothing was written
    spsm_json(
        "generate", "--category", "table", "-n", "2", "--no-assemble", "--seed", "1", "--force", "--out", str(tmp_path)
    )
    shapes = sorted(p.name for p in (tmp_path / "table").glob("*.json"))
    assert len(shapes) == 2 and all("-s1-" in name for name in shapes)  # none of the first run's three
    assert sorted(p.name for p in run_files(tmp_path, ".json")) == shapes


def test_force_never_removes_files_no_run_lists(tmp_path):
    (tmp_path / "notes.txt").write_text("mine")
    out = spsm_json("generate", "--category", "table", "-n", "2", "--force", "--out", str(tmp_path), ok=False)
    assert out.returncode == 2 and "no spsm run" in out.stderr
    assert (tmp_path / "notes.txt").read_text() == "mine"


def test_seeds_pool_into_one_row_with_intervals(tmp_path):
    out = spsm_json(
        "generate", "--category", "table", "-n", "2", "--score", "--seeds", "0", "1", "--out", str(tmp_path)
    )
    row = out["variants"][0]["rows"]["table"]
    record = read_manifest(tmp_path)["record"]["variants"][0]
    seed_rows = [record["by_seed"][s]["table"] for s in ("0", "1")]
    assert row["shapes"] == 4 and row["trials"]["stab"] == 4
    hits = sum(round(r["stab"] * r["shapes"] / 100) for r in seed_rows)
    assert row["stab"] == pytest.approx(100 * hits / 4)
    assert row["intervals"]["stab"] == pytest.approx(list(wilson(hits, 4)))
    assert (tmp_path / "seed-0" / "table" / "shapes.csv").exists() and (tmp_path / "seed-1" / "table").is_dir()
    assert "| table | Stab |" in out["table"]


def test_a_sweep_runs_each_value_into_one_table_and_compare_reads_it(tmp_path):
    out = spsm_json(
        "generate", "--category", "table", "-n", "2", "--score", "--sweep", "nll_margin=30,60", "--out", str(tmp_path)
    )
    labels = [v["label"] for v in out["variants"]]
    assert labels == ["nll_margin=30", "nll_margin=60"]
    record = read_manifest(tmp_path)["record"]["variants"]
    assert [v["rows"]["table"]["run"]["options"]["nll_margin"] for v in record] == [30.0, 60.0]
    header = out["table"].splitlines()[0]
    assert "nll_margin=60 − nll_margin=30" in header
    compared = spsm_json("compare", str(tmp_path), str(tmp_path / "run.json"), "--format", "csv")
    lines = list(csv.reader(compared["table"].splitlines()))
    assert lines[0][:2] == ["category", "figure"] and len(lines) == 1 + 6
    stab = compared["differences"]["table"]["stab"]
    assert all(d["value"] == 0 for d in stab.values())  # a run against itself


@pytest.mark.parametrize(
    "argv, words",
    [
        (["generate", "--seed", "1", "--seeds", "0", "1"], "--seed and --seeds"),
        (["generate", "--seeds", "0", "0"], "given twice"),
        (["generate", "--sweep", "nll_margin"], "FIELD=a,b,c"),
        (["generate", "--sweep", "banana=1,2"], "unknown generation option"),
        (["generate", "--sweep", "nll_margin=30,-1"], "nll_margin"),
        (["generate", "--sweep", "nll_margin=30,60", "--nll-margin", "10"], "give one of them"),
        (["generate", "--sweep", "method=ours,random"], "for spsm evaluate"),
        (["evaluate", "--sweep", "method=ours,bogus"], "unknown method"),
        (["compare"], "two or more runs"),
        (["compare", "missing.json"], "does not exist"),
        (["compare", "a.json", "b.json", "--format", "xls"], "--format"),
    ],
)
def test_bad_run_flags_are_refused_in_one_sentence(argv, words, tmp_path):
    out = (
        spsm_json(*argv, "--out", str(tmp_path / "o"), ok=False) if argv[0] != "compare" else spsm_json(*argv, ok=False)
    )
    assert out.returncode == 2, out.stderr
    assert words in out.stderr and len(out.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "o").exists()


def test_eval_modules_records_the_checkpoint_hash_seed_and_data():
    from spsm.generate.provenance import file_sha256

    out = spsm_json("eval-modules", "--category", "lamp", "--eval-steps", "10", "--seed", "5")
    record = out["record"]
    assert record["checkpoint"] == {"path": out["checkpoint"], "sha256": file_sha256(out["checkpoint"])}
    assert record["seed"] == 5 and record["eval_steps"] == 10 and record["argv"][:2] == ["spsm", "eval-modules"]
    assert record["data"]["files"]["graphs/lamp.npz"] and record["versions"]["numpy"]


def test_compare_reads_a_saved_evaluate_json_beside_its_run_folder(scored, tmp_path):
    _, _, ev, row = scored
    saved = tmp_path / "row.json"
    saved.write_text(json.dumps(row))
    out = spsm_json("compare", str(ev), str(saved))
    diffs = out["differences"]["table"]
    assert all(d["value"] == 0 for key, d0 in diffs.items() if key != "fool" for d in d0.values())
    assert diffs["stab"]["row"]["interval"][0] < 0 < diffs["stab"]["row"]["interval"][1]
    assert diffs["fd"]["row"]["interval"] is None and "per-shape" in diffs["fd"]["row"]["how"]
