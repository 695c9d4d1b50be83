"""Bad input gets one clear sentence naming what and where."""

import subprocess
import sys

import numpy as np
import pytest
import trimesh
from helpers import box, shape

import spsm
from spsm.data.toy_io import generate_category, read_category, write_category


def test_empty_mesh_is_refused_with_the_part_named():
    with pytest.raises(spsm.MeshError, match=r"shape 'x', part 1: the mesh is empty"):
        spsm.Shape.from_meshes([box((0, 0, 0), (1, 1, 1)), trimesh.Trimesh()], name="x")


def test_nan_vertices_are_refused():
    bad = box((0, 0, 0), (1, 1, 1))
    bad.vertices[0, 1] = np.nan
    with pytest.raises(spsm.MeshError, match=r"part 0: the mesh has NaN"):
        spsm.Shape.from_meshes([bad], name="x")


def test_one_part_shape_is_rejected():
    with pytest.raises(spsm.ShapeRejected, match="has 1 part;") as e:
        spsm.extract_slot_graph(shape(box((0, 0, 0), (1, 1, 1))))
    assert e.value.reason == "too-few-parts"


def test_more_than_30_parts_are_rejected():
    parts = [box((i, 0, 0), (i + 1.001, 1, 1)) for i in range(31)]
    with pytest.raises(spsm.ShapeRejected) as e:
        spsm.extract_slot_graph(shape(*parts))
    assert e.value.reason == "too-many-parts"


def test_parts_that_never_touch_are_named():
    a, b, c = box((0, 0, 0), (1, 1, 1)), box((0, 1, 0), (1, 2, 1)), box((3, 0, 0), (4, 1, 1))
    with pytest.raises(spsm.ShapeRejected, match=r"parts 2 touch no other part") as e:
        spsm.extract_slot_graph(shape(a, b, c))
    assert e.value.reason == "disconnected"


def test_floating_geometry_is_rejected_but_equal_pieces_pass():
    seat = box((0, 0.5, 0), (1, 0.6, 1))
    stray = trimesh.util.concatenate([box((0, 0, 0), (1, 0.5, 0.2)), box((0.45, 0.3, 0.8), (0.5, 0.35, 0.85))])
    with pytest.raises(spsm.ShapeRejected) as e:
        spsm.extract_slot_graph(shape(seat, stray))
    assert e.value.reason == "floating-geometry"
    runners = trimesh.util.concatenate([box((0, 0, 0), (0.1, 0.5, 1)), box((0.9, 0, 0), (1, 0.5, 1))])
    assert spsm.extract_slot_graph(shape(seat, runners)).contacts == [(0, 1)]


@pytest.mark.parametrize(
    "call, text",
    [
        (lambda: spsm.load_toy("sofa"), "unknown category 'sofa'"),
        (lambda: spsm.load_toy("chair", "dev"), "unknown split 'dev'"),
    ],
)
def test_unknown_names(call, text):
    with pytest.raises(spsm.UnknownNameError, match=text):
        call()


def test_missing_and_damaged_data_files(tmp_path):
    with pytest.raises(spsm.DataFormatError, match="does not exist"):
        spsm.load_toy("chair", root=tmp_path)
    good = tmp_path / "lamp.npz"
    write_category(generate_category("lamp", sizes={"train": 3, "val": 0, "test": 0}), good)
    (tmp_path / "chair.npz").write_bytes(good.read_bytes()[:200])
    with pytest.raises(spsm.DataFormatError, match="damaged"):
        spsm.load_toy("chair", root=tmp_path)


def test_interrupted_write_leaves_the_old_file(tmp_path, monkeypatch):
    path = tmp_path / "lamp.npz"
    write_category(generate_category("lamp", sizes={"train": 3, "val": 0, "test": 0}), path)
    before = path.read_bytes()

    def boom(*a, **k):
        raise KeyboardInterrupt

    monkeypatch.setattr(np, "savez_compressed", boom)
    with pytest.raises(KeyboardInterrupt):
        write_category(generate_category("lamp", sizes={"train": 5, "val": 0, "test": 0}), path)
    assert path.read_bytes() == before and list(tmp_path.iterdir()) == [path]
    assert len(read_category(path)["split"]) == 3


@pytest.mark.parametrize(
    "argv, text",
    [
        (["data", "--category", "sofa"], "unknown category 'sofa'"),
        (["data", "--split", "dev", "--category", "lamp"], "unknown split 'dev'"),
        (["data", "--limit", "0", "--category", "lamp"], "--limit must be a positive"),
    ],
)
def test_cli_prints_one_sentence_and_exits_non_zero(argv, text):
    out = subprocess.run([sys.executable, "-m", "spsm", *argv], capture_output=True, text=True)
    assert out.returncode == 2
    assert text in out.stderr and "Traceback" not in out.stderr
    assert len(out.stderr.strip().splitlines()) == 1
