"""``spsm demo``, ``generate`` and ``evaluate``: new shapes from trained modules, and Table 1 rows."""

from __future__ import annotations

from ..errors import SpsmError
from ..nn.how_decoys import TEST_DECOYS
from .common import add_device, categories, check_positive, common, per_category


def cmd_demo(args) -> dict:
    """The main job: new shapes from the shipped checkpoints, assembled, exported, drawn (``workflows/demo.py``)."""
    import matplotlib

    matplotlib.use("Agg")
    from ..viz.still import gallery
    from ..workflows.demo import run_demo

    if args.per_category <= 0:
        raise SpsmError(f"--per-category must be a positive number of shapes, got {args.per_category}.")
    check_positive(max_attempts=args.max_attempts)
    result = run_demo(
        categories(args.category),
        args.per_category,
        args.seed,
        args.out,
        gallery,
        max_attempts=args.max_attempts,
        progress=not args.quiet,
        consistent_edges=args.consistent_edges,
        sibling_copies=args.sibling_copies,
        device=args.device,
        workers=args.workers,
    )
    for line in result["summary"]:
        print(line)
    return result


def cmd_generate(args) -> dict:
    """Generate slot graphs (Sec. 5, supp. C), assemble them (Sec. 6), write graphs, meshes, a gallery."""
    import matplotlib

    matplotlib.use("Agg")
    from ..generate.to_folder import generate_to_folder
    from ..viz.still import gallery

    if args.n <= 0:
        raise SpsmError(f"-n must be a positive number of shapes, got {args.n}.")
    check_positive(max_attempts=args.max_attempts)
    return per_category(
        args.category,
        lambda category: generate_to_folder(
            category,
            args.n,
            args.seed,
            args.out,
            args.checkpoints,
            args.data,
            gallery,
            progress=not args.quiet,
            sample=args.sample,
            symmetry=not args.no_symmetry,
            duplicates=not (args.no_duplicate or args.no_duplicate_anywhere),
            duplicate_scope="anywhere" if args.no_duplicate_anywhere else "attached",
            wide_window=args.wide_window,
            how_decoys=args.how_decoys,
            assemble=not args.no_assemble,
            consistent_edges=args.consistent_edges,
            sibling_copies=args.sibling_copies,
            max_attempts=args.max_attempts,
            device=args.device,
        ),
    )


def cmd_evaluate(args) -> dict:
    """A Table 1 row (Sec. 7): generate -n shapes with a method, score Root, Stab, Fool, FD, Parts, Novel."""
    from ..evaluation.rows import evaluate_method, method_options
    from ..evaluation.table import rounded
    from ..generate.model import load_pretrained

    if args.n <= 1:
        raise SpsmError(f"-n must be at least 2 shapes (FD compares two sets), got {args.n}.")
    method_options(args.method)  # an unknown method fails before anything loads

    def run(category):
        model = load_pretrained(category, data=args.data, device=args.device)
        row = evaluate_method(
            category, args.method, args.n, args.seed, model=model, fool=not args.no_fool, progress=not args.quiet
        )
        return rounded(row, 2)

    return per_category(args.category, run)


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
    sp.add_argument(
        "--consistent-edges",
        action="store_true",
        help="not in the paper: a part joining at two or more slots takes the admissible edges that "
        "lay out best (spsm/generate/consistency.py)",
    )
    add_sibling_copies(sp)
    add_device(sp)
    common(sp)
    sp.set_defaults(run=cmd_demo)


def add_sibling_copies(sp) -> None:
    sp.add_argument(
        "--sibling-copies",
        action="store_true",
        help="not in the paper: a symmetry group goes on with the copies of the group its first member came "
        "from, even beyond rule 3's margin (legs of one length)",
    )


def add_generate_and_evaluate(sub) -> None:
    sp = sub.add_parser(
        "generate", help="generate new shapes: where / what / how with supp. C's rejection rules, assembled"
    )
    sp.add_argument("--category", default="chair", help="chair (default), table, storage, lamp or all")
    sp.add_argument("-n", "--n", type=int, default=8, help="accepted shapes per category (default 8)")
    sp.add_argument("--seed", type=int, default=0)
    sp.add_argument("--out", default="out/generate", help="folder for <category>/*.json, *.glb, gallery.png")
    sp.add_argument("--sample", action="store_true", help="sample the modules instead of MAP inference")
    sp.add_argument("--no-symmetry", action="store_true", help="no symmetry-aware re-ranking (Sec. 5)")
    sp.add_argument(
        "--no-duplicate", action="store_true", help="no two parts of one source shape attached to each other (Fig. 8d)"
    )
    sp.add_argument(
        "--no-duplicate-anywhere",
        action="store_true",
        help="not in the paper: no two parts of one source shape anywhere in the shape",
    )
    sp.add_argument(
        "--wide-window",
        choices=("all", "symmetric"),
        default="all",
        help="rule 3's margin of 100 with symmetry (supp. C) applies to every candidate (all, default) or to "
        "symmetric candidates only (symmetric, the official code's reading)",
    )
    sp.add_argument(
        "--how-decoys",
        type=int,
        default=TEST_DECOYS,
        help="not in the paper: the how module sees this many random unattached slots highlighted beside "
        f"V_target, as in its training (default {TEST_DECOYS}, the official code's; 0: V_target alone)",
    )
    sp.add_argument(
        "--consistent-edges",
        action="store_true",
        help="not in the paper: a part joining at two or more slots takes the admissible edges that "
        "lay out best (spsm/generate/consistency.py)",
    )
    add_sibling_copies(sp)
    sp.add_argument("--no-assemble", action="store_true", help="slot graphs only, no Sec. 6 assembly or meshes")
    sp.add_argument("--max-attempts", type=int, default=None, help="give up after this many attempts (default 25 n)")
    sp.add_argument(
        "--checkpoints",
        default=None,
        help="folder with <category>/modules.pt or <category>.pt (default: the shipped checkpoints)",
    )
    sp.add_argument(
        "--data", default=None, help="folder with graphs/<category>.npz and <category>.npz (default: toy_data)"
    )
    add_device(sp)
    common(sp)
    sp.set_defaults(run=cmd_generate)

    sp = sub.add_parser("evaluate", help="a Table 1 row: generate -n shapes, score Root, Stab, Fool, FD, Parts, Novel")
    sp.add_argument("--category", default="chair", help="chair (default), table, storage, lamp or all")
    sp.add_argument("-n", "--n", type=int, default=50, help="generated shapes to score (default 50)")
    sp.add_argument("--seed", type=int, default=0)
    sp.add_argument(
        "--method",
        default="ours",
        help="ours (default), no-symmetry, no-duplicate, random, or, not in the paper, no-duplicate-anywhere "
        "and consistent-edges",
    )
    sp.add_argument("--no-fool", action="store_true", help="skip training the real-vs-generated PointNet (fool = null)")
    sp.add_argument(
        "--data", default=None, help="folder with graphs/<category>.npz and <category>.npz (default: toy_data)"
    )
    add_device(sp)
    common(sp)
    sp.set_defaults(run=cmd_evaluate)
