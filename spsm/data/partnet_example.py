"""A small PartNet in PartNet's own layout, to try the own-data route without PartNet (``spsm partnet --example``).

``<root>/<anno_id>/result_after_merging.json`` (a list with one root node: "text", "id", "objs",
"children") and ``<root>/<anno_id>/objs/new-<k>.obj``; split lists ``<Category>.<split>.json``
hold records with "anno_id" and "model_id".  ``write_partnet`` writes the folders the tests read:
the same 4-leg chair of boxes, y up, broken in one way per folder.  ``write_example`` adds chairs
of many proportions and the split lists, enough to convert, train, generate and evaluate on.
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


EXAMPLE_SPLITS = {"train": 24, "val": 6, "test": 6}
"""Good chairs per split of ``write_example`` (beside the fixture's broken folders)."""


def proportioned_chair(rng) -> tuple[dict, dict]:
    """(tree, boxes) of a 4-leg chair of random width, depth, seat height, leg thickness and back height;
    each part overlaps the next by a few millimetres, as a modelled chair's parts touch."""
    w, d = rng.uniform(0.8, 1.2, 2)
    h, t, back = rng.uniform(0.4, 0.5), rng.uniform(0.06, 0.12), rng.uniform(0.5, 0.8)
    legs = [((x, 0, z), (x + t, h + 0.004, z + t)) for x in (0, w - t) for z in (0, d - t)]
    boxes = {f"new-{i}": b for i, b in enumerate(legs)}
    boxes["new-4"] = ((0, h, 0), (w, h + 0.15, d))
    boxes["new-5"] = ((0, h + 0.146, d - 0.1), (w, h + 0.15 + back / 2, d))
    boxes["new-6"] = ((0, h + 0.15 + back / 2, d - 0.1), (w, h + 0.15 + back, d))
    return chair_tree(), boxes


def write_example(root, seed: int = 0) -> dict:
    """The tests' folders (``write_partnet``) plus ``EXAMPLE_SPLITS`` good chairs of many proportions, and
    split lists in ``<root>/splits``; two good folders are left out of every list.  Returns the counts."""
    import numpy as np

    root = Path(root)
    fates = write_partnet(root)
    rng = np.random.default_rng(seed)
    lists = {split: [] for split in EXAMPLE_SPLITS}
    anno = 2001
    for split, count in EXAMPLE_SPLITS.items():
        for _ in range(count):
            write_shape(root, str(anno), *proportioned_chair(rng))
            lists[split].append(str(anno))
            anno += 1
    unlisted = []
    for _ in range(2):
        write_shape(root, str(anno), *proportioned_chair(rng))
        unlisted.append(str(anno))
        anno += 1
    lists["train"] += [a for a, fate in fates.items() if fate not in ("val", "other-category")]
    lists["val"] += [a for a, fate in fates.items() if fate == "val"]
    splits = root / "splits"
    splits.mkdir(exist_ok=True)
    for split, ids in lists.items():
        records = [{"anno_id": a, "model_id": f"m{a}"} for a in ids]
        (splits / f"Chair.{split}.json").write_text(json.dumps(records))
    return {
        "folders": len(fates) + sum(EXAMPLE_SPLITS.values()) + len(unlisted),
        "listed": {s: len(v) for s, v in lists.items()},
        "broken": sorted(f for f in fates.values() if f not in ("train", "val")),
        "not_in_any_split": unlisted,
        "splits": str(splits),
    }
