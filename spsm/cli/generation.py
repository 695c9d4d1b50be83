"""``spsm demo``, ``generate`` and ``evaluate``: new shapes from trained modules, and Table 1 rows.

All three take the same generation options (``generation_options.py``: every rule and number of
test-time generation), and every JSON they print records the options, checkpoint and data used.
"""

from __future__ import annotations

from ..errors import SpsmError
from .common import add_device, categories, check_positive, common, per_category
from .generation_options import add_generation_options, chosen
from .reports import say_demo, say_evaluate, say_generate


def cmd_demo(args) -> dict:
    """The main job: new shapes from the shipped checkpoints, assembled, exported, drawn (``workflows/demo.py``).

    Returns the run's manifest, also written to ``<out>/run.json`` (``workflows/manifest.py``)."""
    import time

    from ..workflows.demo import run_demo
    from ..workflows.manifest import write_manifest

    start = time.perf_counter()
    if args.per_category <= 0:
        raise SpsmError(f"--per-category must be a positive number of shapes, got {args.per_category}.")
    check_positive(max_attempts=args.max_attempts)
    record = run_demo(
        categories(args.category),
        args.per_category,
        args.seed,
        args.out,
        max_attempts=args.max_attempts,
        progress=not args.quiet,
        device=args.device,
        workers=args.workers,
        **_options(args),
    )
    record["seconds"] = time.perf_counter() - start
    return write_manifest(args.out, "demo", args.argv, demo_files(record), record)


def demo_files(record: dict) -> list[str]:
    """Every file a demo run wrote: per category its graphs, meshes and pictures, then the two pictures."""
    files = []
    for c in record["categories"].values():
        for shape in c["shapes"]:
            files += [shape["graph"], shape["mesh"]]
        files += [c["pictures"][k] for k in ("gallery", "sources") if k in c["pictures"]]
    return [*files, record["gallery"], record["sources"]]


def _options(args) -> dict:
    """The generation options the command line set, checked before anything loads."""
    from ..generate.provenance import generation_options

    fields = chosen(args)
    generation_options(**fields)  # one sentence for a bad value, now
    return fields


def _checkpoint(category: str, checkpoints):
    """What ``load_pretrained`` loads: the shipped category, or its file under ``--checkpoints``."""
    if checkpoints is None:
        return category
    from ..nn.checkpoint_path import checkpoint_path

    return checkpoint_path(category, checkpoints)


def cmd_generate(args) -> dict:
    """Generate slot graphs (Sec. 5, supp. C), assemble them (Sec. 6), write graphs, meshes, a gallery."""
    import matplotlib

    matplotlib.use("Agg")
    from ..generate.to_folder import generate_to_folder
    from ..viz.still import gallery

    if args.n <= 0:
        raise SpsmError(f"-n must be a positive number of shapes, got {args.n}.")
    check_positive(max_attempts=args.max_attempts)
    if args.score and args.no_assemble:
        raise SpsmError("--score needs assembled shapes (Root and Stab test their meshes); drop --no-assemble.")
    options = _options(args)
    score = None
    if args.score:
        from ..evaluation.rows import score_report
        from ..evaluation.table import rounded

        full = args.score == "full"
        score = lambda report: rounded(score_report(report, fd=full, fool=full, progress=not args.quiet), 2)  # noqa: E731
    verdicts = None
    if args.score:  # the gallery marks each shape's Root / Stab verdict too
        from ..workflows.demo import shape_verdicts

        verdicts = lambda shapes: [v["verdict"] for v in shape_verdicts([(None, s) for s in shapes])]  # noqa: E731

    def run(category):
        result = generate_to_folder(
            category,
            args.n,
            args.seed,
            args.out,
            args.checkpoints,
            args.data,
            gallery,
            progress=not args.quiet,
            assemble=not args.no_assemble,
            max_attempts=args.max_attempts,
            device=args.device,
            score=score,
            verdicts=verdicts,
            **options,
        )
        return result

    return per_category(args.category, run, data=args.data)


def cmd_evaluate(args) -> dict:
    """A Table 1 row (Sec. 7): generate -n shapes with a method, score Root, Stab, Fool, FD, Parts, Novel."""
    from ..evaluation.rows import evaluate_method, method_options
    from ..evaluation.table import rounded
    from ..generate.model import load_pretrained

    if args.n <= 1:
        raise SpsmError(f"-n must be at least 2 shapes (FD compares two sets), got {args.n}.")
    method_options(args.method)  # an unknown method fails before anything loads
    check_positive(max_attempts=args.max_attempts)
    options = _options(args)

    def run(category):
        model = load_pretrained(
            _checkpoint(category, args.checkpoints), category=category, data=args.data, device=args.device
        )
        row = evaluate_method(
            category,
            args.method,
            args.n,
            args.seed,
            model=model,
            fool=not args.no_fool,
            progress=not args.quiet,
            options=options,
            max_attempts=args.max_attempts,
        )
        return rounded(row, 2)

    return per_category(args.category, run, data=args.data)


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
    sp.add_argument("--seed", type=int, default=0)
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


def add_generate_and_evaluate(sub) -> None:
    sp = sub.add_parser(
        "generate", help="generate new shapes: where / what / how with supp. C's rejection rules, assembled"
    )
    sp.add_argument("--category", default="chair", help="chair (default), table, storage, lamp, all, or one of --data")
    sp.add_argument("-n", "--n", type=int, default=8, help="accepted shapes per category (default 8)")
    sp.add_argument("--seed", type=int, default=0)
    sp.add_argument("--out", default="out/generate", help="folder for <category>/*.json, *.glb, gallery.png")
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
    sp.add_argument("--seed", type=int, default=0)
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
