"""`spsm demo`, the README's main job, on a small run: files appear and hold the shapes."""

import json
import subprocess
import sys

import trimesh

import spsm


def test_demo_writes_meshes_and_pictures(tmp_path):
    out = tmp_path / "demo"
    run = subprocess.run([sys.executable, "-m", "spsm", "demo", "--category", "table", "--per-category", "2",
                          "--out", str(out), "--json", "--quiet"], capture_output=True, text=True, check=True)
    result = json.loads(run.stdout.strip().splitlines()[-1])
    assert result["shapes"] == 2 and (out / "gallery.png").stat().st_size > 10_000
    assert (out / "slot_graphs.png").exists()
    shapes = spsm.load_toy("table", "test")[:2]
    for path, shape in zip(result["meshes"], shapes):
        scene = trimesh.load(path)
        assert len(scene.geometry) == shape.num_parts
    # reassembled from slot graphs alone, the parts land where the toy truth has them
    assert result["worst_error_percent"] < 1.0


def test_demo_refuses_a_zero_count():
    run = subprocess.run([sys.executable, "-m", "spsm", "demo", "--per-category", "0"], capture_output=True, text=True)
    assert run.returncode == 2 and "--per-category must be a positive" in run.stderr
