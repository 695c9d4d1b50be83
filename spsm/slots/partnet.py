"""PartNet to the toy_data format (supp. A): every shape through the filters, kept ones in one file.

``spsm.data.partnet`` reads a shape folder and applies the hierarchy and part-count filters; here each
shape also runs slot-graph extraction (floating geometry, disconnected), so a converted shape is one
that extraction accepts.
"""

from __future__ import annotations

import tempfile
from collections import Counter
from pathlib import Path

import numpy as np
from tqdm.auto import tqdm

from ..config import ExtractionConfig
from ..data.partnet import HIERARCHY_FILE, load_partnet_shape, partnet_category, read_split_lists
from ..data.shape import Shape
from ..data.toy import SPLITS
from ..data.toy_io import MESH, _record_arrays, check_category, write_category
from ..errors import PartNetError, ShapeRejected, SpsmError
from .extract import extract_slot_graph

SKIPPED = {"other-category"}  # not rejections: folders of other PartNet categories


def _check_writable(out: Path) -> None:
    try:
        out.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=out):
            pass
    except OSError as exc:
        raise SpsmError(f"cannot write to {out}: {exc.strerror or exc}.") from None


def _record(shape: Shape) -> dict:
    n = shape.num_parts
    return {
        "family": "partnet",
        "kinds": np.full(n, MESH, np.int8),
        "params": np.zeros((n, 8)),
        "labels": [p.label for p in shape.parts],
        "parents": [p.parent for p in shape.parts],
        "contacts": [],
        "groups": [],
        "truth": False,
        "meshes": [(p.mesh.vertices, p.mesh.faces) for p in shape.parts],
    }


def convert_partnet(
    root,
    category: str,
    out,
    splits=None,
    config: ExtractionConfig | None = None,
    limit: int | None = None,
    progress: bool = True,
    name: str | None = None,
    report=None,
) -> dict:
    """Convert the PartNet shapes of one category under ``root`` to ``out/<name>.npz``.

    ``splits`` is a folder of PartNet split lists (``Chair.train.json`` ...); without it every
    shape of the category goes to train.  ``name``: the category's name in spsm (default chair,
    table, storage or lamp; ``bench`` for benches modelled with PartNet's chair hierarchy).
    Returns the counts: every folder under ``root`` is kept (shapes per split), rejected (by reason:
    supp. A filters and unreadable folders; ``rejected_folders`` names each with its reason and sentence),
    skipped (another category) or in no split list.  ``report(line)``: called with a line per rejected folder.
    """
    pn, ours, _ = partnet_category(category)
    ours = check_category(name) if name is not None else ours
    root, out = Path(root), Path(out)
    config = config or ExtractionConfig()
    if not root.is_dir():
        raise PartNetError("missing-folder", f"PartNet folder {root} does not exist or is not a folder.")
    _check_writable(out)
    listed = read_split_lists(splits, pn) if splits is not None else None
    folders = sorted((p.name for p in root.iterdir() if p.is_dir()), key=lambda n: (len(n), n))
    unlisted = []
    if listed is not None:
        jobs = list(listed.items())
        # folders no split list names (not converted) are accounted for, by name
        unlisted = [f for f in folders if f not in listed and (root / f / HIERARCHY_FILE).exists()]
    else:
        jobs = [(a, "train") for a in folders]
    jobs = jobs[:limit]
    records, split_of, names, parents = [], [], [], {}
    rejected, skipped = Counter(), Counter()
    rejected_folders = []  # each rejected folder by name, with its reason and sentence
    inconsistent_kept = 0
    for anno_id, split in tqdm(jobs, desc=f"PartNet {pn}", disable=not progress):
        try:
            details = {}
            shape = load_partnet_shape(root / anno_id, pn, config=config, details=details)
            extract_slot_graph(shape, config)  # floating geometry, disconnected (supp. A)
        except (ShapeRejected, PartNetError) as exc:
            (skipped if exc.reason in SKIPPED else rejected)[exc.reason] += 1
            if exc.reason not in SKIPPED:
                rejected_folders.append({"folder": anno_id, "reason": exc.reason, "message": str(exc)})
                if report is not None:
                    report(f"rejected {anno_id} ({exc.reason}): {exc}")
            continue
        records.append(_record(shape))
        split_of.append(SPLITS.index(split))
        names.append(shape.name)
        parents.update((node, parent) for node, parent in shape.hierarchy if parent)
        inconsistent_kept += details["inconsistent_kept"]
    summary = {
        "category": ours,
        "shapes": len(records),
        "splits": {s: split_of.count(i) for i, s in enumerate(SPLITS)},
        "rejected": dict(sorted(rejected.items())),
        "rejected_folders": rejected_folders,
        "skipped": dict(sorted(skipped.items())),
        "not_in_any_split": unlisted,
        "folders_read": len(jobs),
        "inconsistent_parts_kept": inconsistent_kept,
    }
    if not records:
        raise PartNetError(
            "no-shapes",
            f"no {pn} shape under {root} passed the filters "
            f"(rejected: {summary['rejected'] or 'none'}, skipped: {summary['skipped'] or 'none'}).",
        )
    arrays = _record_arrays(
        ours,
        records,
        seed=None,
        splits=np.array(split_of, np.int8),
        hierarchy=dict(sorted(parents.items())),
        names=names,
    )
    summary["out"] = str(write_category(arrays, out / f"{ours}.npz"))
    return summary
