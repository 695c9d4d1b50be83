"""PartNet: the loader, supp. A's filters, split lists and the conversion.

Every test reads the small PartNet-layout fixture of ``partnet_fixture`` that it writes itself.
"""

import json
import subprocess
import sys

import numpy as np
import pytest
from partnet_fixture import (
    BACK,
    CHAIR_CONTACTS,
    chair_boxes,
    chair_tree,
    write_chair,
    write_partnet,
    write_shape,
    write_split_lists,
)

import spsm
from spsm.cli import main
from spsm.data.partnet import finest_parts, load_partnet_shape, read_split_lists
from spsm.data.toy_io import MESH, _record_arrays, generate_category, read_category, shapes_from_arrays
from spsm.errors import PartNetError
from spsm.metrics.extraction import score_extraction
from spsm.slots.partnet import convert_partnet

REJECTED = {
    "inconsistent",
    "floating-geometry",
    "too-few-parts",
    "malformed-json",
    "missing-obj",
    "disconnected",
    "too-many-parts",
    "bad-mesh",
}


@pytest.fixture(scope="module")
def partnet(tmp_path_factory):
    """(data root, split-list folder, expected fate of each folder)."""
    base = tmp_path_factory.mktemp("partnet")
    fates = write_partnet(base / "data")
    return base / "data", write_split_lists(base / "splits", fates), fates


@pytest.fixture(scope="module")
def converted(partnet, tmp_path_factory):
    """``spsm partnet`` run once as a user would: (its JSON, the output folder)."""
    root, splits, _ = partnet
    out = tmp_path_factory.mktemp("converted")
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "spsm",
            "partnet",
            "--root",
            str(root),
            "--category",
            "Chair",
            "--out",
            str(out),
            "--splits",
            str(splits),
            "--json",
        ],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 0, run.stderr
    assert "PartNet Chair" in run.stderr  # the tqdm progress bar
    return json.loads(run.stdout.strip().splitlines()[-1]), out


def test_finest_level_parts_labels_and_hierarchy(partnet):
    root, _, _ = partnet
    shape = load_partnet_shape(root / "1001", "Chair")
    assert shape.name == "chair-1001" and shape.category == "chair" and shape.truth is None
    assert [p.label for p in shape.parts] == ["back_surface", "seat_surface"] + ["leg"] * 4
    assert [p.parent for p in shape.parts] == ["chair/chair_back", "chair/chair_seat"] + [
        "chair/chair_base/regular_leg_base"
    ] * 4
    assert ("chair/chair_base/regular_leg_base", "chair/chair_base") in shape.hierarchy
    assert ("chair", "") in shape.hierarchy
    # a leaf's mesh is the union of its objs: the back is two boxes, 1.3 - 0.596 high
    assert len(shape.parts[0].mesh.faces) == 24
    assert np.isclose(shape.parts[0].extent[1], BACK[1][1][1] - BACK[0][0][1])
    # moved to stand on y = 0, centred in x and z, not scaled
    assert np.allclose(shape.bounds, [[-0.5, 0, -0.5], [0.5, 1.3, 0.5]])


def test_inconsistent_node_rejects_a_chair_but_is_kept_whole_in_storage(tmp_path):
    write_chair(tmp_path, "chair", back_objs=["new-5", "new-6"], back_leaf=["new-5"])
    with pytest.raises(
        spsm.ShapeRejected,
        match=r"node 'chair_back' \(id 1\) is not the union of its children "
        r"\(objs only in the node: new-6",
    ) as e:
        load_partnet_shape(tmp_path / "chair", "Chair")
    assert e.value.reason == "inconsistent"
    # the same hierarchy in storage furniture: the node becomes one part, its child is dropped
    tree = chair_tree(root="storage_furniture", back="cabinet_frame", back_objs=["new-5", "new-6"], back_leaf=["new-5"])
    write_shape(tmp_path, "storage", tree, chair_boxes())
    details = {}
    shape = load_partnet_shape(tmp_path / "storage", "StorageFurniture", details=details)
    assert details["inconsistent_kept"] == 1
    assert [p.label for p in shape.parts] == ["cabinet_frame", "seat_surface"] + ["leg"] * 4
    assert shape.parts[0].parent == "storage_furniture" and len(shape.parts[0].mesh.faces) == 24
    assert spsm.extract_slot_graph(shape).contacts == CHAIR_CONTACTS


def test_a_consistent_hierarchy_keeps_every_leaf():
    root = {
        "text": "lamp",
        "id": 0,
        "objs": ["a", "b", "c"],
        "children": [
            {"text": "lamp_base", "id": 1, "objs": ["a"]},
            {
                "text": "lamp_body",
                "id": 2,
                "children": [{"text": "pole", "id": 3, "objs": ["b"]}, {"text": "pole", "id": 4, "objs": ["c"]}],
            },
        ],
    }
    leaves, parents, kept = finest_parts(root, "lamp")
    assert [(l.label, l.parent, l.objs) for l in leaves] == [
        ("lamp_base", "lamp", ("a",)),
        ("pole", "lamp/lamp_body", ("b",)),
        ("pole", "lamp/lamp_body", ("c",)),
    ]
    assert parents == {"lamp/lamp_body": "lamp"} and kept == 0


@pytest.mark.parametrize("anno_id", ["1003", "1004", "1005", "1006", "1007", "1008", "1009", "1011"])
def test_each_broken_folder_fails_for_its_own_reason(partnet, anno_id):
    root, _, fates = partnet
    with pytest.raises((spsm.ShapeRejected, PartNetError)) as e:
        spsm.extract_slot_graph(load_partnet_shape(root / anno_id, "Chair"))
    assert e.value.reason == fates[anno_id]
    assert isinstance(e.value, ValueError) and anno_id in str(e.value)  # names the folder


def test_conversion_counts_every_rejection_by_reason(converted):
    summary, out = converted
    assert summary["shapes"] == 2 and summary["splits"] == {"train": 1, "val": 1, "test": 0}
    assert summary["rejected"] == {reason: 1 for reason in REJECTED}
    assert summary["skipped"] == {} and summary["out"] == str(out / "chair.npz")


def test_without_split_lists_every_chair_goes_to_train_and_other_categories_are_skipped(partnet, tmp_path):
    root, _, _ = partnet
    summary = convert_partnet(root, "chair", tmp_path, progress=False)
    assert summary["splits"] == {"train": 2, "val": 0, "test": 0}
    assert summary["skipped"] == {"other-category": 1} and sum(summary["rejected"].values()) == 8
    assert [s.name for s in spsm.load_toy("chair", "train", root=tmp_path)] == ["chair-1001", "chair-1002"]


def test_converted_file_loads_unchanged_and_extracts_to_the_right_contacts(partnet, converted):
    root, _, _ = partnet
    _, out = converted
    train, val = spsm.load_toy("chair", "train", root=out), spsm.load_toy("chair", "val", root=out)
    assert [s.name for s in train] == ["chair-1001"] and [s.name for s in val] == ["chair-1002"]
    assert spsm.load_toy("chair", "test", root=out) == []
    loaded, fresh = train[0], load_partnet_shape(root / "1001", "Chair")
    assert loaded.truth is None and loaded.hierarchy == fresh.hierarchy
    assert [p.label for p in loaded.parts] == [p.label for p in fresh.parts]
    for a, b in zip(loaded.parts, fresh.parts):  # the very same meshes (stored as float32)
        assert np.array_equal(a.mesh.vertices, b.mesh.vertices) and np.array_equal(a.mesh.faces, b.mesh.faces)
    graph = spsm.extract_slot_graph(loaded)
    assert graph.contacts == CHAIR_CONTACTS
    assert graph.symmetry_groups == [("translation", (2, 3, 4, 5))]
    assert read_category(out / "chair.npz")["meta"]["format"] == 2


def test_spsm_data_reports_real_shapes_without_precision(converted):
    _, out = converted
    summary = score_extraction(spsm.load_toy("chair", "val", root=out), progress=False).summary()
    assert summary["shapes"] == 1 and summary["parts_mean"] == 6.0 and summary["rejected"] == {}
    assert summary["adjacency_precision"] is None and summary["symmetry_recall"] is None
    assert main(["data", "--data", str(out), "--category", "chair", "--split", "val", "--json", "--quiet"]) == 0


def test_split_lists_are_read_and_checked(tmp_path):
    write_split_lists(tmp_path, {"1": "train", "2": "val", "3": "train"})
    assert read_split_lists(tmp_path, "Chair") == {"1": "train", "3": "train", "2": "val"}
    (tmp_path / "Chair.test.json").write_text(json.dumps([{"anno_id": "1", "model_id": "m"}]))
    with pytest.raises(PartNetError, match=r"Chair.test.json: shape 1 is also in the train list"):
        read_split_lists(tmp_path, "Chair")
    (tmp_path / "Chair.val.json").unlink()
    with pytest.raises(PartNetError, match=r"split list .*Chair.val.json is missing"):
        read_split_lists(tmp_path, "Chair")


def test_mesh_parts_round_trip_and_toy_records_keep_format_1():
    """The mesh block holds any triangles exactly (float32 vertices, int32 faces, local indices)."""
    rng = np.random.default_rng(0)
    meshes = [
        (rng.random((5, 3)).astype(np.float32), np.array([[0, 1, 2], [2, 3, 4]])),
        (rng.random((3, 3)).astype(np.float32), np.array([[0, 1, 2]])),
    ]
    record = {
        "family": "partnet",
        "kinds": np.full(2, MESH, np.int8),
        "params": np.zeros((2, 8)),
        "labels": ["a", "b"],
        "parents": ["x/y", "x"],
        "contacts": [],
        "groups": [],
        "truth": False,
        "meshes": meshes,
    }
    arrays = _record_arrays("lamp", [record, record], seed=None, hierarchy={"x/y": "x"}, names=["p", "q"])
    assert arrays["mesh_vertex_start"].tolist() == [0, 5, 8, 13, 16]
    arrays["meta"] = json.loads(str(arrays["meta"]))
    shapes = shapes_from_arrays(arrays)
    assert [s.name for s in shapes] == ["p", "q"] and shapes[1].truth is None
    assert shapes[1].hierarchy == [("x", ""), ("x/y", "x")]
    assert np.array_equal(shapes[1].parts[0].mesh.vertices, meshes[0][0])
    assert np.array_equal(shapes[1].parts[1].mesh.faces, meshes[1][1])
    toy = generate_category("lamp", sizes={"train": 2, "val": 0, "test": 0})
    assert json.loads(str(toy["meta"]))["format"] == 1 and "mesh_vertices" not in toy
