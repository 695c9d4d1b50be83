"""A tiny PartNet in PartNet's layout, written by the tests themselves (no PartNet data is shipped).

``<root>/<anno_id>/result_after_merging.json`` (a list with one root node: "text", "id", "objs",
"children") and ``<root>/<anno_id>/objs/new-<k>.obj``; split lists ``<Category>.<split>.json``
hold records with "anno_id" and "model_id".  Every chair here is the same 4-leg chair of boxes,
y up, broken in one way per folder.
"""

import json
from pathlib import Path

# the 4-leg chair: leaf order back, seat, 4 legs; the back is two objs (a leaf is their union)
SEAT = ((0, 0.45, 0), (1, 0.6, 1))
LEGS = [((x, 0, z), (x + 0.1, 0.454, z + 0.1)) for x, z in ((0, 0), (0.9, 0), (0, 0.9), (0.9, 0.9))]
BACK = [((0, 0.596, 0.9), (1, 0.9, 1)), ((0, 0.9, 0.9), (1, 1.3, 1))]
CHAIR_CONTACTS = [(0, 1), (1, 2), (1, 3), (1, 4), (1, 5)]
STRAY = ((0.3, 0.2, 0.3), (0.33, 0.23, 0.33))  # a floating crumb, far from every part


def box_obj(lo, hi) -> str:
    """A closed box as OBJ text (8 vertices, 12 outward triangles, 1-based indices)."""
    v = [(x, y, z) for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    f = [
        (0, 1, 3),
        (0, 3, 2),
        (4, 6, 7),
        (4, 7, 5),
        (0, 4, 5),
        (0, 5, 1),
        (2, 3, 7),
        (2, 7, 6),
        (0, 2, 6),
        (0, 6, 4),
        (1, 5, 7),
        (1, 7, 3),
    ]
    return "".join(f"v {x} {y} {z}\n" for x, y, z in v) + "".join(f"f {a + 1} {b + 1} {c + 1}\n" for a, b, c in f)


def node(text, *children, objs=None):
    """A hierarchy node; a leaf lists its objs, an inner node gets the union of its leaves unless given."""
    return {"text": text, "children": list(children), "objs": objs}


def _finish(n, counter):
    out = {"text": n["text"], "id": next(counter)}
    kids = [_finish(c, counter) for c in n["children"]]
    if kids:
        out["children"] = kids
        out["objs"] = n["objs"] if n["objs"] is not None else sorted({o for k in kids for o in k["objs"]})
    else:
        out["objs"] = n["objs"]
    return out


def write_shape(root: Path, anno_id: str, tree: dict, boxes: dict) -> Path:
    """One shape folder: the hierarchy and one box .obj per obj name."""
    import itertools

    folder = Path(root) / anno_id
    (folder / "objs").mkdir(parents=True, exist_ok=True)
    (folder / "result_after_merging.json").write_text(json.dumps([_finish(tree, itertools.count())]))
    for name, (lo, hi) in boxes.items():
        (folder / "objs" / f"{name}.obj").write_text(box_obj(lo, hi))
    return folder


def chair_boxes(legs=LEGS):
    boxes = {f"new-{i}": b for i, b in enumerate(legs)}
    boxes.update({"new-4": SEAT, "new-5": BACK[0], "new-6": BACK[1]})
    return boxes


def chair_tree(root="chair", back="chair_back", back_objs=None, back_leaf=("new-5", "new-6"), leg0=("new-0",)):
    return node(
        root,
        node(back, node("back_surface", objs=list(back_leaf)), objs=back_objs),
        node("chair_seat", node("seat_surface", objs=["new-4"])),
        node(
            "chair_base",
            node("regular_leg_base", *[node("leg", objs=list(leg0) if i == 0 else [f"new-{i}"]) for i in range(4)]),
        ),
    )


def write_chair(root, anno_id, **tree_options) -> Path:
    return write_shape(root, anno_id, chair_tree(**tree_options), chair_boxes())


def write_partnet(root: Path) -> dict:
    """The fixture: anno_id -> what it is.  Returns the expected fate of each folder."""
    root = Path(root)
    write_chair(root, "1001")
    thin = [((x, 0, z), (x + 0.08, 0.454, z + 0.08)) for (x, _, z), _ in LEGS]
    write_shape(root, "1002", chair_tree(), chair_boxes(thin))
    write_chair(root, "1003", back_objs=["new-5", "new-6"], back_leaf=["new-5"])  # node != union of children
    write_shape(root, "1004", chair_tree(leg0=("new-0", "new-7")), {**chair_boxes(), "new-7": STRAY})
    write_shape(root, "1005", node("chair", node("chair_seat", node("seat_surface", objs=["new-4"]))), {"new-4": SEAT})
    truncated = write_chair(root, "1006") / "result_after_merging.json"
    truncated.write_text(truncated.read_text()[:-40])
    (write_chair(root, "1007") / "objs" / "new-3.obj").unlink()
    short = list(LEGS)
    short[3] = ((0.9, 0, 0.9), (1.0, 0.25, 1.0))  # a leg that ends in mid-air
    write_shape(root, "1008", chair_tree(), chair_boxes(short))
    many = {f"new-{i}": ((i, 0, 0), (i + 1.001, 1, 1)) for i in range(31)}
    write_shape(root, "1009", node("chair", node("chair_base", *[node("leg", objs=[k]) for k in many])), many)
    write_shape(
        root,
        "1010",
        node("lamp", node("lamp_base", objs=["new-4"]), node("lamp_body", objs=["new-5"])),
        {"new-4": SEAT, "new-5": BACK[0]},
    )
    nan = write_chair(root, "1011") / "objs" / "new-2.obj"
    nan.write_text("v nan 0 0\n" + nan.read_text().split("\n", 1)[1])
    return {
        "1001": "train",
        "1002": "val",
        "1003": "inconsistent",
        "1004": "floating-geometry",
        "1005": "too-few-parts",
        "1006": "malformed-json",
        "1007": "missing-obj",
        "1008": "disconnected",
        "1009": "too-many-parts",
        "1010": "other-category",
        "1011": "bad-mesh",
    }


def write_split_lists(folder: Path, fates: dict, category="Chair") -> Path:
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    chairs = [a for a, f in fates.items() if f != "other-category"]
    lists = {
        "train": [a for a in chairs if fates[a] != "val"],
        "val": [a for a in chairs if fates[a] == "val"],
        "test": [],
    }
    for split, ids in lists.items():
        records = [{"anno_id": a, "model_id": f"m{a}"} for a in ids]
        (folder / f"{category}.{split}.json").write_text(json.dumps(records))
    return folder
