"""The shipped toy dataset: generation of whole categories, the on-disk format, and ``load_toy``.

One file per category, ``toy_data/<category>.npz`` (see ``toy_data/README.md``): every shape
is a run of primitive rows (8 numbers each, ``spsm.data.primitives``) plus index arrays for
labels, hierarchy nodes, contacts and symmetry groups.  Meshes are rebuilt on load.
Real shapes (``spsm.data.partnet``) use the same file with an optional mesh block: their parts
have ``part_kind == MESH`` and keep their triangles in ``mesh_*`` arrays (format 2, see the README).
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import numpy as np
import trimesh
from tqdm.auto import tqdm

from .._version import __version__
from ..errors import DataFormatError, UnknownNameError
from .locate import data_dir, find
from .npz import offsets, read_npz, write_npz
from .primitives import primitive_mesh
from .shape import SYMMETRY_KINDS, GroundTruth, Part, Shape
from .toy import CATEGORIES, DEFAULT_SEED, HIERARCHY, SPLIT_SIZES, SPLITS, generate_shape_record

FORMAT_VERSION = 1  # primitives only: the toy files
MESH_FORMAT_VERSION = 2  # format 1 plus the mesh block; written only when some part is a mesh
MESH = 2  # part_kind of a part stored as its own triangle mesh (real data)


CATEGORY_NAME = re.compile(r"[a-z][a-z0-9_-]*")


def check_category(category: str) -> str:
    """A category is a name of the data: the toy four, or any lower-case name (``bench``) whose files a data
    folder holds (``<name>.npz``, ``graphs/<name>.npz``); a missing file is reported where it is read."""
    if category in CATEGORIES:
        return category
    if not isinstance(category, str) or not CATEGORY_NAME.fullmatch(category):
        raise UnknownNameError(
            f"unknown category {category!r}: a category is {', '.join(CATEGORIES)}, or a lower-case name "
            "(letters, digits, - and _) of your own data's files."
        )
    return category


def data_categories(data) -> list[str]:
    """The categories a data folder holds: its ``<category>.npz`` files, in the toy order, then by name."""
    names = [p.stem for p in Path(data).glob("*.npz") if CATEGORY_NAME.fullmatch(p.stem)]
    return sorted(names, key=lambda c: (CATEGORIES.index(c) if c in CATEGORIES else len(CATEGORIES), c))


def check_split(split: str) -> str:
    if split not in SPLITS:
        raise UnknownNameError(f"unknown split {split!r}; choose one of {', '.join(SPLITS)}.")
    return split


def _offsets32(counts) -> np.ndarray:
    return offsets(counts).astype(np.int32)  # the toy format stores int32 offsets


def generate_category(
    category: str, seed: int = DEFAULT_SEED, sizes: dict | None = None, progress: bool = False
) -> dict[str, np.ndarray]:
    """All shapes of one category as the arrays of the file format (deterministic from ``seed``)."""
    check_category(category)
    sizes = dict(SPLIT_SIZES if sizes is None else sizes)
    splits = np.concatenate([np.full(sizes[s], i, np.int8) for i, s in enumerate(SPLITS)])
    records = [
        generate_shape_record(category, i, seed)
        for i in tqdm(range(len(splits)), desc=f"toy {category}", disable=not progress)
    ]
    return _record_arrays(category, records, seed, splits)


def _record_arrays(
    category: str, records: list[dict], seed, splits=None, hierarchy: dict | None = None, names: list[str] | None = None
) -> dict[str, np.ndarray]:
    """The arrays of the file format for shape records (a record may carry ``meshes``, see below).

    ``hierarchy`` maps node -> parent node (the toy hierarchy by default); ``names`` and records
    without ground truth (``"truth": False``) are stored for real data only, so toy files keep
    their exact bytes.
    """
    if splits is None:
        splits = np.zeros(len(records), np.int8)
    hierarchy = HIERARCHY[category] if hierarchy is None else hierarchy
    labels = sorted({l for r in records for l in r["labels"]})
    nodes = sorted(set(hierarchy) | {p for r in records for p in r["parents"]})
    families = sorted({r["family"] for r in records})
    groups = [g for r in records for g in r["groups"]]
    has_mesh = any(MESH in r["kinds"] for r in records)
    meta = {
        "format": MESH_FORMAT_VERSION if has_mesh else FORMAT_VERSION,
        "spsm": __version__,
        "category": category,
        "seed": seed,
        "splits": list(SPLITS),
        "labels": labels,
        "nodes": nodes,
        "families": families,
        "symmetry_kinds": list(SYMMETRY_KINDS),
        "hierarchy": hierarchy,
    }
    if names is not None:
        meta["names"] = list(names)
    if not all(r.get("truth", True) for r in records):
        meta["ground_truth"] = False
    arrays = {
        "meta": np.array(json.dumps(meta, sort_keys=True)),
        "split": splits,
        "family": np.array([families.index(r["family"]) for r in records], np.int16),
        "part_start": _offsets32([len(r["kinds"]) for r in records]),
        "part_kind": np.concatenate([r["kinds"] for r in records]).astype(np.int8),
        "part_params": np.concatenate([r["params"] for r in records]).astype(np.float64),
        "part_label": np.array([labels.index(l) for r in records for l in r["labels"]], np.int16),
        "part_parent": np.array([nodes.index(p) for r in records for p in r["parents"]], np.int16),
        "contact_start": _offsets32([len(r["contacts"]) for r in records]),
        "contacts": np.array([c for r in records for c in r["contacts"]], np.int16).reshape(-1, 2),
        "group_start": _offsets32([len(r["groups"]) for r in records]),
        "group_kind": np.array([SYMMETRY_KINDS.index(k) for k, _ in groups], np.int8),
        "group_member_start": _offsets32([len(m) for _, m in groups]),
        "group_members": np.array([i for _, m in groups for i in m], np.int16),
    }
    if has_mesh:
        arrays.update(_mesh_block(records))
    return arrays


def _mesh_block(records: list[dict]) -> dict[str, np.ndarray]:
    """The mesh block: part p's vertices are rows ``mesh_vertex_start[p]:mesh_vertex_start[p+1]``
    of ``mesh_vertices``, its faces rows of ``mesh_faces`` indexing those rows from 0.  Primitive
    parts own empty runs.  ``record["meshes"]`` holds one (vertices, faces) pair or None per part."""
    meshes = [m for r in records for m in r.get("meshes", [None] * len(r["kinds"]))]
    verts = [np.zeros((0, 3)) if m is None else np.asarray(m[0]) for m in meshes]
    faces = [np.zeros((0, 3), int) if m is None else np.asarray(m[1]) for m in meshes]
    return {
        "mesh_vertex_start": np.concatenate([[0], np.cumsum([len(v) for v in verts])]).astype(np.int64),
        "mesh_vertices": np.concatenate(verts).astype(np.float32).reshape(-1, 3),
        "mesh_face_start": np.concatenate([[0], np.cumsum([len(f) for f in faces])]).astype(np.int64),
        "mesh_faces": np.concatenate(faces).astype(np.int32).reshape(-1, 3),
    }


def hierarchy_tree(used: list[str], hierarchy: dict) -> list[tuple[str, str]]:
    """(node, parent) pairs of the nodes ``used`` and all their ancestors, roots (parent "") first."""
    found = {}
    for node in used:
        while node in hierarchy and node not in found:
            found[node] = hierarchy[node]
            node = hierarchy[node]
    roots = {n for n in used if n not in hierarchy} | {p for p in found.values() if p not in hierarchy}
    return [(r, "") for r in sorted(roots)] + sorted(found.items())


def write_category(arrays: dict[str, np.ndarray], path) -> Path:
    """Write one category file atomically."""
    return write_npz(arrays, path)


def regenerate_category(
    category: str, folder, seed: int = DEFAULT_SEED, write: bool = False, progress: bool = False
) -> dict:
    """Generate a category from ``seed``; write it to ``folder`` or check it against the file there."""
    arrays = generate_category(category, seed=seed, progress=progress)
    path = Path(folder) / f"{category}.npz"
    if write:
        write_category(arrays, path)
        return {"written": str(path), "shapes": int(len(arrays["split"]))}
    shipped = read_category(path)
    same = all(np.array_equal(arrays[k], shipped[k]) for k in arrays if k != "meta")
    same = same and json.loads(str(arrays["meta"])) == shipped["meta"]
    return {"matches_shipped": bool(same), "shapes": int(len(arrays["split"]))}


def read_category(path) -> dict[str, np.ndarray]:
    """The arrays of one category file, with a clear error when it is missing or damaged."""
    arrays = read_npz(path, "data file", "write it with `spsm toy-data --write` or `spsm partnet`")
    meta = arrays["meta"]
    if meta.get("format") not in (FORMAT_VERSION, MESH_FORMAT_VERSION):
        raise DataFormatError(
            f"data file {path} has format {meta.get('format')}, this spsm reads "
            f"{FORMAT_VERSION} and {MESH_FORMAT_VERSION}."
        )
    return arrays


def shape_names(arrays: dict) -> list[str]:
    """The name of every shape of a category file, in file order."""
    meta = arrays["meta"]
    if "names" in meta:
        return list(meta["names"])
    counters, names = {}, []
    for sp in arrays["split"]:
        counters[int(sp)] = counters.get(int(sp), -1) + 1
        names.append(f"{meta['category']}-{meta['splits'][int(sp)]}-{counters[int(sp)]:04d}")
    return names


def shapes_from_arrays(arrays: dict, split: str | None = None) -> list[Shape]:
    """Rebuild the shapes (meshes, labels, hierarchy, ground truth) of one split, or of all.

    Mesh parts (``part_kind == MESH``) come back from the mesh block; files of real data carry
    shape names and no ground truth (``truth=None``).
    """
    _check_mesh_block(arrays)
    names = shape_names(arrays)
    return [shape_at(arrays, s, names[s]) for s in split_rows(arrays, split)]


def split_rows(arrays: dict, split: str | None) -> list[int]:
    """The file rows of the shapes of one split (all rows for None)."""
    if split is None:
        return list(range(len(arrays["split"])))
    wanted = arrays["meta"]["splits"].index(check_split(split))
    return [s for s in range(len(arrays["split"])) if arrays["split"][s] == wanted]


def _check_mesh_block(arrays: dict) -> None:
    if (arrays["part_kind"] == MESH).any() and "mesh_vertices" not in arrays:
        category = arrays["meta"]["category"]
        raise DataFormatError(f"{category} data: parts are stored as meshes but the file has no mesh block.")


def shape_at(arrays: dict, s: int, name: str) -> Shape:
    """Shape ``s`` of a category file (``shapes_from_arrays`` for one shape)."""
    meta = arrays["meta"]
    labels, nodes, families = meta["labels"], meta["nodes"], meta["families"]
    ps, cs, gs, ms = (arrays[k] for k in ("part_start", "contact_start", "group_start", "group_member_start"))
    parts = [
        Part(_part_mesh(arrays, p), labels[arrays["part_label"][p]], nodes[arrays["part_parent"][p]])
        for p in range(ps[s], ps[s + 1])
    ]
    contacts = [tuple(int(v) for v in c) for c in arrays["contacts"][cs[s] : cs[s + 1]]]
    groups = [
        (SYMMETRY_KINDS[arrays["group_kind"][g]], tuple(int(v) for v in arrays["group_members"][ms[g] : ms[g + 1]]))
        for g in range(gs[s], gs[s + 1])
    ]
    tree = hierarchy_tree(sorted({p.parent for p in parts}), meta["hierarchy"])
    truth = GroundTruth(families[arrays["family"][s]], groups, contacts) if meta.get("ground_truth", True) else None
    return Shape(parts, name=name, category=meta["category"], hierarchy=tree, truth=truth)


class ShapesByName:
    """The shapes of one category file and split, each rebuilt (meshes and all) only when asked for."""

    def __init__(self, category: str, split: str = "train", root=None):
        self.arrays = read_category(_category_file(category, root))
        _check_mesh_block(self.arrays)
        names = shape_names(self.arrays)
        self.index = {names[s]: s for s in split_rows(self.arrays, split)}
        self._shapes: dict[str, Shape] = {}

    def __contains__(self, name: str) -> bool:
        return name in self.index

    def __getitem__(self, name: str) -> Shape:
        if name not in self._shapes:
            self._shapes[name] = shape_at(self.arrays, self.index[name], name)
        return self._shapes[name]


def _part_mesh(arrays: dict, p: int) -> trimesh.Trimesh:
    kind = int(arrays["part_kind"][p])
    if kind != MESH:
        return primitive_mesh(kind, arrays["part_params"][p])
    v0, v1 = arrays["mesh_vertex_start"][p : p + 2]
    f0, f1 = arrays["mesh_face_start"][p : p + 2]
    return trimesh.Trimesh(
        vertices=arrays["mesh_vertices"][v0:v1].astype(np.float64), faces=arrays["mesh_faces"][f0:f1], process=False
    )


def toy_shape(category: str, index: int, seed: int = DEFAULT_SEED) -> Shape:
    """One freshly generated toy shape (any index, also beyond the shipped splits)."""
    check_category(category)
    arrays = _record_arrays(category, [generate_shape_record(category, index, seed)], seed)
    arrays["meta"] = json.loads(str(arrays["meta"]))
    shape = shapes_from_arrays(arrays)[0]
    shape.name = f"{category}-seed{seed}-{index:05d}"
    return shape


def load_toy(category: str, split: str = "train", root=None) -> list[Shape]:
    """The toy shapes of one category and split (``"train"``, ``"val"``, ``"test"``).

    ``root`` is a folder of category files in the toy_data format; by default the folder ``SPSM_DATA``
    names, else the packaged data (``spsm.data.locate``).
    """
    check_split(split)
    return shapes_from_arrays(read_category(_category_file(category, root)), split)


def _category_file(category: str, root=None) -> Path:
    check_category_in(category, root)
    return find(f"{category}.npz", root, "toy data file", "write it with `spsm toy-data --write` or `spsm partnet`")


def check_category_in(category: str, root=None) -> str:
    """``check_category``, and a category outside the toy four must be one the data folder holds
    (``<category>.npz``)."""
    check_category(category)
    folder, why = data_dir(root)
    if category not in CATEGORIES and not (folder / f"{category}.npz").exists():
        held = ", ".join(data_categories(folder)) or "no category"
        raise UnknownNameError(
            f"unknown category {category!r}: the data folder {folder} ({why}) holds {held}; a category of your "
            f"own needs its {category}.npz there (`spsm partnet`) and --data pointing at it."
        )
    return category
