"""PartNet shapes (supp. A, "Data Preparation"): finest-level parts, the filters, the toy_data format.

A PartNet shape folder ``<root>/<anno_id>/`` holds ``result_after_merging.json`` (a list with one
root node; a node has ``"text"``, ``"id"``, optional ``"objs"`` and optional ``"children"``) and
``objs/<name>.obj``.  ``load_partnet_shape`` reads one folder; ``spsm.slots.partnet.convert_partnet``
runs the geometric filters (slot-graph extraction) on each and writes a whole category as one file of
the toy_data format (parts stored as meshes), so that every command that takes ``--data DIR`` runs on
it unchanged.

The filters of supp. A, in the order they run:

- "inconsistent" (supp. A: "parts that do not equal the union of their children"): chairs and
  tables with such a node are rejected; storage furniture and lamps keep the node as one part and
  drop its children;
- "too-few-parts" / "too-many-parts" (supp. A: "only 1 part or more than 30 parts"), counted on
  the finest level after the rule above, before any mesh is read;
- "floating-geometry" (DBSCAN) and "disconnected" (adjacency), by running slot-graph extraction
  itself (``spsm.slots.filters``, in ``spsm.slots.partnet``), so a converted shape is one that
  extraction accepts.

Shapes keep PartNet's orientation (y up) and size; they are moved to stand on y = 0, centred in x
and z (the ``Shape`` convention).  Hierarchy nodes are named by their semantic path
("chair/chair_base/regular_leg_base"), so two sibling instances of one node type share a name.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh

from ..config import ExtractionConfig
from ..errors import MeshError, PartNetError, ShapeRejected, UnknownNameError
from .part_count import check_part_count
from .shape import Shape
from .toy import SPLITS
from .toy_io import hierarchy_tree

HIERARCHY_FILE = "result_after_merging.json"
# PartNet category -> (spsm category, text of PartNet's root node)
CATEGORIES = {
    "Chair": ("chair", "chair"),
    "Table": ("table", "table"),
    "StorageFurniture": ("storage", "storage_furniture"),
    "Lamp": ("lamp", "lamp"),
}
# Supp. A: "For the chairs and tables dataset, we reject these inconsistent shapes."
REJECT_INCONSISTENT = {"chair", "table"}


def partnet_category(name: str) -> tuple[str, str, str]:
    """(PartNet name, spsm name, root text) of a category given by either name."""
    for pn, (ours, root_text) in CATEGORIES.items():
        if name in (pn, ours):
            return pn, ours, root_text
    raise UnknownNameError(f"unknown PartNet category {name!r}; choose one of {', '.join(CATEGORIES)}.")


# --------------------------------------------------------------------------------- hierarchy
@dataclass
class Leaf:
    """One part of the finest level: a leaf node, or an inconsistent node kept whole."""

    label: str
    parent: str  # semantic path of the parent node
    objs: tuple[str, ...]
    node: str  # "'leg' (id 7)", for messages


def read_hierarchy(folder) -> dict:
    """The root node of ``<folder>/result_after_merging.json``, with every node's fields checked."""
    path = Path(folder) / HIERARCHY_FILE
    if not path.is_file():
        raise PartNetError("missing-json", f"PartNet shape folder {folder} has no {HIERARCHY_FILE}.")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except json.JSONDecodeError as exc:
        raise PartNetError(
            "malformed-json",
            f"{path} is not valid JSON (line {exc.lineno}, column "
            f"{exc.colno}: {exc.msg}); the file is malformed or truncated.",
        ) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise PartNetError("malformed-json", f"{path} cannot be read ({type(exc).__name__}).") from None
    if isinstance(data, list) and len(data) == 1:
        data = data[0]
    if not isinstance(data, dict):
        raise PartNetError("malformed-json", f"{path} should hold a list with one root node.")
    _check_node(data, path, "root")
    return data


def _check_node(node, path: Path, where: str) -> None:
    if not isinstance(node, dict) or not isinstance(node.get("text"), str):
        raise PartNetError("malformed-json", f'{path}: {where} is not a node with a "text" name.')
    if "objs" in node and not (isinstance(node["objs"], list) and all(isinstance(o, str) for o in node["objs"])):
        raise PartNetError(
            "malformed-json", f'{path}: node {_node_name(node)} has "objs" that are not a list of names.'
        )
    children = node.get("children", [])
    if not isinstance(children, list):
        raise PartNetError("malformed-json", f'{path}: node {_node_name(node)} has "children" that are not a list.')
    for i, child in enumerate(children):
        _check_node(child, path, f"child {i} of node {_node_name(node)}")


def _node_name(node: dict) -> str:
    return f"{node['text']!r} (id {node['id']})" if "id" in node else repr(node["text"])


def _objs(node: dict) -> set[str]:
    """The objs a node stands for: its own list, or else the union of its children's."""
    if node.get("objs"):
        return set(node["objs"])
    return set().union(*(_objs(c) for c in node.get("children") or []))


def finest_parts(root: dict, category: str, where: str = "shape") -> tuple[list[Leaf], dict[str, str], int]:
    """(finest-level parts, node path -> parent path, inconsistent nodes kept as parts).

    Supp. A: "We use the finest-grained level of parts in this hierarchy."  A node is
    inconsistent when it lists objs that differ from the union of its children's objs (supp. A:
    "parts that do not equal the union of their children"); for chairs and tables that rejects
    the shape, for storage furniture and lamps the node becomes one part and its children go.
    Comparing with the direct children (not all leaves) flags the node itself, not its ancestors,
    whose lists include the node's extra objs; a shape is rejected by either reading alike.
    """
    leaves, parents = [], {}
    kept = 0

    def walk(node, path, parent):
        nonlocal kept
        children = node.get("children") or []
        own = set(node.get("objs") or [])
        below = set().union(*(_objs(c) for c in children))
        if children and own and own != below:
            if category in REJECT_INCONSISTENT:
                only_own, only_leaves = sorted(own - below), sorted(below - own)
                raise ShapeRejected(
                    "inconsistent",
                    f"{where}: node {_node_name(node)} is not the union of its "
                    f"children (objs only in the node: {', '.join(only_own) or 'none'}; only in its "
                    f"children: {', '.join(only_leaves) or 'none'}); {category} shapes with such "
                    f"nodes are rejected (supp. A).",
                )
            kept += 1
            children = []
        if not children:
            if not own:
                raise PartNetError("malformed-json", f"{where}: leaf node {_node_name(node)} lists no objs.")
            leaves.append(Leaf(node["text"], parent, tuple(node["objs"]), _node_name(node)))
            return
        if parent:
            parents[path] = parent
        for child in children:
            walk(child, f"{path}/{child['text']}", path)

    walk(root, root["text"], "")
    return leaves, parents, kept


# ------------------------------------------------------------------------------------ meshes
def read_obj(path: Path) -> trimesh.Trimesh:
    """One PartNet .obj as a triangle mesh, refused with the file named when it is unusable."""
    if not path.is_file():
        raise PartNetError("missing-obj", f"mesh file {path} is missing.")
    try:
        mesh = trimesh.load(path, file_type="obj", force="mesh", process=False)
    except Exception as exc:  # trimesh raises index, value and parse errors alike
        raise PartNetError("bad-mesh", f"mesh file {path} cannot be read ({type(exc).__name__}).") from None
    faces = np.asarray(mesh.faces)
    if len(mesh.vertices) == 0 or faces.ndim != 2 or len(faces) == 0:
        raise PartNetError("bad-mesh", f"mesh file {path} is empty or truncated (no faces).")
    if not np.isfinite(np.asarray(mesh.vertices)).all():
        raise PartNetError("bad-mesh", f"mesh file {path} has NaN or infinite vertex coordinates.")
    return mesh


def load_partnet_shape(
    folder,
    category: str,
    name: str | None = None,
    config: ExtractionConfig | None = None,
    *,
    details: dict | None = None,
) -> Shape:
    """The shape of one PartNet shape folder (``truth=None``), with the cheap filters applied.

    Raises ``PartNetError`` for an unreadable folder and ``ShapeRejected`` for the hierarchy and
    part-count filters; the geometric filters run in ``extract_slot_graph``.  Pass a dict as
    ``details`` to receive ``inconsistent_kept``, the inconsistent nodes kept as parts.
    """
    pn, ours, root_text = partnet_category(category)
    config = config or ExtractionConfig()
    folder = Path(folder)
    name = name or f"{ours}-{folder.name}"
    root = read_hierarchy(folder)
    if root["text"] != root_text:
        raise PartNetError("other-category", f"PartNet shape {folder} is a {root['text']!r}, not a {pn}.")
    leaves, parents, kept = finest_parts(root, ours, where=f"shape {name!r} ({folder / HIERARCHY_FILE})")
    check_part_count(name, len(leaves), config)
    meshes = [trimesh.util.concatenate([read_obj(folder / "objs" / f"{o}.obj") for o in leaf.objs]) for leaf in leaves]
    lo = np.min([m.bounds[0] for m in meshes], 0)
    hi = np.max([m.bounds[1] for m in meshes], 0)
    shift = np.array([-(lo[0] + hi[0]) / 2, -lo[1], -(lo[2] + hi[2]) / 2])
    for m in meshes:  # float32, as the file stores them, so a loaded shape is this very shape
        m.vertices = (np.asarray(m.vertices) + shift).astype(np.float32).astype(np.float64)
    try:
        shape = Shape.from_meshes(meshes, labels=[l.label for l in leaves], name=name, category=ours)
    except MeshError as exc:
        raise PartNetError("bad-mesh", f"{folder}: {exc}") from None
    for part, leaf in zip(shape.parts, leaves):
        part.parent = leaf.parent
    shape.hierarchy = hierarchy_tree(sorted({l.parent for l in leaves}), parents)
    if details is not None:
        details["inconsistent_kept"] = kept
    return shape


# ------------------------------------------------------------------------------------ splits
def read_split_lists(folder, category: str) -> dict[str, str]:
    """anno_id -> split from ``<folder>/<Category>.<split>.json`` (PartNet's train_val_test_split)."""
    pn = partnet_category(category)[0]
    folder = Path(folder)
    out = {}
    for split in SPLITS:
        path = folder / f"{pn}.{split}.json"
        if not path.is_file():
            raise PartNetError("missing-json", f"split list {path} is missing (need {pn}.train/val/test.json).")
        try:
            records = json.loads(path.read_text(encoding="utf-8"))
            ids = [str(r["anno_id"]) for r in records]
        except (json.JSONDecodeError, TypeError, KeyError, UnicodeDecodeError):
            raise PartNetError(
                "malformed-json", f'split list {path} is not a JSON list of records with "anno_id".'
            ) from None
        for a in ids:
            if a in out:
                raise PartNetError("malformed-json", f"split list {path}: shape {a} is also in the {out[a]} list.")
            out[a] = split
    return out
