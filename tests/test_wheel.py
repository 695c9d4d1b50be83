"""The built wheel on its own: installed into a scratch venv without the source tree, run from an empty folder.

The wheel is built without build isolation and installed without dependencies; the scratch venv gets
this venv's packages (torch, numpy, ...) through a .pth file that lists this venv's site-packages.
A path line in a .pth does not run that directory's own .pth files, so an editable install of spsm
here stays invisible there: the scratch venv imports spsm from the wheel or not at all.
"""

import json
import os
import shutil
import site
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK = "04_what_to_attach.ipynb"  # one short notebook in CI; SPSM_WHEEL_NOTEBOOKS=all runs the whole course
SOURCES = ("pyproject.toml", "README.md", "spsm", "toy_data", "notebooks", "benchmarks/results")


def _copy_sources(to: Path) -> Path:
    """What pyproject.toml packages, copied, so building leaves no build/ or egg-info in the repository."""
    for name in SOURCES:
        src, dst = ROOT / name, to / name
        if src.is_dir():
            shutil.copytree(src, dst, ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"))
        else:
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst)
    return to


@pytest.fixture(scope="module")
def scratch(tmp_path_factory):
    """(the scratch venv's bin folder, an environment without the source tree, an empty working folder)."""
    work = tmp_path_factory.mktemp("wheel")
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "SPSM_DATA")}
    source = _copy_sources(work / "source")
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "--no-index",
            "-q",
            "-w",
            str(work / "dist"),
            str(source),
        ],
        check=True,
        capture_output=True,
        env=env,
    )
    wheel = next((work / "dist").glob("spsm-*.whl"))
    venv = work / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--without-pip", str(venv)], check=True, env=env)
    py = venv / "bin" / "python"
    # --force-reinstall: pip must not settle for an spsm it can see elsewhere (an editable install's metadata)
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "--python",
            str(py),
            "install",
            "--no-deps",
            "--no-index",
            "--force-reinstall",
            "-q",
            str(wheel),
        ],
        check=True,
        capture_output=True,
        env=env,
    )
    target = Path(
        subprocess.run(
            [str(py), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
            check=True,
            capture_output=True,
            text=True,
            env=env,
        ).stdout.strip()
    )
    assert (target / "spsm" / "toy_data" / "chair.npz").is_file()
    ours = [sysconfig.get_paths()["purelib"], *site.getsitepackages()]
    (target / "_test_dependencies.pth").write_text("\n".join(dict.fromkeys(ours)) + "\n")
    empty = work / "empty"
    empty.mkdir()
    return venv / "bin", env, empty, wheel


def _run(scratch, *argv):
    bin_, env, empty, _ = scratch
    out = subprocess.run([str(bin_ / argv[0]), *argv[1:]], capture_output=True, text=True, cwd=empty, env=env)
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_the_installed_package_is_the_wheel_and_finds_its_toy_data(scratch):
    out = _run(scratch, "python", "-c", "import spsm; print(spsm.__file__); print(len(spsm.load_toy('chair')))")
    where, count = out.split()
    assert Path(where).is_relative_to(scratch[0].parent) and not Path(where).is_relative_to(ROOT)
    assert int(count) > 0
    assert scratch[3].stat().st_size < 60_000_000  # the README states the wheel's size


def test_demo_and_eval_modules_run_from_the_wheel(scratch):
    demo = json.loads(
        _run(scratch, "spsm", "demo", "--category", "table", "--per-category", "1", "--json", "--quiet").splitlines()[
            -1
        ]
    )
    assert demo["record"]["shapes"] == 1 and (scratch[2] / "out" / "demo" / "gallery.png").is_file()
    evaluated = json.loads(
        _run(scratch, "spsm", "eval-modules", "--category", "lamp", "--json", "--quiet").splitlines()[-1]
    )
    assert evaluated["checkpoints"] == "shipped"
    assert Path(evaluated["checkpoint"]).is_relative_to(scratch[0].parent)
    assert 0 <= evaluated["edge_acc"] <= 100


def test_the_course_from_the_wheel_passes_nbval(scratch):
    course = scratch[2] / "course"
    assert f"jupyter lab {course / '00_tour.ipynb'}" in _run(scratch, "spsm", "course", str(course))
    _run(
        scratch,
        "python",
        "-m",
        "pytest",
        "-q",
        "-c",
        os.devnull,
        "--rootdir",
        str(course),
        "-p",
        "no:cacheprovider",
        "--nbval",
        "--nbval-current-env",
        "--nbval-sanitize-with",
        str(course / "sanitize.cfg"),
        *(
            sorted(str(p) for p in course.glob("*.ipynb"))
            if os.environ.get("SPSM_WHEEL_NOTEBOOKS") == "all"
            else [str(course / NOTEBOOK)]
        ),
    )
