"""The course site as a student reads it: built by ``build_site``, each page opened from disk in headless
Chromium with every request that is not a file of the site refused.

Each page must load without a console error, make no request off the disk, hold only links that open a
page of the site (and a place on it, for ``#fragment`` links), and draw every 3D view (a widget view whose
saved state holds a pythreejs Renderer) on a WebGL canvas with a scene on it, which changes when the
mouse drags across it (OrbitControls, running in the browser without a kernel).  A view whose controls
need Python carries the note that says so.

CI builds a part of the course (``SITE_NOTEBOOKS``: two notebooks with 3D views, their sliders and the
links into pages the part leaves out), a build of about a minute; ``SPSM_SITE_NOTEBOOKS=all`` builds and
checks the whole course (a few minutes), and ``SPSM_SITE_SHOTS=DIR`` keeps a screenshot of each turned view.
Needs Debian's ``chromium`` (or ``SPSM_CHROMIUM``) and Python ``playwright``, as ``tests/test_browser.py``.
"""

from __future__ import annotations

import io
import json
import os
import time
from pathlib import Path
from urllib.parse import unquote, urlsplit

import pytest
from bs4 import BeautifulSoup
from chromium import launched_chromium

from spsm.course.site import widgets as site_widgets

SITE_NOTEBOOKS = ["01", "07"]
CHROMIUM_FLAGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
DRAW_S = 60  # a limit, not a sleep: the scripts loaded and the views drawn

# Which kind of context the page itself created on each canvas (tests/test_browser.py does the same).
RECORD_CONTEXTS = """(() => {
  const original = HTMLCanvasElement.prototype.getContext;
  HTMLCanvasElement.prototype.getContext = function (type, ...rest) {
    const ctx = original.call(this, type, ...rest);
    if (ctx && !this.__spsmContext) this.__spsmContext = type;
    return ctx;
  };
})()"""
WEBGL_CANVASES = """() => Array.from(document.querySelectorAll('.jupyter-threejs canvas'))
  .filter(c => ['webgl', 'webgl2', 'experimental-webgl'].includes(c.__spsmContext) && c.width > 0).length"""


@pytest.fixture(scope="module")
def browser():
    yield from launched_chromium(CHROMIUM_FLAGS)


@pytest.fixture(scope="module")
def built(browser, tmp_path_factory):  # browser first: a skip builds nothing
    from spsm.course import build_site

    wanted = os.environ.get("SPSM_SITE_NOTEBOOKS", "")
    names = None if wanted == "all" else (wanted.split(",") if wanted else SITE_NOTEBOOKS)
    folder = tmp_path_factory.mktemp("site") / "course"
    result = build_site(folder, notebooks=names, progress=False)
    return folder, result


def _pages(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.glob("*.html"))


def _soup(path: Path) -> BeautifulSoup:
    return BeautifulSoup(path.read_text(encoding="utf-8"), "html.parser")


def expected_3d_views(soup) -> int:
    """The widget views of a page whose saved state holds a pythreejs Renderer, read from the page itself."""
    state = soup.find("script", type=site_widgets.STATE)
    if state is None:
        return 0
    models = json.loads(state.string)["state"]
    views = [json.loads(s.string) for s in soup.find_all("script", type=site_widgets.VIEW)]
    return sum(site_widgets.is_3d(models, site_widgets.reachable(models, [v["model_id"]])) for v in views)


def _colours(png: bytes) -> tuple[int, float]:
    """(number of colours, share of pixels unlike the most common one) of a screenshot."""
    from PIL import Image

    img = Image.open(io.BytesIO(png)).convert("RGB")
    colours = img.getcolors(maxcolors=img.width * img.height)
    return len(colours), 1 - max(c for c, _ in colours) / (img.width * img.height)


def _local(url: str) -> bool:
    """A file of the site, or data the page made itself (``blob:``, ``data:``): no network."""
    return url.startswith(("file://", "blob:", "data:"))


def _open(browser, path: Path):
    """A page of the site opened from disk, every request off the disk refused and recorded."""
    context = browser.new_context(viewport={"width": 1280, "height": 900})
    page = context.new_page()
    page.add_init_script(RECORD_CONTEXTS)
    page.spsm_errors, page.spsm_offline = [], []
    page.on("console", lambda m: page.spsm_errors.append(m.text[:300]) if m.type == "error" else None)
    page.on("pageerror", lambda e: page.spsm_errors.append(f"pageerror: {str(e)[:300]}"))

    # only what is not on the disk goes through the route (routing the site's own megabytes would slow them)
    page.on("request", lambda r: page.spsm_offline.append(r.url) if not _local(r.url) else None)
    page.route(lambda url: not _local(url), lambda r: r.abort())
    page.goto(path.as_uri(), wait_until="load")
    return context, page


def test_the_site_has_every_page_and_its_scripts(built):
    folder, result = built
    pages = _pages(folder)
    assert "index.html" in pages and "glossary.html" in pages
    assert len(pages) == len(result["pages"]) and (folder / ".spsm-site").is_file()
    for script in ("require.js", "embed-amd.js", "jupyter-threejs/index.js", "jupyter-threejs/three.js"):
        assert (folder / "static" / script).is_file(), script
    for name in pages:  # every script and style a page names is a file of the site
        soup = _soup(folder / name)
        for tag, attr in (("script", "src"), ("link", "href"), ("img", "src")):
            for el in soup.find_all(tag, **{attr: True}):
                ref = el[attr]
                assert not urlsplit(ref).scheme or ref.startswith("data:"), f"{name} loads {ref} from the web"
                assert ref.startswith("data:") or (folder / ref).is_file(), f"{name}: {ref} is not in the site"
    assert result["megabytes"] < 50


def test_every_link_opens_a_page_of_the_site(built):
    folder, _ = built
    ids = {name: {el["id"] for el in _soup(folder / name).find_all(id=True)} for name in _pages(folder)}
    broken = []
    for name in ids:
        for a in _soup(folder / name).find_all("a", href=True):
            parts = urlsplit(a["href"])
            if parts.scheme in ("http", "https", "mailto"):
                continue
            target = parts.path or name
            if target not in ids:
                broken.append(f"{name}: {a['href']} (no such page)")
            elif parts.fragment and not {parts.fragment, unquote(parts.fragment)} & ids[target]:
                # a browser looks the fragment up as written, then percent-decoded (nbconvert writes ids encoded)
                broken.append(f"{name}: {a['href']} (no such place on {target})")
    assert not broken, broken[:10]
    index = _soup(folder / "index.html")
    linked = {a["href"] for a in index.find_all("a", href=True)}
    assert {n for n in ids if n[:2].isdigit()} <= linked, "the index misses a notebook page"


def test_each_page_loads_offline_without_errors_and_its_3d_views_turn(built, browser):
    folder, _ = built
    shots = Path(os.environ["SPSM_SITE_SHOTS"]) if os.environ.get("SPSM_SITE_SHOTS") else None
    seen_3d = 0
    for name in _pages(folder):
        soup = _soup(folder / name)
        want = expected_3d_views(soup)
        context, page = _open(browser, folder / name)
        try:
            if soup.find("script", type=site_widgets.STATE) is not None:
                # the widget renderer replaces each view's script tag by a drawn widget
                page.wait_for_function(
                    "() => document.querySelectorAll('.widget-subarea').length >= "
                    f"{len(soup.find_all('script', type=site_widgets.VIEW))}",
                    timeout=DRAW_S * 1000,
                )
            if want:
                page.wait_for_function(f"() => ({WEBGL_CANVASES})() >= {want}", timeout=DRAW_S * 1000)
            canvases = page.locator(".jupyter-threejs canvas")
            assert canvases.count() >= want, f"{name}: {canvases.count()} canvases for {want} 3D views"
            for i in range(want):
                canvas = canvases.nth(i)
                canvas.scroll_into_view_if_needed()
                before = _poll(lambda c=canvas: _drawn(c), DRAW_S)
                assert before, f"{name}: 3D view {i} shows no drawn scene\n{page.spsm_errors}"
                box = canvas.bounding_box()
                x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
                page.mouse.move(x, y)
                page.mouse.down()
                for step in range(1, 11):
                    page.mouse.move(x + 8 * step, y + 2 * step)
                page.mouse.up()
                after = _poll(lambda c=canvas, b=before: (lambda png: png if png != b else None)(c.screenshot()))
                assert after, f"{name}: 3D view {i} looks the same after a drag across it"
                assert _colours(after)[0] >= 16, f"{name}: 3D view {i} is blank after a drag across it"
                if shots:
                    shots.mkdir(parents=True, exist_ok=True)
                    (shots / f"{Path(name).stem}-view{i}.png").write_bytes(after)
                seen_3d += 1
            notes = len(soup.select(".spsm-static-note"))
            assert page.locator(".spsm-static-note").count() == notes
            assert not page.spsm_offline, f"{name} asked the network for {page.spsm_offline[:5]}"
            assert not page.spsm_errors, f"{name}: console errors {page.spsm_errors[:5]}"
            assert page.locator(".jupyter-widgets-error-widget").count() == 0, f"{name}: a widget error view"
        finally:
            context.close()
    assert seen_3d >= 1


def _drawn(canvas) -> bytes | None:
    """A screenshot of the canvas once it shows a scene (many colours, not only the background), else None."""
    png = canvas.screenshot()
    colours, drawn = _colours(png)
    return png if colours >= 16 and drawn >= 0.01 else None


def _poll(check, limit_s: float = 10.0):
    deadline = time.monotonic() + limit_s
    while True:
        value = check()
        if value or time.monotonic() > deadline:
            return value
        time.sleep(0.2)
