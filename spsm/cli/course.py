"""``spsm course [DIR]``: the notebooks out of the installed package, ready to open in JupyterLab;
``spsm course --html DIR``: the course as a static site to read in a browser without Python;
``spsm course --nbgrader DIR`` / ``--grade SUBMISSIONS_DIR``: the course as graded assignments, and a class graded."""

from __future__ import annotations

from ..errors import SpsmError
from .common import check_positive, common


def cmd_teach(args) -> dict:
    """``--nbgrader DIR`` writes the nbgrader course; ``--grade DIR`` grades a class and prints its table."""
    from .. import teach

    names = [n.strip() for n in args.notebooks.split(",") if n.strip()] if args.notebooks else None
    if args.nbgrader:
        result = teach.write_nbgrader_course(args.nbgrader, notebooks=names, force=args.force)
        return {k: (", ".join(v) if isinstance(v, list) else v) for k, v in result.items()}
    check_positive(timeout=args.timeout)
    result = teach.grade_submissions(args.grade, timeout=args.timeout or 600.0, progress=not args.quiet)
    if not args.json:
        print(teach.grade_table.table(result["rows"]))
    return {"grades": result["grades"], "rows": len(result["rows"]), "passed": sum(r["passed"] for r in result["rows"])}


def cmd_course(args) -> dict:
    """Copy the course into DIR (or build the site into ``--html DIR``); ``--open`` then opens it."""
    if sum(bool(x) for x in (args.html, args.nbgrader, args.grade)) > 1:
        raise SpsmError("--html, --nbgrader and --grade each make something else: give one of them.")
    if args.nbgrader or args.grade:
        return cmd_teach(args)
    if args.html:
        from ..course.site import build_site

        check_positive(jobs=args.jobs)
        names = [n for n in args.notebooks.split(",") if n.strip()] if args.notebooks else None
        result = build_site(args.html, notebooks=names, force=args.force, jobs=args.jobs, progress=not args.quiet)
        if args.open:
            import webbrowser
            from pathlib import Path

            webbrowser.open(Path(result["open"]).resolve().as_uri())
        return {k: (len(v) if isinstance(v, list) else v) for k, v in result.items()}

    from ..course.install import install_course

    result = install_course(args.dir, force=args.force)
    if args.open:
        import shlex
        import subprocess

        subprocess.run(shlex.split(result["open"]), check=False)
    return {k: (len(v) if isinstance(v, list) else v) for k, v in result.items()}


COURSE_DIR = "spsm-course"  # spsm.course.install.DEFAULT_DIR, named here so that --help loads no course module


def add_course(sub) -> None:
    sp = sub.add_parser(
        "course",
        help="copy the course notebooks (with their outputs) into DIR to run in JupyterLab, "
        "or build them as a static site (--html DIR)",
    )
    sp.add_argument("dir", nargs="?", default=COURSE_DIR, help=f"folder for the notebooks (default ./{COURSE_DIR})")
    sp.add_argument(
        "--html",
        metavar="DIR",
        help="execute the notebooks afresh and write the course as a static site in DIR (open DIR/index.html)",
    )
    sp.add_argument(
        "--nbgrader",
        metavar="DIR",
        help="write the course as an nbgrader course directory in DIR: one assignment per notebook with exercises, "
        "each exercise's answer a solution region and its check an autograded cell (needs no nbgrader to write)",
    )
    sp.add_argument(
        "--grade",
        metavar="SUBMISSIONS_DIR",
        help="run the checks of every exercise in each notebook under SUBMISSIONS_DIR/<student>/ (a fresh kernel "
        "each) and write SUBMISSIONS_DIR/grades.csv (no nbgrader needed)",
    )
    sp.add_argument(
        "--timeout",
        type=float,
        default=None,
        metavar="SECONDS",
        help="with --grade: seconds a cell may run (default: 600)",
    )
    sp.add_argument(
        "--notebooks", metavar="LIST", help="with --html or --nbgrader: only these notebooks, e.g. 01,07 (default: all)"
    )
    sp.add_argument("--jobs", type=int, default=None, help="with --html: kernels run side by side (default: 2)")
    sp.add_argument(
        "--force",
        action="store_true",
        help="overwrite notebooks that differ from the packaged ones (--html: replace a DIR that holds no site; "
        "--nbgrader: rewrite an existing course's nbgrader_config.py and source/)",
    )
    sp.add_argument(
        "--open", action="store_true", help="start JupyterLab on the first notebook afterwards (--html: the browser)"
    )
    common(sp)
    sp.set_defaults(run=cmd_course)
