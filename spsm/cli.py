"""The ``spsm`` command line (DESIGN section 4).

Every command takes ``--json`` and then prints one JSON object last.  Bad input raises an
``SpsmError``; it is printed as one sentence, without a traceback, and the exit code is 2.
"""

from __future__ import annotations

import argparse
import json
import sys
import time

from . import __version__
from .data.toy import CATEGORIES, DEFAULT_SEED
from .errors import SpsmError, UnknownNameError


def _categories(name: str) -> list[str]:
    if name == "all":
        return list(CATEGORIES)
    if name not in CATEGORIES:
        raise UnknownNameError(f"unknown category {name!r}; choose one of {', '.join(CATEGORIES)} or all.")
    return [name]


def _per_category(name: str, run) -> dict:
    """``run(category)`` for one category, or a map category -> result for ``all``."""
    cats = _categories(name)
    results = {c: run(c) for c in cats}
    return results if name == "all" else results[cats[0]]


def _print_table(result: dict) -> None:
    """Human-readable output: one line per category when the result maps categories to objects."""
    if result and all(isinstance(v, dict) for v in result.values()):
        for cat, obj in result.items():
            print(f"{cat:8s} " + ", ".join(f"{k} {v}" for k, v in obj.items()))
    else:
        for k, v in result.items():
            print(f"{k}: {v}")


# ------------------------------------------------------------------------------------ data
def cmd_data(args) -> dict:
    """Load toy data, extract slot graphs, score extraction against the ground truth."""
    from .config import ExtractionConfig
    from .data.toy_io import check_split, load_toy
    from .metrics.extraction import score_extraction

    check_split(args.split)
    if args.limit is not None and args.limit <= 0:
        raise SpsmError(f"--limit must be a positive number of shapes, got {args.limit}.")
    config = ExtractionConfig(points_per_part=args.points) if args.points else ExtractionConfig()

    def run(category):
        shapes = load_toy(category, args.split, root=args.data)[: args.limit]
        return score_extraction(shapes, config, progress=not args.quiet, desc=f"{category}/{args.split}").summary()

    return _per_category(args.category, run)


# -------------------------------------------------------------------------------- toy-data
def cmd_toy_data(args) -> dict:
    """Regenerate the toy dataset from its seed; check it against the shipped files or write it."""
    import numpy as np

    from .data.toy_io import TOY_DATA_DIR, generate_category, read_category, write_category
    from pathlib import Path

    out = Path(args.out) if args.out else TOY_DATA_DIR
    result = {}
    for category in _categories(args.category):
        arrays = generate_category(category, seed=args.seed, progress=not args.quiet)
        path = out / f"{category}.npz"
        if args.write:
            write_category(arrays, path)
            result[category] = {"written": str(path), "shapes": int(len(arrays["split"]))}
        else:
            shipped = read_category(path)
            same = all(np.array_equal(arrays[k], shipped[k]) for k in arrays if k != "meta")
            same = same and json.loads(str(arrays["meta"])) == shipped["meta"]
            result[category] = {"matches_shipped": bool(same), "shapes": int(len(arrays["split"]))}
    return result


# ------------------------------------------------------------------------------------ demo
def cmd_demo(args) -> dict:
    """The main job: toy shapes -> slot graphs -> shapes reassembled from their slot graphs alone.

    Until generation lands, the shapes are the toy test shapes themselves: each one's world pose is
    forgotten and the Sec. 6 optimizer puts its parts back from the slots.  ``out/demo/`` gets a
    .glb per shape (parts in insertion-order colours), ``slot_graphs.png`` and ``gallery.png``.
    """
    from pathlib import Path

    import matplotlib

    matplotlib.use("Agg")
    from tqdm.auto import tqdm

    from .assembly import assemble_many
    from .assembly.truth import worst_error
    from .data.toy_io import load_toy
    from .slots.extract import extract_slot_graph
    from .viz.still import gallery

    if args.per_category <= 0:
        raise SpsmError(f"--per-category must be a positive number of shapes, got {args.per_category}.")
    out = Path(args.out)
    cats = _categories(args.category)
    jobs = [s for c in cats for s in load_toy(c, "test")[: args.per_category]]
    graphs = [extract_slot_graph(s) for s in tqdm(jobs, desc="slot graphs", disable=args.quiet)]
    assembled = []
    for k in tqdm(range(0, len(graphs), args.per_category), desc="assembling", disable=args.quiet):
        assembled += assemble_many(graphs[k:k + args.per_category], seed=args.seed)
    files = [str(a.export(out / f"{g.name}.glb")) for g, a in zip(graphs, assembled)]
    ncols = args.per_category * 2 if len(cats) > 1 else 4
    gallery(graphs, ncols=ncols, path=out / "slot_graphs.png",
            titles=[f"{g.name}\n{g.num_parts} parts, {len(g.contacts)} contacts" for g in graphs])
    errors = [worst_error(a) for a in assembled]
    gallery(assembled, ncols=ncols, path=out / "gallery.png",
            titles=[f"{g.name}\nreassembled, worst part {100 * e:.2f}% off" for g, e in zip(graphs, errors)])
    return {"shapes": len(graphs), "out": str(out), "gallery": str(out / "gallery.png"), "meshes": files,
            "worst_error_percent": round(100 * max(errors), 3)}


# ----------------------------------------------------------------------- train / eval-modules
def _module_metrics(modules: dict, graphs, n: int, seed: int) -> dict:
    """Sec. 7 module metrics (0-100) of the given modules on ``n`` fixed teacher-forcing steps."""
    from .train.loop import METRIC, bank_of, score_module
    from .train.samples import fixed_steps

    steps = fixed_steps(graphs, n, seed)
    bank = bank_of(graphs) if "what" in modules else None
    return {METRIC[name]: round(score_module(name, m, steps, bank), 2) for name, m in modules.items()}


def _check_positive(**counts):
    for name, value in counts.items():
        if value is not None and value <= 0:
            raise SpsmError(f"--{name.replace('_', '-')} must be a positive number, got {value}.")


def cmd_train(args) -> dict:
    """Train the where / what / how modules with teacher forcing and write one checkpoint per category."""
    from pathlib import Path

    import matplotlib

    matplotlib.use("Agg")
    from .slots.cache import toy_graphs
    from .train.config import ModelConfig, TrainConfig
    from .train.loop import MODULES, train_module
    from .train.checkpoint import round_to_stored
    from .train.modules_io import save_modules
    from .viz.still import plot_training_curves

    _check_positive(epochs=args.epochs, steps=args.steps, val_steps=args.val_steps, eval_steps=args.eval_steps)
    names = list(MODULES) if args.module == "all" else [args.module]
    if args.module != "all" and args.module not in MODULES:
        raise UnknownNameError(f"unknown module {args.module!r}; choose one of {', '.join(MODULES)} or all.")
    mc = ModelConfig()
    tc = TrainConfig(epochs=args.epochs, steps_per_epoch=args.steps, val_steps=args.val_steps, seed=args.seed)

    def run(category):
        train, val, test = (toy_graphs(category, s, root=args.data) for s in ("train", "val", "test"))
        modules, histories = {}, {}
        for name in names:
            modules[name], histories[name] = train_module(name, train, val, mc, tc, progress=not args.quiet)
            round_to_stored(modules[name])        # the metrics below then describe the fp16 file
        metrics = _module_metrics(modules, test, args.eval_steps, args.seed + 2)
        out = Path(args.out) / category
        path = save_modules(out / "modules.pt", modules, mc, metrics)
        plot_training_curves(histories, path=out / "loss_curves.png")
        return {**metrics, "seconds": round(sum(h.seconds for h in histories.values()), 1),
                "checkpoint": str(path), "curves": str(out / "loss_curves.png")}

    return _per_category(args.category, run)


def cmd_eval_modules(args) -> dict:
    """Module metrics (Sec. 7) of a checkpoint on teacher-forcing steps of the test split."""
    from pathlib import Path

    from .slots.cache import toy_graphs
    from .train.modules_io import load_modules

    _check_positive(eval_steps=args.eval_steps)

    def run(category):
        modules, _, _ = load_modules(Path(args.checkpoints) / category / "modules.pt")
        return _module_metrics(modules, toy_graphs(category, "test", root=args.data), args.eval_steps, args.seed + 2)

    return _per_category(args.category, run)


# -------------------------------------------------------------------------------- generate
def cmd_generate(args) -> dict:
    """Generate slot graphs (Sec. 5, supp. B), assemble them (Sec. 6), write graphs, meshes, a gallery."""
    from pathlib import Path

    from .generate.model import checkpoint_path, load_pretrained
    from .generate.output import write_generated

    if args.n <= 0:
        raise SpsmError(f"-n must be a positive number of shapes, got {args.n}.")
    _check_positive(max_attempts=args.max_attempts)

    def run(category):
        source = category if args.checkpoints is None else checkpoint_path(category, args.checkpoints)
        model = load_pretrained(source, category=category, data=args.data)
        report = model.run(args.n, args.seed, sample=args.sample, symmetry=not args.no_symmetry,
                           duplicates=not args.no_duplicate, assemble=not args.no_assemble,
                           max_attempts=args.max_attempts, progress=not args.quiet)
        out = Path(args.out) / category
        files = write_generated(report.shapes, out, category)
        return {**report.summary(), "out": str(out), "gallery": files["gallery"], "shapes": len(report.shapes)}

    return _per_category(args.category, run)


# ---------------------------------------------------------------------------------- graphs
def cmd_graphs(args) -> dict:
    """Extract every toy shape and write the slot-graph files the networks train on."""
    from .slots.cache import write_toy_graphs

    return {c: {"written": str(write_toy_graphs(c, root=args.data, progress=not args.quiet))}
            for c in _categories(args.category)}


# --------------------------------------------------------------------------------- partnet
def cmd_partnet(args) -> dict:
    """Convert PartNet shape folders to the toy_data format (supp. A filters), for ``--data DIR``."""
    from .config import ExtractionConfig
    from .data.partnet import convert_partnet

    if args.limit is not None and args.limit <= 0:
        raise SpsmError(f"--limit must be a positive number of shapes, got {args.limit}.")
    config = ExtractionConfig(points_per_part=args.points) if args.points else ExtractionConfig()
    return convert_partnet(args.root, args.category, args.out, splits=args.splits, config=config,
                           limit=args.limit, progress=not args.quiet)


# ------------------------------------------------------------------------------------ main
def build_parser() -> argparse.ArgumentParser:
    from .train.config import TrainConfig

    TRAIN_DEFAULTS = TrainConfig()
    p = argparse.ArgumentParser(prog="spsm", description="The Shape Part Slot Machine on toy data (CPU).")
    p.add_argument("--version", action="version", version=f"spsm {__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def common(sp):
        sp.add_argument("--json", action="store_true", help="print one JSON object last")
        sp.add_argument("--quiet", action="store_true", help="no progress bars")

    sp = sub.add_parser("data", help="extract slot graphs and score them against the toy ground truth")
    sp.add_argument("--category", default="all", help="chair, table, storage, lamp or all (default)")
    sp.add_argument("--split", default="test", help="train, val or test (default)")
    sp.add_argument("--limit", type=int, default=None, help="only the first N shapes of each split")
    sp.add_argument("--points", type=int, default=None, help="points per part (default: the paper's 3000)")
    sp.add_argument("--data", default=None, help="folder of category files in the toy_data format")
    common(sp)
    sp.set_defaults(run=cmd_data)

    sp = sub.add_parser("demo", help="the main job: toy shapes to slot graphs and pictures in out/demo/")
    sp.add_argument("--category", default="all")
    sp.add_argument("--per-category", type=int, default=2, help="shapes per category (default 2)")
    sp.add_argument("--out", default="out/demo", help="output folder (default out/demo)")
    sp.add_argument("--seed", type=int, default=0)
    common(sp)
    sp.set_defaults(run=cmd_demo)

    sp = sub.add_parser("train", help="train the where / what / how modules (teacher forcing) and write a checkpoint")
    sp.add_argument("--category", default="chair", help="chair (default), table, storage, lamp or all")
    sp.add_argument("--module", default="all", help="where, what, how or all (default)")
    sp.add_argument("--epochs", type=int, default=TRAIN_DEFAULTS.epochs)
    sp.add_argument("--steps", type=int, default=TRAIN_DEFAULTS.steps_per_epoch, help="optimisation steps per epoch")
    sp.add_argument("--val-steps", type=int, default=TRAIN_DEFAULTS.val_steps, help="validation steps after each epoch")
    sp.add_argument("--eval-steps", type=int, default=200, help="test steps for the final metrics")
    sp.add_argument("--seed", type=int, default=0)
    sp.add_argument("--out", default="out/checkpoints", help="folder for <category>/modules.pt and loss_curves.png")
    sp.add_argument("--data", default=None, help="folder with graphs/<category>.npz (default: the shipped toy_data)")
    common(sp)
    sp.set_defaults(run=cmd_train)

    sp = sub.add_parser("eval-modules", help="module metrics (Attach Acc, Avg Rank, Edge Acc) of a checkpoint")
    sp.add_argument("--category", default="chair")
    sp.add_argument("--checkpoints", default="out/checkpoints", help="folder with <category>/modules.pt")
    sp.add_argument("--eval-steps", type=int, default=200)
    sp.add_argument("--seed", type=int, default=0)
    sp.add_argument("--data", default=None)
    common(sp)
    sp.set_defaults(run=cmd_eval_modules)

    sp = sub.add_parser("generate", help="generate new shapes: where / what / how with supp. B's rejection rules, assembled")
    sp.add_argument("--category", default="chair", help="chair (default), table, storage, lamp or all")
    sp.add_argument("-n", "--n", type=int, default=8, help="accepted shapes per category (default 8)")
    sp.add_argument("--seed", type=int, default=0)
    sp.add_argument("--out", default="out/generate", help="folder for <category>/*.json, *.glb, gallery.png")
    sp.add_argument("--sample", action="store_true", help="sample the modules instead of MAP inference")
    sp.add_argument("--no-symmetry", action="store_true", help="no symmetry-aware re-ranking (Sec. 5)")
    sp.add_argument("--no-duplicate", action="store_true", help="never two parts from one source shape")
    sp.add_argument("--no-assemble", action="store_true", help="slot graphs only, no Sec. 6 assembly or meshes")
    sp.add_argument("--max-attempts", type=int, default=None, help="give up after this many attempts (default 25 n)")
    sp.add_argument("--checkpoints", default=None,
                    help="folder with <category>.pt or <category>/modules.pt (default: toy_data/checkpoints)")
    sp.add_argument("--data", default=None, help="folder with graphs/<category>.npz and <category>.npz (default: toy_data)")
    common(sp)
    sp.set_defaults(run=cmd_generate)

    sp = sub.add_parser("graphs", help="extract all toy shapes and write toy_data/graphs/ (what training reads)")
    sp.add_argument("--category", default="all")
    sp.add_argument("--data", default=None, help="folder of category files (default: the shipped toy_data)")
    sp.add_argument("--write", action="store_true", help="accepted for clarity; the command always writes")
    common(sp)
    sp.set_defaults(run=cmd_graphs)

    sp = sub.add_parser("toy-data", help="regenerate the toy dataset from its seed (check or --write)")
    sp.add_argument("--category", default="all")
    sp.add_argument("--seed", type=int, default=DEFAULT_SEED)
    sp.add_argument("--write", action="store_true", help="write the files instead of checking them")
    sp.add_argument("--out", default=None, help="folder to write to or check (default: the shipped toy_data)")
    common(sp)
    sp.set_defaults(run=cmd_toy_data)

    sp = sub.add_parser("partnet", help="convert PartNet shape folders to the toy_data format (supp. A filters)")
    sp.add_argument("--root", required=True, help="folder of PartNet shape folders (<anno_id>/result_after_merging.json)")
    sp.add_argument("--category", required=True, help="Chair, Table, StorageFurniture or Lamp")
    sp.add_argument("--out", required=True, help="folder to write <category>.npz to (then --data DIR reads it)")
    sp.add_argument("--splits", default=None, help="folder of PartNet split lists <Category>.<split>.json "
                    "(default: every shape goes to train)")
    sp.add_argument("--limit", type=int, default=None, help="only the first N shape folders")
    sp.add_argument("--points", type=int, default=None, help="points per part for the filters (default: 3000)")
    common(sp)
    sp.set_defaults(run=cmd_partnet)
    return p


def main(argv=None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    start = time.perf_counter()
    try:
        result = args.run(args)
    except SpsmError as exc:
        print(f"spsm {args.command}: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"spsm {args.command}: interrupted", file=sys.stderr)
        return 130
    if args.command == "demo":
        result["seconds"] = round(time.perf_counter() - start, 2)
    if args.json:
        print(json.dumps(result, sort_keys=False))
    else:
        _print_table(result)
        print(f"({time.perf_counter() - start:.1f} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
