"""`spsm demo`, the README's main job, on a small run: generated shapes are complete, assembled, written."""

import json
import subprocess
import sys
from collections import Counter
from pathlib import Path

import trimesh
from helpers import spsm_json

from spsm.evaluation.root import is_rooted
from spsm.evaluation.stability import is_stable


def test_demo_generates_assembles_and_writes(tmp_path):
    out = tmp_path / "demo"
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "spsm",
            "demo",
            "--category",
            "lamp",
            "--per-category",
            "2",
            "--out",
            str(out),
            "--json",
            "--quiet",
        ],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stderr
    result = json.loads(run.stdout.strip().splitlines()[-1])
    assert result["shapes"] == 2 and (out / "gallery.png").stat().st_size > 10_000
    assert result["categories"]["lamp"]["attempts"] >= result["categories"]["lamp"]["accepted"] >= 2
    for mesh_path in result["meshes"]:
        graph = json.loads(Path(mesh_path).with_suffix(".json").read_text())
        assert len(trimesh.load(mesh_path).geometry) == len(graph["parts"])
        # a finished slot graph: every slot in exactly one contact edge, between two different parts
        slot_part = [slot["part"] for slot in graph["slots"]]
        ends = Counter(v for edge in graph["contact_edges"] for v in edge)
        assert set(ends) == set(range(len(slot_part))) and set(ends.values()) == {1}
        assert all(slot_part[a] != slot_part[b] for a, b in graph["contact_edges"])
    # every shape carries Table 1's verdicts, and they are those of the written meshes themselves
    details = result["shapes_detail"]
    assert [d["category"] for d in details] == ["lamp", "lamp"]
    for d, mesh_path in zip(details, result["meshes"]):
        assert d["name"] == Path(mesh_path).stem
        meshes = trimesh.load(mesh_path).dump()
        assert d["rooted"] == is_rooted(meshes)
        assert d["stable"] == is_stable(meshes)
        assert (d["verdict"] == "stands") == d["stable"]
    stand = sum(d["stable"] for d in details)
    assert f"lamp: {stand} of 2 stand" in run.stdout


def test_demo_refuses_a_zero_count():
    run = subprocess.run([sys.executable, "-m", "spsm", "demo", "--per-category", "0"], capture_output=True, text=True)
    assert run.returncode == 2 and "--per-category must be a positive" in run.stderr


def _demo_json(out, *args):
    return spsm_json("demo", *args, "--out", str(out))


def test_demo_in_worker_processes_makes_what_one_process_makes(tmp_path):
    alone = _demo_json(tmp_path / "t", "--category", "table", "--per-category", "1", "--workers", "2")
    assert alone["workers"] == 1  # one category needs no second process
    serial = _demo_json(tmp_path / "w1", "--per-category", "1", "--workers", "1")
    parallel = _demo_json(tmp_path / "w2", "--per-category", "1", "--workers", "2")
    assert parallel["workers"] == 2 and serial["workers"] == 1
    assert parallel["shapes_detail"] == serial["shapes_detail"] and parallel["categories"] == serial["categories"]
    assert len(serial["meshes"]) == 4
    for a, b in zip(serial["meshes"], parallel["meshes"]):
        assert Path(a).name == Path(b).name and Path(a).read_bytes() == Path(b).read_bytes()


def test_demo_refuses_no_workers():
    run = subprocess.run([sys.executable, "-m", "spsm", "demo", "--workers", "0"], capture_output=True, text=True)
    assert run.returncode == 2 and "--workers must be a positive" in run.stderr
