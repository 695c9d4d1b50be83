"""``spsm data``, ``toy-data``, ``graphs`` and ``partnet``: the datasets and their slot graphs."""

from __future__ import annotations

import sys

from ..errors import SpsmError
from ..workflows.writable import check_writable
from .common import categories, check_positive, common, per_category


def cmd_data(args) -> dict:
    """Load toy data, extract slot graphs, score extraction against the ground truth."""
    from ..config import ExtractionConfig
    from ..data.toy_io import check_split, load_toy
    from ..metrics.extraction import score_extraction

    check_split(args.split)
    if args.limit is not None and args.limit <= 0:
        raise SpsmError(f"--limit must be a positive number of shapes, got {args.limit}.")
    check_positive(points=args.points)
    config = ExtractionConfig(points_per_part=args.points) if args.points else ExtractionConfig()

    def run(category):
        shapes = load_toy(category, args.split, root=args.data)[: args.limit]
        return score_extraction(shapes, config, progress=not args.quiet, desc=f"{category}/{args.split}").summary()

    return per_category(args.category, run, data=args.data)


def cmd_toy_data(args) -> dict:
    """Regenerate the toy dataset from its seed; check it against the shipped files or write it."""
    from ..data.locate import data_dir
    from ..data.toy import DEFAULT_SEED
    from ..data.toy_io import regenerate_category

    out = data_dir(args.out)[0]
    seed = DEFAULT_SEED if args.seed is None else args.seed
    if args.write:
        check_writable(out)
    return {
        category: regenerate_category(category, out, seed, args.write, progress=not args.quiet)
        for category in categories(args.category)
    }


def cmd_graphs(args) -> dict:
    """Extract every toy shape and write the slot-graph files the networks train on."""
    from ..data.locate import check_data_folder, data_dir
    from ..slots.cache import write_toy_graphs

    check_data_folder(args.data)
    check_writable(data_dir(args.data)[0] / "graphs", "--data")
    return {
        c: {"written": str(write_toy_graphs(c, root=args.data, progress=not args.quiet))}
        for c in categories(args.category, args.data)
    }


def cmd_partnet(args) -> dict:
    """Convert PartNet shape folders to the toy_data format (supp. A filters), for ``--data DIR``."""
    from ..config import ExtractionConfig
    from ..slots.partnet import convert_partnet

    if args.example is not None:
        return write_partnet_example(args.example)
    given = (("--root", args.root), ("--category", args.category), ("--out", args.out))
    missing = [flag for flag, value in given if not value]
    if missing:
        raise SpsmError(f"spsm partnet needs {', '.join(missing)} (or --example DIR to write a small PartNet).")
    if args.limit is not None and args.limit <= 0:
        raise SpsmError(f"--limit must be a positive number of shapes, got {args.limit}.")
    check_positive(points=args.points)
    config = ExtractionConfig(points_per_part=args.points) if args.points else ExtractionConfig()
    return convert_partnet(
        args.root,
        args.category,
        args.out,
        splits=args.splits,
        config=config,
        limit=args.limit,
        progress=not args.quiet,
        name=args.name,
        report=(lambda line: print(line, file=sys.stderr)) if args.verbose else None,
    )


def write_partnet_example(folder) -> dict:
    """``spsm partnet --example DIR``: the small PartNet of ``spsm.data.partnet_example``, refused over files."""

    from ..data.partnet_example import write_example

    folder = check_writable(folder, "--example")
    if folder.exists() and any(folder.iterdir()):
        raise SpsmError(f"--example {folder}: the folder is not empty; name a new one.")
    counts = write_example(folder)
    counts["next"] = (
        f"spsm partnet --root {folder} --splits {counts['splits']} --category Chair --name bench --out DATA"
    )
    return counts


def add_data(sub) -> None:
    sp = sub.add_parser("data", help="extract slot graphs and score them against the toy ground truth")
    sp.add_argument("--category", default="all", help="chair, table, storage, lamp or all (default)")
    sp.add_argument("--split", default="test", help="train, val or test (default)")
    sp.add_argument("--limit", type=int, default=None, help="only the first N shapes of each split")
    sp.add_argument("--points", type=int, default=None, help="points per part (default: the paper's 3000)")
    sp.add_argument("--data", default=None, help="folder of category files in the toy_data format")
    common(sp)
    sp.set_defaults(run=cmd_data)


def add_graphs_and_toy_data(sub) -> None:
    sp = sub.add_parser("graphs", help="extract all toy shapes and write toy_data/graphs/ (what training reads)")
    sp.add_argument("--category", default="all")
    sp.add_argument("--data", default=None, help="folder of category files (default: the shipped toy_data)")
    sp.add_argument("--write", action="store_true", help="accepted for clarity; the command always writes")
    common(sp)
    sp.set_defaults(run=cmd_graphs)

    sp = sub.add_parser("toy-data", help="regenerate the toy dataset from its seed (check or --write)")
    sp.add_argument("--category", default="all")
    sp.add_argument(
        "--seed", type=int, default=None, help="the dataset's seed (default: the shipped one, toy.DEFAULT_SEED)"
    )
    sp.add_argument("--write", action="store_true", help="write the files instead of checking them")
    sp.add_argument("--out", default=None, help="folder to write to or check (default: the shipped toy_data)")
    common(sp)
    sp.set_defaults(run=cmd_toy_data)


def add_partnet(sub) -> None:
    sp = sub.add_parser("partnet", help="convert PartNet shape folders to the toy_data format (supp. A filters)")
    sp.add_argument(
        "--root", default=None, help="folder of PartNet shape folders (<anno_id>/result_after_merging.json)"
    )
    sp.add_argument("--category", default=None, help="Chair, Table, StorageFurniture or Lamp (PartNet's hierarchy)")
    sp.add_argument(
        "--name",
        default=None,
        help="the category's name in spsm (default chair, table, storage or lamp; e.g. bench for your own)",
    )
    sp.add_argument("--out", default=None, help="folder to write <name>.npz to (then --data DIR reads it)")
    sp.add_argument(
        "--example",
        default=None,
        metavar="DIR",
        help="write a small PartNet (chairs of many proportions, broken folders, split lists) into DIR and stop",
    )
    sp.add_argument(
        "--splits",
        default=None,
        help="folder of PartNet split lists <Category>.<split>.json (default: every shape goes to train)",
    )
    sp.add_argument("--limit", type=int, default=None, help="only the first N shape folders")
    sp.add_argument("--points", type=int, default=None, help="points per part for the filters (default: 3000)")
    sp.add_argument("--verbose", action="store_true", help="a line on stderr per rejected folder, with its reason")
    common(sp)
    sp.set_defaults(run=cmd_partnet)
