"""The course site's pieces, without building it: links, math, widget state, the index, the vendored
scripts and the folder it is written to.  ``tests/test_site_browser.py`` builds a site and reads it in Chromium."""

from __future__ import annotations

import lzma
import re
from pathlib import Path

import nbformat
import pytest
from bs4 import BeautifulSoup

from spsm.course.site import build as site
from spsm.course.site import index as site_index
from spsm.course.site import widgets as site_widgets
from spsm.course.site.assets import HTML_MANAGER, REQUIREJS, write_assets
from spsm.course.site.links import rewrite_links, site_href
from spsm.course.site.mathml import tex_to_mathml
from spsm.course.site.render import FILES, VENDOR
from spsm.errors import SpsmError, UnknownNameError

ROOT = Path(__file__).resolve().parents[1]
PAGES = {"00_tour.html", "01_toy_data_and_slots.html", "glossary.html", "index.html"}


@pytest.mark.parametrize(
    "href, expected",
    [
        ("01_toy_data_and_slots.ipynb", "01_toy_data_and_slots.html"),
        ("00_tour.ipynb#A-heading", "00_tour.html#A-heading"),
        ("glossary.md#tau", "glossary.html#tau"),
        ("glossary.md", "glossary.html"),
        ("#Summary", "#Summary"),
        ("https://github.com/brownvc/spsm", "https://github.com/brownvc/spsm"),
        ("02_gnn_encoder.ipynb", None),  # a notebook this site leaves out
        ("../docs/results.md#table-1", None),  # a file of the repository, not of the course
        ("index.html", "index.html"),
    ],
)
def test_links_point_at_the_sites_pages(href, expected):
    assert site_href(href, PAGES) == expected


def test_a_link_the_site_cannot_follow_keeps_its_text_and_names_the_file():
    soup = BeautifulSoup(
        '<p>see <a href="../docs/results.md#assembly">the results</a> and <a href="00_tour.ipynb">00</a></p>',
        "html.parser",
    )
    assert rewrite_links(soup, PAGES) == 1
    span = soup.find("span", class_="spsm-elsewhere")
    assert span.text == "the results" and "docs/results.md" in span["title"]
    assert soup.find("a")["href"] == "00_tour.html"


def test_math_is_mathml_and_unknown_latex_stays_readable():
    inline = tex_to_mathml(r"\tau = \theta\, r")
    assert inline.startswith("<math") and 'display="inline"' in inline and "&#x003C4;" in inline  # τ
    assert 'display="block"' in tex_to_mathml(r"\sum_i x_i", display=True)
    odd = tex_to_mathml(r"\begin{nonsense")
    assert "<math" not in odd and "nonsense" in odd


def test_every_formula_of_the_course_becomes_mathml():
    """The notebooks' $...$ and $$...$$, as nbconvert's markdown parser hands them over, all convert."""
    from spsm.course.site.render import exporter

    html = exporter()
    failed = []
    for path in sorted((ROOT / "notebooks").glob("*.ipynb")):
        for cell in nbformat.read(path, as_version=4).cells:
            if cell.cell_type == "markdown" and "$" in cell.source:
                out = html.markdown2html({"cell": cell}, cell.source)
                failed += [f"{path.name}: {m}" for m in re.findall(r'<code class="spsm-tex">(.*?)</code>', out)]
                assert "<math" in out, f"{path.name}: no formula became MathML in {cell.source[:80]!r}"
    assert not failed, failed[:5]


def _model(name, module="@jupyter-widgets/controls", **state):
    return {"model_name": name, "model_module": module, "model_module_version": "2.0.0", "state": state}


def _notebook(models, views):
    nb = nbformat.v4.new_notebook()
    nb.cells = [
        nbformat.v4.new_code_cell(
            "view",
            outputs=[
                nbformat.v4.new_output(
                    "display_data", data={site_widgets.VIEW: {"model_id": v, "version_major": 2}, "text/plain": "V"}
                )
            ],
        )
        for v in views
    ]
    nb.metadata["widgets"] = {site_widgets.STATE: {"version_major": 2, "version_minor": 0, "state": models}}
    return nb


def test_controls_that_need_python_are_greyed_out_and_noted_and_unshown_widgets_dropped():
    models = {
        "box": _model("VBoxModel", children=["IPY_MODEL_slider", "IPY_MODEL_renderer", "IPY_MODEL_linked"]),
        "slider": _model("FloatSliderModel", description="explode", disabled=False, value=0.0),
        "linked": _model("IntSliderModel", description="step", disabled=False),
        "other": _model("IntSliderModel", disabled=False),
        "link": _model("LinkModel", source=["IPY_MODEL_linked", "value"], target=["IPY_MODEL_other", "value"]),
        "renderer": _model("RendererModel", module="jupyter-threejs", scene="IPY_MODEL_scene"),
        "scene": _model("SceneModel", module="jupyter-threejs"),
        "bar": _model("FloatProgressModel", value=1.0),
        "lost": _model("ButtonModel", disabled=False),  # alive in the kernel, displayed nowhere
    }
    nb = _notebook(models, ["box", "bar"])
    counts = site_widgets.prepare(nb)
    kept = nb.metadata["widgets"][site_widgets.STATE]["state"]
    assert counts == {"views": 2, "views_3d": 1, "notes": 1, "models": 8, "models_saved": 9}
    assert "lost" not in kept and {"scene", "link", "other"} <= set(kept)
    assert kept["slider"]["state"]["disabled"] is True
    assert kept["linked"]["state"]["disabled"] is False  # a jslink moves it in the browser
    note = nb.cells[0].outputs[1]["data"]["text/html"]
    assert "(explode)" in note and "step" not in note and "Drag the view" in note
    assert len(nb.cells[1].outputs) == 1  # a progress bar has nothing to note


def test_a_notebook_without_widget_state_is_left_without_it():
    nb = nbformat.v4.new_notebook()
    assert site_widgets.prepare(nb)["views"] == 0 and "widgets" not in nb.metadata


def test_the_index_is_the_readmes_start_here_table():
    table = site_index.start_here((ROOT / "README.md").read_text())
    stems = sorted(p.stem for p in (ROOT / "notebooks").glob("[0-9][0-9]_*.ipynb"))
    assert sorted(table) == stems
    assert table["01_toy_data_and_slots"]["paper"].startswith("Sec. 4.1")
    assert all(float(row["min"]) > 0 for row in table.values())
    nb = site_index.index_notebook([(s, s.upper()) for s in stems], table, "today")
    text = nb.cells[0].source
    for stem in stems:
        assert f"]({stem}.html)" in text
    assert "| notebook | what you learn | paper | min |" in text and "glossary.html" in text


def test_the_readme_is_found_in_the_clone():
    assert site_index.START_HERE in site_index.readme_text()


def test_notebooks_are_chosen_by_number_or_name_in_course_order():
    available = sorted((ROOT / "notebooks").glob("*.ipynb"))
    assert [p.stem for p in site.choose(["07", "01_toy_data_and_slots"], available)] == [
        "01_toy_data_and_slots",
        "07_assembly_optimizer",
    ]
    with pytest.raises(UnknownNameError, match="no course notebook '42'"):
        site.choose(["42"], available)


def test_the_vendored_scripts_carry_their_versions_and_the_installed_widget_protocol(tmp_path):
    import ipywidgets._version as widgets

    embed = lzma.decompress((VENDOR / "embed-amd.js.xz").read_bytes()).decode()
    assert f'"{HTML_MANAGER}"' in embed
    assert 'define("@jupyter-widgets/controls"' in embed and 'define("@jupyter-widgets/base"' in embed
    # the model versions the Python side writes into the state, which this renderer registers
    assert f'"{widgets.__jupyter_widgets_controls_version__}"' in embed
    assert f"RequireJS {REQUIREJS}" in (VENDOR / "require.js").read_text()
    written = write_assets(tmp_path / "static")
    names = {p.relative_to(tmp_path / "static").as_posix() for p in written}
    assert {"require.js", "embed-amd.js", "jupyter-threejs/index.js", "jupyter-threejs/three.js", "lab.css"} <= names
    # pythreejs's AMD module, which the page's require.config names jupyter-threejs
    assert (
        'define(["module","three","@jupyter-widgets/base"]'
        in (tmp_path / "static/jupyter-threejs/index.js").read_text()
    )


def test_a_folder_that_is_not_a_site_is_refused_before_anything_runs(tmp_path):
    target = tmp_path / "mine"
    target.mkdir()
    (target / "notes.txt").write_text("mine")
    with pytest.raises(site.SiteExists, match="holds no spsm course site"):
        site.build_site(target, notebooks=["00"], progress=False)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mine"]
    (tmp_path / "file").write_text("x")
    with pytest.raises(SpsmError, match="it is a file"):
        site.build_site(tmp_path / "file", progress=False)


def test_a_failed_build_leaves_no_half_written_site(tmp_path, monkeypatch):
    from spsm.course.site import execute as site_execute

    def fail(paths, jobs, progress=True):
        raise site_execute.NotebookFailed("00_tour.ipynb raised while it was executed for the site: boom")

    monkeypatch.setattr(site_execute, "execute_all", fail)
    with pytest.raises(site_execute.NotebookFailed, match="boom"):
        site.build_site(tmp_path / "site", notebooks=["00"], progress=False)
    assert list(tmp_path.iterdir()) == []


def test_the_page_template_loads_nothing_from_the_web():
    template = (FILES / "page.html.j2").read_text()
    assert "http" not in template
    for block in ("html_head_js_mathjax", "html_head_js_mermaidjs", "html_head_js_requirejs", "notebook_css"):
        assert f"block {block}" in template


@pytest.mark.parametrize(
    "args, message",
    [
        (["--notebooks", "42"], "no course notebook '42'"),
        (["--jobs", "0"], "--jobs must be a positive number"),
    ],
)
def test_the_command_line_answers_bad_input_with_one_sentence(tmp_path, capsys, args, message):
    from spsm.cli import main

    assert main(["course", "--html", str(tmp_path / "site"), *args]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and not (tmp_path / "site").exists()


def test_the_wheel_carries_every_site_file():
    import tomllib
    from fnmatch import fnmatch

    globs = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["package-data"][
        "spsm.course.site"
    ]
    for path in [*FILES.iterdir(), *VENDOR.iterdir()]:
        name = path.relative_to(FILES.parent).as_posix()
        assert any(fnmatch(name, g) for g in globs), f"pyproject.toml's package-data leaves out spsm/course/site/{name}"
