"""`spsm demo`, the README's main job, on a small run: generated shapes are complete, assembled, written,
marked in the picture with their verdicts, and reported in a few lines with the whole record in run.json."""

import json
import subprocess
import sys
from collections import Counter

import matplotlib
import trimesh
from helpers import spsm_json

from spsm.evaluation.root import is_rooted
from spsm.evaluation.stability import is_stable

matplotlib.use("Agg")


def _demo(out, *args):
    return subprocess.run(
        [sys.executable, "-m", "spsm", "demo", *args, "--out", str(out), "--quiet"], capture_output=True, text=True
    )


def test_a_second_demo_replaces_the_first_and_another_runs_folder_is_refused(tmp_path):
    out = tmp_path / "demo"
    for _ in range(2):
        run = _demo(out, "--category", "lamp", "--per-category", "1")
        assert run.returncode == 0, run.stderr
    listed = json.loads((out / "run.json").read_text())["files"]
    assert sorted(str(p.relative_to(out)) for p in out.rglob("*") if p.is_file()) == sorted([*listed, "run.json"])
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("mine")
    refused = _demo(tmp_path / "mine", "--category", "lamp", "--per-category", "1")
    assert refused.returncode == 2 and "holds files of no spsm run" in refused.stderr
    assert (tmp_path / "mine" / "notes.txt").read_text() == "mine"


def test_demo_generates_assembles_writes_and_records(tmp_path):
    out = tmp_path / "demo"
    run = _demo(out, "--category", "lamp", "--per-category", "2")
    assert run.returncode == 0, run.stderr
    manifest = json.loads((out / "run.json").read_text())
    assert manifest["command"] == "demo" and manifest["argv"][:2] == ["spsm", "demo"] and "--per-category" in manifest["argv"]
    record = manifest["record"]
    lamp = record["categories"]["lamp"]
    assert record["shapes"] == 2 and (out / "gallery.png").stat().st_size > 10_000
    assert (out / "sources.png").stat().st_size > 10_000
    assert lamp["attempts"] >= lamp["accepted"] >= 2
    assert lamp["run"]["checkpoint"] and lamp["run"]["options"]["nll_margin"] == 60
    # files: every file the run wrote, relative to the folder, and nothing else lies there
    written = sorted(str(p.relative_to(out)) for p in out.rglob("*") if p.is_file())
    assert sorted([*manifest["files"], "run.json"]) == written and "run.json" not in manifest["files"]
    for shape in lamp["shapes"]:
        mesh_path, graph = out / shape["mesh"], json.loads((out / shape["graph"]).read_text())
        assert len(trimesh.load(mesh_path).geometry) == len(graph["parts"])
        # a finished slot graph: every slot in exactly one contact edge, between two different parts
        slot_part = [slot["part"] for slot in graph["slots"]]
        ends = Counter(v for edge in graph["contact_edges"] for v in edge)
        assert set(ends) == set(range(len(slot_part))) and set(ends.values()) == {1}
        assert all(slot_part[a] != slot_part[b] for a, b in graph["contact_edges"])
        # the verdicts are those of the written meshes themselves, and the mark says the same
        assert shape["name"] == mesh_path.stem
        meshes = trimesh.load(mesh_path).dump()
        assert shape["rooted"] == is_rooted(meshes) and shape["stable"] == is_stable(meshes)
        assert (shape["verdict"] == "stands") == shape["stable"]
        mark = shape["mark"]
        assert mark["verdict"] == shape["verdict"] and mark["parts"] == len(graph["parts"])
        assert mark["sources"] == len({tuple(p["source"])[0] for p in graph["parts"]})
        assert mark["symbol"] == ("✓" if shape["stable"] else "⚠" if shape["rooted"] else "✗")
    stand = sum(s["stable"] for s in lamp["shapes"])
    assert run.stdout.startswith(f"lamp  {stand} of 2 stand")


def test_demo_prints_a_dozen_lines_at_most_and_json_prints_the_record(tmp_path):
    run = _demo(tmp_path / "d", "--per-category", "1")
    assert run.returncode == 0, run.stderr
    lines = run.stdout.strip().splitlines()
    assert 6 <= len(lines) <= 12 and all(len(line) < 200 for line in lines)
    assert [line.split()[0] for line in lines[:4]] == ["chair", "table", "storage", "lamp"]
    assert lines[-2] == f"record:   {tmp_path / 'd' / 'run.json'}" and lines[-1].endswith(" s")
    assert "{" not in run.stdout  # no Python reprs
    printed = spsm_json("demo", "--category", "table", "--per-category", "1", "--out", str(tmp_path / "j"))
    assert printed == json.loads((tmp_path / "j" / "run.json").read_text())


def test_demo_refuses_a_zero_count():
    run = subprocess.run([sys.executable, "-m", "spsm", "demo", "--per-category", "0"], capture_output=True, text=True)
    assert run.returncode == 2 and "--per-category must be a positive" in run.stderr


def _record(out, *args):
    return spsm_json("demo", *args, "--out", str(out))["record"]


def _same_run(category: dict) -> dict:
    return {k: v for k, v in category.items() if k != "seconds"}


def test_demo_in_worker_processes_makes_what_one_process_makes(tmp_path):
    alone = _record(tmp_path / "t", "--category", "table", "--per-category", "1", "--workers", "2")
    assert alone["workers"] == 1  # one category needs no second process
    serial = _record(tmp_path / "w1", "--per-category", "1", "--workers", "1")
    parallel = _record(tmp_path / "w2", "--per-category", "1", "--workers", "2")
    assert parallel["workers"] == 2 and serial["workers"] == 1
    for c in serial["categories"]:
        assert _same_run(parallel["categories"][c]) == _same_run(serial["categories"][c])
    shapes = [s for c in serial["categories"].values() for s in c["shapes"]]
    assert len(shapes) == 4
    for s in shapes:
        a, b = tmp_path / "w1" / s["mesh"], tmp_path / "w2" / s["mesh"]
        assert a.read_bytes() == b.read_bytes()


def test_demo_refuses_no_workers():
    run = subprocess.run([sys.executable, "-m", "spsm", "demo", "--workers", "0"], capture_output=True, text=True)
    assert run.returncode == 2 and "--workers must be a positive" in run.stderr
