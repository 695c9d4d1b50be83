"""`spsm course DIR`: the packaged notebooks copied out, never over a student's edits without --force."""

import json
import subprocess
import sys

from spsm.data.locate import packaged_notebooks


def course(*argv, cwd=None):
    return subprocess.run([sys.executable, "-m", "spsm", "course", *argv], capture_output=True, text=True, cwd=cwd)


def test_course_copies_the_notebooks_with_their_outputs_and_refuses_to_overwrite_edits(tmp_path):
    target = tmp_path / "course"
    out = course(str(target))
    assert out.returncode == 0, out.stderr
    assert f"jupyter lab {target / '00_tour.ipynb'}" in out.stdout
    packaged = sorted(p.name for p in packaged_notebooks().glob("*.ipynb"))
    assert sorted(p.name for p in target.glob("*.ipynb")) == packaged and len(packaged) == 10
    for name in packaged + ["glossary.md", "sanitize.cfg"]:
        assert (target / name).read_bytes() == (packaged_notebooks() / name).read_bytes()

    again = course(str(target), "--json")  # unchanged copies: nothing to refuse, nothing rewritten
    assert again.returncode == 0 and json.loads(again.stdout.strip().splitlines()[-1])["copied"] == 0

    edited = target / "03_where_to_attach.ipynb"
    edited.write_text(edited.read_text().replace("where", "WHERE", 1))
    refused = course(str(target))
    assert refused.returncode == 2 and "Traceback" not in refused.stderr
    assert f"{edited} differs from the packaged 03_where_to_attach.ipynb" in refused.stderr
    assert "--force" in refused.stderr and "WHERE" in edited.read_text()

    forced = course(str(target), "--force", "--json")
    assert forced.returncode == 0, forced.stderr
    assert json.loads(forced.stdout.strip().splitlines()[-1])["copied"] == 1
    assert edited.read_bytes() == (packaged_notebooks() / edited.name).read_bytes()


def test_course_goes_to_spsm_course_by_default(tmp_path):
    out = course(cwd=tmp_path)
    assert out.returncode == 0, out.stderr
    assert (tmp_path / "spsm-course" / "00_tour.ipynb").is_file()
    assert "jupyter lab spsm-course/00_tour.ipynb" in out.stdout


def test_course_refuses_a_file_as_its_folder(tmp_path):
    (tmp_path / "taken").write_text("x")
    out = course(str(tmp_path / "taken"))
    assert out.returncode == 2 and "is a file, not a folder" in out.stderr
