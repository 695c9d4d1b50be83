"""``spsm course [DIR]``: the notebooks out of the installed package, ready to open in JupyterLab."""

from __future__ import annotations

from .common import common


def cmd_course(args) -> dict:
    """Copy the course into DIR; the output's ``open`` is the line that opens it, which ``--open`` runs."""
    from ..course.install import install_course

    result = install_course(args.dir, force=args.force)
    if args.open:
        import shlex
        import subprocess

        subprocess.run(shlex.split(result["open"]), check=False)
    return {k: (len(v) if isinstance(v, list) else v) for k, v in result.items()}


def add_course(sub) -> None:
    from ..course.install import DEFAULT_DIR

    sp = sub.add_parser("course", help="copy the course notebooks (with their outputs) into DIR to run in JupyterLab")
    sp.add_argument(
        "dir", nargs="?", default=str(DEFAULT_DIR), help=f"folder for the notebooks (default ./{DEFAULT_DIR})"
    )
    sp.add_argument("--force", action="store_true", help="overwrite notebooks that differ from the packaged ones")
    sp.add_argument("--open", action="store_true", help="start JupyterLab on the first notebook afterwards")
    common(sp)
    sp.set_defaults(run=cmd_course)
