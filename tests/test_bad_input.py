"""Bad input, one clear sentence each: the whole list, as one table.

Every row makes one kind of bad input and names the error of ours it must raise and words of its
sentence.  The error must be a ``ValueError`` (an ``SpsmError``), one line, one sentence; the
command line prints it without a traceback and exits 2.
"""

import dataclasses
import functools
import json
import subprocess
import sys

import numpy as np
import pytest
import torch
import trimesh
from helpers import box, shape
from partnet_fixture import box_obj, write_chair

import spsm
from spsm.cli import main
from spsm.data.partnet import load_partnet_shape, read_split_lists
from spsm.data.toy_io import generate_category, write_category
from spsm.errors import DataFormatError, GraphError, MeshError, PartNetError, ShapeRejected, SpsmError, UnknownNameError
from spsm.nn.build import build_module
from spsm.nn.checkpoint import CheckpointError, load_checkpoint, restore, save_checkpoint
from spsm.nn.config import ModelConfig
from spsm.slots.partnet import convert_partnet


# ------------------------------------------------------------------------------ the rows
def empty_mesh(tmp):
    spsm.Shape.from_meshes([box((0, 0, 0), (1, 1, 1)), trimesh.Trimesh()], name="x")


def nan_vertices(tmp):
    bad = box((0, 0, 0), (1, 1, 1))
    bad.vertices[0, 1] = np.nan
    spsm.Shape.from_meshes([bad], name="x")


def one_part(tmp):
    spsm.extract_slot_graph(shape(box((0, 0, 0), (1, 1, 1)), name="solo"))


def thirty_one_parts(tmp):
    spsm.extract_slot_graph(shape(*[box((i, 0, 0), (i + 1.001, 1, 1)) for i in range(31)], name="row"))


def parts_never_touch(tmp):
    spsm.extract_slot_graph(shape(box((0, 0, 0), (1, 1, 1)), box((0, 1, 0), (1, 2, 1)), box((3, 0, 0), (4, 1, 1))))


def chair_with(edit):
    """A PartNet chair folder changed by ``edit(folder)``, then loaded."""

    def make(tmp):
        folder = write_chair(tmp, "2001")
        edit(folder)
        load_partnet_shape(folder, "Chair")

    return make


def _json(folder):
    return folder / "result_after_merging.json"


def _truncate(folder):
    _json(folder).write_text(_json(folder).read_text()[:123])


def _no_text(folder):
    tree = json.loads(_json(folder).read_text())
    del tree[0]["children"][1]["children"][0]["text"]
    _json(folder).write_text(json.dumps(tree))


def _empty_obj(folder):
    (folder / "objs" / "new-4.obj").write_text("")


def _nan_obj(folder):
    (folder / "objs" / "new-4.obj").write_text("v nan 0 0\n" + box_obj((0, 0, 0), (1, 1, 1)))


def _damaged_data(tmp) -> str:
    """A data folder whose chair.npz is the first 200 bytes of a good file."""
    good = tmp / "lamp.npz"
    write_category(generate_category("lamp", sizes={"train": 2, "val": 0, "test": 0}), good)
    (tmp / "chair.npz").write_bytes(good.read_bytes()[:200])
    return str(tmp)


def toy_file_truncated(tmp):
    spsm.load_toy("chair", root=_damaged_data(tmp))


def _module(node_dim):
    return build_module("where", ModelConfig(rounds=2, node_dim=node_dim, graph_dim=8))


def checkpoint_of_another_config(tmp):
    path = save_checkpoint(tmp / "where.pt", {"where": _module(8).state_dict()}, {"node_dim": 8})
    restore(_module(16), load_checkpoint(path)["states"]["where"], path, "where")


def corrupt_checkpoint(tmp):
    path = save_checkpoint(tmp / "where.pt", {"where": _module(8).state_dict()}, {"node_dim": 8})
    path.write_bytes(path.read_bytes()[:300])
    load_checkpoint(path)


class Armed:
    """Unpickling this runs code: it creates the marker file."""

    def __init__(self, marker):
        self.marker = str(marker)

    def __reduce__(self):
        return exec, (f"open({self.marker!r}, 'w').close()",)


def crafted_pickle(tmp):
    torch.save({"format": 1, "states": {}, "config": Armed(tmp / "marker")}, tmp / "evil.pt")
    load_checkpoint(tmp / "evil.pt")


def unattached_slot(tmp):
    graph = spsm.extract_slot_graph(
        shape(box((0, 0, 0), (1, 1, 1)), box((0, 1, 0), (1, 2, 1)), box((0, 2, 0), (1, 3, 1)), name="tower")
    )
    spsm.assemble(dataclasses.replace(graph, contact_edges=graph.contact_edges[:1]))


def unwritable_conversion(tmp):
    write_chair(tmp / "data", "2001")
    (tmp / "a-file").write_text("")
    convert_partnet(tmp / "data", "Chair", tmp / "a-file" / "out", progress=False)


@functools.lru_cache(maxsize=1)
def _lamp_model():
    import spsm

    return spsm.load_pretrained("lamp")


ROWS = [
    pytest.param(empty_mesh, MeshError, r"shape 'x', part 1: the mesh is empty", id="empty mesh"),
    pytest.param(nan_vertices, MeshError, r"shape 'x', part 0: the mesh has NaN", id="NaN vertices"),
    pytest.param(chair_with(_empty_obj), PartNetError, r"mesh file .*2001/objs/new-4.obj is empty", id="empty .obj"),
    pytest.param(chair_with(_nan_obj), PartNetError, r"mesh file .*new-4.obj has NaN", id="NaN in an .obj"),
    pytest.param(one_part, ShapeRejected, r"shape 'solo' has 1 part;", id="one part"),
    pytest.param(thirty_one_parts, ShapeRejected, r"shape 'row' has 31 parts;", id="more than 30 parts"),
    pytest.param(
        parts_never_touch, ShapeRejected, r"disconnected: parts 2 touch no other part", id="parts never touch"
    ),
    pytest.param(
        chair_with(_no_text),
        PartNetError,
        r"2001/result_after_merging.json: child 0 of node 'chair_seat' "
        r"\(id 3\) is not a node",
        id="malformed JSON",
    ),
    pytest.param(
        chair_with(_truncate), PartNetError, r"2001/result_after_merging.json is not valid JSON", id="truncated JSON"
    ),
    pytest.param(
        chair_with(lambda f: _json(f).unlink()),
        PartNetError,
        r"2001 has no result_after_merging.json",
        id="missing hierarchy",
    ),
    pytest.param(
        chair_with(lambda f: (f / "objs" / "new-3.obj").unlink()),
        PartNetError,
        r"mesh file .*2001/objs/new-3.obj is missing",
        id="missing .obj",
    ),
    pytest.param(
        lambda tmp: spsm.load_toy("sofa"), UnknownNameError, r"unknown category 'sofa'", id="unknown category"
    ),
    pytest.param(
        lambda tmp: load_partnet_shape(tmp, "Sofa"),
        UnknownNameError,
        r"unknown PartNet category 'Sofa'",
        id="unknown PartNet category",
    ),
    pytest.param(
        lambda tmp: spsm.load_toy("chair", "dev"), UnknownNameError, r"unknown split 'dev'", id="unknown split"
    ),
    pytest.param(
        lambda tmp: read_split_lists(tmp, "Chair"),
        PartNetError,
        r"split list .*Chair.train.json is missing",
        id="missing split list",
    ),
    pytest.param(toy_file_truncated, DataFormatError, r"chair.npz is damaged", id="truncated data file"),
    pytest.param(
        checkpoint_of_another_config,
        CheckpointError,
        r"where.pt: the where weights do not fit",
        id="checkpoint of another config",
    ),
    pytest.param(corrupt_checkpoint, CheckpointError, r"where.pt is corrupt", id="corrupt checkpoint"),
    pytest.param(
        lambda tmp: load_checkpoint(tmp / "none.pt"),
        CheckpointError,
        r"none.pt does not exist",
        id="missing checkpoint",
    ),
    pytest.param(crafted_pickle, CheckpointError, r"evil.pt holds code .*refusing to load it", id="crafted pickle"),
    pytest.param(
        unattached_slot, GraphError, r"slot graph 'tower': slot 2 on part 1 is not attached", id="unattached slot"
    ),
    pytest.param(
        lambda tmp: _lamp_model().generate(n=0),
        SpsmError,
        r"generate needs a positive number of shapes, got n=0",
        id="generate: zero count",
    ),
    pytest.param(lambda tmp: _lamp_model().generate(n=-3), SpsmError, r"got n=-3", id="generate: negative count"),
    pytest.param(unwritable_conversion, SpsmError, r"cannot write to .*a-file/out", id="unwritable output"),
]


@pytest.mark.parametrize("make, error, text", ROWS)
def test_bad_input_gets_one_sentence_of_ours(make, error, text, tmp_path):
    with pytest.raises(error, match=text) as e:
        make(tmp_path)
    assert isinstance(e.value, SpsmError) and isinstance(e.value, ValueError)
    message = str(e.value)
    assert "\n" not in message and message.endswith("."), message


def test_a_crafted_pickle_is_refused_without_running(tmp_path):
    marker = tmp_path / "marker"
    with pytest.raises(CheckpointError):
        crafted_pickle(tmp_path)
    assert not marker.exists()
    torch.load(tmp_path / "evil.pt", weights_only=False)  # the pickle really is armed
    assert marker.exists()


# --------------------------------------------------------------------------- command line
def _chairs(tmp, edit=None) -> str:
    folder = write_chair(tmp / "data", "2001")
    if edit:
        edit(folder)
    return str(tmp / "data")


def _convert(tmp, *options, root=None, out=None):
    return ["partnet", "--root", root or _chairs(tmp), "--out", out or str(tmp / "out"), *options]


CLI_ROWS = [
    pytest.param(
        lambda t: ["generate", "--category", "lamp", "-n", "0"], "-n must be a positive number", id="generate -n 0"
    ),
    pytest.param(lambda t: ["evaluate", "--category", "lamp", "-n", "1"], "-n must be at least 2", id="evaluate -n 1"),
    pytest.param(
        lambda t: ["evaluate", "--method", "nearest"], "unknown method 'nearest'", id="evaluate unknown method"
    ),
    pytest.param(
        lambda t: ["generate", "--category", "lamp", "-n", "1", "--how-decoys", "-1"],
        "how_decoys must be a whole number >= 0, got -1",
        id="generate negative decoys",
    ),
    pytest.param(
        lambda t: ["eval-modules", "--category", "lamp", "--how-decoys", "-2"],
        "--how-decoys must be a whole number >= 0, got -2",
        id="eval-modules negative decoys",
    ),
    pytest.param(lambda t: _convert(t, "--category", "Sofa"), "unknown PartNet category 'Sofa'", id="unknown category"),
    pytest.param(
        lambda t: _convert(t, "--category", "Chair", root=str(t / "nowhere")),
        "nowhere does not exist",
        id="missing root",
    ),
    pytest.param(
        lambda t: _convert(t, "--category", "Chair", root=_chairs(t, _truncate)),
        "passed the filters (rejected: {'malformed-json': 1}",
        id="nothing left",
    ),
    pytest.param(
        lambda t: _convert(t, "--category", "Chair", out=_chairs(t) + "/2001/objs/new-0.obj"),
        "cannot write to",
        id="unwritable output",
    ),
    pytest.param(
        lambda t: _convert(t, "--category", "Chair", "--limit", "0"), "--limit must be a positive", id="zero limit"
    ),
    pytest.param(
        lambda t: ["data", "--data", _damaged_data(t), "--category", "chair"],
        "chair.npz is damaged",
        id="damaged data file",
    ),
]


@pytest.mark.parametrize("argv, text", CLI_ROWS)
def test_cli_prints_the_sentence_without_a_traceback(argv, text, tmp_path, capsys):
    code = main(argv(tmp_path) + ["--quiet"])
    err = capsys.readouterr().err
    assert code == 2 and text in err and "Traceback" not in err
    assert len(err.strip().splitlines()) == 1 and err.startswith("spsm ")


def test_the_process_exits_non_zero_with_one_line(tmp_path):
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "spsm",
            "partnet",
            "--root",
            _chairs(tmp_path, _truncate),
            "--category",
            "Chair",
            "--out",
            str(tmp_path / "o"),
            "--quiet",
        ],
        capture_output=True,
        text=True,
    )
    assert run.returncode == 2 and "Traceback" not in run.stderr and run.stdout == ""
    assert run.stderr.startswith("spsm partnet: error: no Chair shape") and len(run.stderr.splitlines()) == 1
