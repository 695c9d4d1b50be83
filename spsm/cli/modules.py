"""``spsm train`` and ``eval-modules``: the where / what / how modules of one category."""

from __future__ import annotations

from ..errors import SpsmError
from ..metrics.protocol import EVAL_SEED, EVAL_STEPS
from .common import add_device, check_positive, common, per_category, seed_number


def cmd_train(args) -> dict:
    """Train the where / what / how modules with teacher forcing and write one checkpoint per category."""
    from ..train.config import SCHEDULES, TrainConfig, flag_overrides
    from ..workflows.writable import check_writable

    check_positive(
        epochs=args.epochs, steps=args.steps, val_steps=args.val_steps, eval_steps=args.eval_steps, workers=args.workers
    )
    own = {"epochs": "--epochs", "steps_per_epoch": "--steps", "val_steps": "--val-steps", "lr": "--lr"}
    overrides = flag_overrides(
        {k: (f, getattr(args, f[2:].replace("-", "_"))) for k, f in own.items()}, args.set, args.seed
    )
    if args.schedule not in SCHEDULES:
        raise SpsmError(f"unknown schedule {args.schedule!r}; choose one of {', '.join(SCHEDULES)}.")
    check_writable(args.out)  # before any training: a run that cannot be saved is refused now
    import matplotlib  # the heavy libraries load once the plain arguments are checked

    matplotlib.use("Agg")
    from ..device import resolve_device
    from ..train.workflow import module_names, train_category
    from ..viz.still import plot_training_curves

    module_names(args.module)  # an unknown module fails before anything loads
    resolve_device(args.device)  # so does a missing GPU
    if args.recipe is not None:
        return train_with_recipe(args, overrides)
    if args.schedule == "class" and overrides:
        raise SpsmError(
            "--schedule class sets epochs, steps, validation and rates per module; drop "
            + ", ".join(_flag(k, args) for k in overrides)
            + "."
        )
    tc = None if args.schedule == "class" else TrainConfig(seed=args.seed, **overrides)
    workers = args.workers if args.workers is not None else (2 if args.schedule == "class" else 1)
    from ..workflows.record import module_record

    return per_category(
        args.category,
        lambda category: module_record(
            train_category(
                category,
                args.out,
                args.module,
                tc,
                update=args.update,
                resume=args.resume,
                eval_steps=args.eval_steps,
                data=args.data,
                progress=not args.quiet,
                plot_curves=plot_training_curves,
                schedule=args.schedule,
                device=args.device,
                workers=workers,
                seed=args.seed,
            ),
            args.argv,
            category,
            args.data,
            args.seed,
            schedule=args.schedule,
            eval_steps=args.eval_steps,
        ),
        data=args.data,
    )


def _flag(field: str, args) -> str:
    """How the command line set a TrainConfig field: ``--set FIELD`` or its own flag (``--steps``)."""
    if field in {pair.partition("=")[0] for pair in args.set or ()}:
        return "--set " + field
    return "--" + field.replace("steps_per_epoch", "steps").replace("_", "-")


def train_with_recipe(args, overrides: dict) -> dict:
    """``spsm train --recipe NAME``: every module of the category from scratch, as the recipe's runs made it."""
    from ..train.recipes import RECIPES
    from ..train.workflow import train_recipe
    from ..viz.still import plot_training_curves

    if args.recipe not in RECIPES:
        raise SpsmError(f"unknown recipe {args.recipe!r}; choose one of {', '.join(RECIPES)}.")
    clashing = [
        flag
        for flag, given in (
            ("--module " + args.module, args.module != "all"),
            ("--schedule " + args.schedule, args.schedule != "default"),
            ("--update", args.update),
            ("--resume", args.resume),
            ("--seed", args.seed != 0),
            *((_flag(k, args), True) for k in overrides),
        )
        if given
    ]
    if clashing:
        raise SpsmError(
            f"--recipe {args.recipe} sets every module's runs, seeds and rates; drop {', '.join(clashing)}."
        )
    return per_category(
        args.category,
        lambda category: train_recipe(
            category,
            args.out,
            args.recipe,
            eval_steps=args.eval_steps,
            data=args.data,
            plot_curves=plot_training_curves,
            device=args.device,
            workers=args.workers or 2,
            progress=not args.quiet,
        ),
        data=args.data,
    )


def cmd_eval_modules(args) -> dict:
    """Module metrics (Sec. 7) of a checkpoint on teacher-forcing steps of the test split."""
    check_positive(eval_steps=args.eval_steps)
    if args.how_decoys < 0:
        raise SpsmError(f"--how-decoys must be a whole number >= 0, got {args.how_decoys}.")
    from ..train.workflow import evaluate_checkpoint
    from ..workflows.record import module_record

    return per_category(
        args.category,
        lambda category: module_record(
            evaluate_checkpoint(
                category,
                args.checkpoints,
                args.eval_steps,
                args.seed,
                data=args.data,
                device=args.device,
                how_decoys=args.how_decoys,
            ),
            args.argv,
            category,
            args.data,
            args.seed,
            eval_steps=args.eval_steps,
            how_decoys=args.how_decoys,
        ),
        data=args.data,
    )


def add_modules(sub) -> None:
    from ..train.config import TrainConfig

    defaults = TrainConfig()
    sp = sub.add_parser("train", help="train the where / what / how modules (teacher forcing) and write a checkpoint")
    sp.add_argument("--category", default="chair", help="chair (default), table, storage, lamp or all")
    sp.add_argument("--module", default="all", help="where, what, how or all (default)")
    sp.add_argument(
        "--schedule",
        default="default",
        help="default: every module with the flags below; class (not in the paper): each module's own steps "
        "and rate, a shorter schedule in two processes (spsm.train.config.class_schedule; timed in docs/results.md)",
    )
    sp.add_argument(
        "--recipe",
        default=None,
        help="shipped: every module from scratch through the runs that made the shipped checkpoint "
        "(spsm.train.recipes; hours of CPU for chair and storage, in two processes)",
    )
    sp.add_argument("--epochs", type=int, default=None, help=f"default {defaults.epochs}")
    sp.add_argument(
        "--steps", type=int, default=None, help=f"optimisation steps per epoch (default {defaults.steps_per_epoch})"
    )
    sp.add_argument(
        "--val-steps", type=int, default=None, help=f"validation steps after each epoch (default {defaults.val_steps})"
    )
    sp.add_argument(
        "--workers",
        type=int,
        default=None,
        help="train the modules in this many processes of one thread each (default: 2 for --schedule class, "
        "else 1; not in the paper)",
    )
    sp.add_argument("--eval-steps", type=int, default=EVAL_STEPS, help="test steps for the final metrics")
    sp.add_argument("--seed", type=seed_number, default=0)
    sp.add_argument("--out", default="out/checkpoints", help="folder for <category>/modules.pt and curves_*.png")
    sp.add_argument(
        "--update",
        action="store_true",
        help="replace only --module in <out>/<category>/modules.pt and keep its other modules; a new --out "
        "starts from a copy of the shipped checkpoint (one retrained module beside the shipped others)",
    )
    sp.add_argument(
        "--resume",
        action="store_true",
        help="like --update, but --module continues from its weights in the checkpoint (a warm restart; "
        "use another --seed for fresh teacher-forcing steps)",
    )
    sp.add_argument("--lr", type=float, default=None, help=f"Adam's rate (default {defaults.lr})")
    sp.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="FIELD=VALUE",
        help="any TrainConfig field, e.g. --set semi_hard=one --set batch_size=64 (repeatable; "
        "spsm.train.config.TrainConfig lists them with their sources)",
    )
    sp.add_argument("--data", default=None, help="folder with graphs/<category>.npz (default: the shipped toy_data)")
    add_device(sp)
    common(sp)
    sp.set_defaults(run=cmd_train)

    sp = sub.add_parser("eval-modules", help="module metrics (Attach Acc, Avg Rank, Edge Acc) of a checkpoint")
    sp.add_argument("--category", default="chair")
    sp.add_argument(
        "--checkpoints",
        default=None,
        help="folder with <category>/modules.pt (default: out/checkpoints if it exists, else the shipped ones)",
    )
    sp.add_argument("--eval-steps", type=int, default=EVAL_STEPS)
    sp.add_argument(
        "--seed",
        type=seed_number,
        default=EVAL_SEED,
        help="test steps of seed SEED + 2 (default: those spsm train scores)",
    )
    sp.add_argument(
        "--how-decoys",
        type=int,
        default=0,
        help="not in the paper: the how module sees this many random unattached slots highlighted beside "
        "V_target, as in its training (default 0: V_target alone, as training's validation scores it)",
    )
    sp.add_argument("--data", default=None)
    add_device(sp)
    common(sp)
    sp.set_defaults(run=cmd_eval_modules)
