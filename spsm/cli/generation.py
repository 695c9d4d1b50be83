"""``spsm demo``, ``generate`` and ``evaluate``: new shapes from trained modules, and Table 1 rows.

All three take the same generation options (``generation_options.py``: every rule and number of
test-time generation), and every JSON they print records the options, checkpoint and data used.
"""

from __future__ import annotations

from ..errors import SpsmError
from ..generate.methods import method_options
from .common import add_device, categories, check_positive, common, seed_number
from .generation_options import add_generation_options, chosen
from .reports import say_demo, say_evaluate, say_generate


def cmd_demo(args) -> dict:
    """The main job: new shapes from the shipped checkpoints, assembled, exported, drawn (``workflows/demo.py``).

    Returns the run's manifest, also written to ``<out>/run.json`` (``workflows/manifest.py``); an earlier demo's
    files in the folder are replaced, any other run's are refused."""
    import time

    start = time.perf_counter()
    if args.per_category <= 0:
        raise SpsmError(f"--per-category must be a positive number of shapes, got {args.per_category}.")
    check_positive(max_attempts=args.max_attempts)
    options, cats = _options(args), categories(args.category)
    _writable(args.out)
    from ..workflows.manifest import claim_folder, read_manifest, relative, write_manifest

    claim_folder(args.out, replaces="demo")
    from ..workflows.demo import run_demo

    record = run_demo(
        cats,
        args.per_category,
        args.seed,
        args.out,
        max_attempts=args.max_attempts,
        progress=not args.quiet,
        device=args.device,
        workers=args.workers,
        **options,
    )
    record["seconds"] = time.perf_counter() - start
    from pathlib import Path

    path = write_manifest(args.out, "demo", args.argv, demo_files(record), relative(record, Path(args.out)))
    return read_manifest(path)


def demo_files(record: dict) -> list[str]:
    """Every file a demo run wrote: per category its graphs, meshes and pictures, then the two pictures."""
    files = []
    for c in record["categories"].values():
        for shape in c["shapes"]:
            files += [shape["graph"], shape["mesh"]]
        files += [c["pictures"][k] for k in ("gallery", "sources") if k in c["pictures"]]
    return [*files, record["gallery"], record["sources"]]


def _options(args) -> dict:
    """The generation options the command line set, checked before anything loads; ``--assembly`` pairs
    go in as ``assembly``, the changes to the generation's assembly settings."""
    from ..generate.provenance import generation_options

    fields = chosen(args)
    generation_options(**fields)  # one sentence for a bad value, now
    if args.assembly_pairs:
        from ..config import AssemblyConfig
        from ..domains import read_pairs

        fields["assembly"] = read_pairs(args.assembly_pairs, AssemblyConfig, "--assembly")
    return fields


def _writable(out) -> None:
    """An output folder that cannot be written is refused before any work."""
    from ..workflows.writable import check_writable

    check_writable(out)


def _scoring_splits(cats, data, command: str, fd: bool, fool: bool) -> None:
    """An empty split that a score reads is named, with what reads it, before any generation."""
    from ..evaluation.splits import check_scoring_splits

    for category in cats:
        check_scoring_splits(category, data, fd=fd, fool=fool, command=command)


def cmd_generate(args) -> dict:
    """Generate slot graphs (Sec. 5, supp. C), assemble them (Sec. 6), write graphs, meshes, a gallery, run.json."""
    if args.n <= 0:
        raise SpsmError(f"-n must be a positive number of shapes, got {args.n}.")
    check_positive(max_attempts=args.max_attempts)
    if args.score and args.no_assemble:
        raise SpsmError("--score needs assembled shapes (Root and Stab test their meshes); drop --no-assemble.")
    options, seeds, variants = _runs(args)
    cats = categories(args.category, args.data)
    if args.score:
        full = args.score == "full"
        _scoring_splits(cats, args.data, "generate --score", fd=full, fool=full)
    _writable(args.out)
    import matplotlib  # the heavy libraries load once the arguments are checked

    matplotlib.use("Agg")
    from ..viz.still import gallery
    from ..workflows.runs import generate_runs

    return generate_runs(
        cats,
        args.n,
        seeds,
        args.out,
        variants,
        argv=args.argv,
        force=args.force,
        score=args.score,
        checkpoints=args.checkpoints,
        data=args.data,
        gallery=gallery,
        progress=not args.quiet,
        assemble=not args.no_assemble,
        max_attempts=args.max_attempts,
        device=args.device,
        options=options,
    )


def _runs(args, methods: bool = False):
    """(options, seeds, variants) of a command that takes --seeds and --sweep, all checked before work."""
    from ..workflows.variants import check_seeds, parse_sweep, variants

    options = _options(args)
    seeds = check_seeds(args.seeds, 0 if args.seed is None else args.seed, args.seed is not None)
    sweep = parse_sweep(args.sweep, methods=methods)
    if sweep is not None and sweep[0] in options:
        raise SpsmError(f"--sweep {sweep[0]} and its own flag both set {sweep[0]}; give one of them.")
    if sweep is not None and sweep[0] == "method" and args.method != "ours":
        raise SpsmError("--sweep method and --method both set the method; give one of them.")
    return options, seeds, variants(sweep)


def cmd_evaluate(args) -> dict:
    """Table 1 rows (Sec. 7): generate -n shapes with a method, score Root, Stab, Fool, FD, Parts, Novel."""
    if args.n <= 1:
        raise SpsmError(f"-n must be at least 2 shapes (FD compares two sets), got {args.n}.")
    check_positive(max_attempts=args.max_attempts)
    method_options(args.method)
    options, seeds, variants = _runs(args, methods=True)
    cats = categories(args.category, args.data)
    _scoring_splits(cats, args.data, "evaluate", fd=True, fool=not args.no_fool)
    _writable(args.out)
    from ..workflows.runs import evaluate_runs

    return evaluate_runs(
        cats,
        args.method,
        args.n,
        seeds,
        args.out,
        variants,
        argv=args.argv,
        force=args.force,
        checkpoints=args.checkpoints,
        data=args.data,
        fool=not args.no_fool,
        progress=not args.quiet,
        max_attempts=args.max_attempts,
        device=args.device,
        options=options,
    )


def cmd_compare(args) -> dict:
    """Scored runs side by side, each figure's difference from the first with its 95 % interval."""
    from ..workflows.compare import FORMATS, compare_runs

    if args.format not in FORMATS:
        raise SpsmError(f"--format must be one of {', '.join(FORMATS)}, got {args.format!r}.")
    return compare_runs(args.runs, args.format)


def add_demo(sub) -> None:
    sp = sub.add_parser("demo", help="the main job: new shapes from the shipped checkpoints, assembled, in out/demo/")
    sp.add_argument("--category", default="all")
    sp.add_argument("--per-category", type=int, default=3, help="generated shapes per category (default 3)")
    sp.add_argument(
        "--max-attempts",
        type=int,
        default=40,
        help="attempts per category before showing what was accepted (default 40)",
    )
    sp.add_argument("--out", default="out/demo", help="output folder (default out/demo)")
    sp.add_argument("--seed", type=seed_number, default=0)
    sp.add_argument(
        "--workers",
        type=int,
        default=None,
        help="processes the categories run in (default: one per CPU core, up to the categories; 1: this process)",
    )
    add_generation_options(sp)
    add_device(sp)
    common(sp)
    sp.set_defaults(run=cmd_demo, say=say_demo)


def _add_run_source(sp) -> None:
    sp.add_argument(
        "--checkpoints",
        default=None,
        help="a checkpoint file, or a folder with <category>/modules.pt or <category>.pt "
        "(default: the shipped checkpoints)",
    )
    sp.add_argument(
        "--data", default=None, help="folder with graphs/<category>.npz and <category>.npz (default: toy_data)"
    )


def _add_seeds_and_sweep(sp, what: str) -> None:
    sp.add_argument("--seed", type=seed_number, default=None, help="the run's seed (default 0)")
    sp.add_argument(
        "--seeds",
        type=seed_number,
        nargs="+",
        metavar="S",
        default=None,
        help="not in the paper: one run per seed, pooled into one row with 95%% intervals",
    )
    sp.add_argument(
        "--sweep",
        metavar="FIELD=A,B,C",
        default=None,
        help=f"not in the paper: one run per value of one {what} (e.g. nll_margin=10,30,60), in one table",
    )
    sp.add_argument(
        "--force", action="store_true", help="remove the files of an earlier run in --out (listed in its run.json)"
    )


def add_compare(sub) -> None:
    sp = sub.add_parser(
        "compare", help="scored runs side by side: each figure's difference from the first with its 95%% interval"
    )
    sp.add_argument(
        "runs", nargs="*", metavar="RUN", help="a run folder or its run.json, or a file of spsm evaluate --json"
    )
    sp.add_argument("--format", default="markdown", help="markdown (default) or csv")
    common(sp)
    sp.set_defaults(run=cmd_compare)


def add_generate_and_evaluate(sub) -> None:
    sp = sub.add_parser(
        "generate", help="generate new shapes: where / what / how with supp. C's rejection rules, assembled"
    )
    sp.add_argument("--category", default="chair", help="chair (default), table, storage, lamp, all, or one of --data")
    sp.add_argument("-n", "--n", type=int, default=8, help="accepted shapes per category (default 8)")
    _add_seeds_and_sweep(sp, "generation option")
    sp.add_argument(
        "--out", default="out/generate", help="folder for <category>/*.json, *.glb, gallery.png and run.json"
    )
    sp.add_argument("--no-assemble", action="store_true", help="slot graphs only, no Sec. 6 assembly or meshes")
    sp.add_argument("--max-attempts", type=int, default=None, help="give up after this many attempts (default 25 n)")
    sp.add_argument(
        "--score",
        nargs="?",
        const="basic",
        choices=("basic", "full"),
        default=None,
        help="score what was made: Root, Stab (with 95%% intervals), Parts, Novel; `--score full` adds FD and "
        "Fool (trains the realism PointNets, minutes)",
    )
    add_generation_options(sp)
    _add_run_source(sp)
    add_device(sp)
    common(sp)
    sp.set_defaults(run=cmd_generate, say=say_generate)

    sp = sub.add_parser("evaluate", help="a Table 1 row: generate -n shapes, score Root, Stab, Fool, FD, Parts, Novel")
    sp.add_argument("--category", default="chair", help="chair (default), table, storage, lamp, all, or one of --data")
    sp.add_argument("-n", "--n", type=int, default=50, help="generated shapes to score (default 50)")
    _add_seeds_and_sweep(sp, "generation option or method")
    sp.add_argument(
        "--out", default="out/evaluate", help="folder for run.json and <category>/shapes.csv (default out/evaluate)"
    )
    sp.add_argument(
        "--method",
        default="ours",
        help="ours (default), no-symmetry, no-duplicate, random, or, not in the paper, no-duplicate-anywhere "
        "and consistent-edges; generation options set on top",
    )
    sp.add_argument("--no-fool", action="store_true", help="skip training the real-vs-generated PointNet (fool = null)")
    sp.add_argument("--max-attempts", type=int, default=None, help="give up after this many attempts (default 25 n)")
    add_generation_options(sp)
    _add_run_source(sp)
    add_device(sp)
    common(sp)
    sp.set_defaults(run=cmd_evaluate, say=say_evaluate)
