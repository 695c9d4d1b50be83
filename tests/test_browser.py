"""The notebooks as a person meets them: JupyterLab in headless Chromium, Run All Cells, a live 3D view.

nbval checks what the kernel prints; this checks what the browser shows.  A module fixture starts
JupyterLab on loopback (free port, no token, every Jupyter/IPython directory in a temp folder),
copies the notebooks there with their outputs stripped (the committed files are never opened, so
autosave cannot write into the repo), opens each in its own headless Chromium page and starts
JupyterLab's own command ``notebook:run-all-cells`` (what Run > Run All Cells calls) in all of them
at once, through the application object the lab exposes to the page (``expose_app_in_browser``):
commands and their ids are JupyterLab's API and stay put across 4.x releases, while the menus'
markup does not (4.7 gives "Run All Cells" the ARIA role ``menuitemcheckbox``).  Every wait is a
wait for a state (the kernel idle, the command's promise settled, a drawn canvas), never a fixed
sleep.  Each test then waits for its notebook and asserts:
every code cell ran without an error output, the pythreejs view has a canvas on which the page
itself created a WebGL context, that canvas shows a drawn scene (not one flat colour), and no
widget error text is on the page.  Console errors are collected for failure messages only: the
widget stack logs harmless ones (version notices, a pythreejs "nestedDiff" TypeError).

The widgets that recompute (``EXPLORERS``: theta in 01, the rule constants in 06, the scale prior in 07)
are then driven as a person drives them: the slider's handle gets a key press (End: its largest value),
and the test waits for the kernel's answer on the page: the readout under the slider names the new
value, and the 3D canvas (01, 07) or the figure (06) is no longer what it was.

Needs Debian's ``chromium`` on PATH (``.ci/run`` installs it when missing; ``SPSM_CHROMIUM`` may name
another binary) and Python ``playwright`` (the test extra), which drives that binary: its own browser
download is not used.  Without them the tests skip and say why.
"""

from __future__ import annotations

import io
import json
import os
import re
import signal
import socket
import subprocess
import sys
import time
import urllib.request
import uuid
from pathlib import Path

import nbformat
import pytest
from chromium import launched_chromium

try:
    from playwright.sync_api import TimeoutError as PlaywrightTimeout
except ImportError:  # the browser fixture skips and says why
    PlaywrightTimeout = None

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = [
    "00_tour.ipynb",
    "01_toy_data_and_slots.ipynb",
    "06_generation_and_outliers.ipynb",
    "07_assembly_optimizer.ipynb",
]
# the tour has no 3D widget: it is opened as the README's course line opens it and must Run All cleanly
WIDGET_NOTEBOOKS = {"01_toy_data_and_slots.ipynb", "06_generation_and_outliers.ipynb", "07_assembly_optimizer.ipynb"}
# The widgets that recompute: notebook -> (its slider's description, the key pressed on the handle, what the
# readout says once the kernel has answered, what else must change: "canvas" (3D) or "figure" (matplotlib))
EXPLORERS = {
    "01_toy_data_and_slots.ipynb": ("theta", "End", "theta = 0.300", "canvas"),
    "06_generation_and_outliers.ipynb": ("NLL margin", "End", "margin 300,", "figure"),
    "07_assembly_optimizer.ipynb": ("scale prior", "End", "scale prior weight 1000,", "canvas"),
}
WIDGET_ERRORS = ["Error displaying widget", "Click to show javascript error"]
CHROMIUM_FLAGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]
# Limits, not sleeps: each wait ends as soon as its state is reached.  Measured with a CPU burner on the
# second core (both notebooks side by side): server ~SERVER_S s, kernels idle ~READY_S s, Run All ~RUN s;
# each limit is several times that.
SERVER_START_S = 120
PAGE_READY_S = 180
RUN_S = 900  # one notebook's Run All, counted from the test's start
VIEW_S = 60  # the widget view drawn, after its cell has finished
RECOMPUTE_S = 240  # a recomputing widget's answer (07 re-runs the optimizer: seconds alone, minutes beside 3 kernels)

# Remember which kind of context the page itself first created on each canvas, so the check below
# reads it without creating one (getContext on a bare canvas would make a fresh, empty context).
RECORD_CONTEXTS = """(() => {
  const original = HTMLCanvasElement.prototype.getContext;
  HTMLCanvasElement.prototype.getContext = function (type, ...rest) {
    const ctx = original.call(this, type, ...rest);
    if (ctx && !this.__spsmContext) this.__spsmContext = type;
    return ctx;
  };
})()"""

# Every code cell's execution count and error outputs, read from the notebook's model (JupyterLab's API).
CELL_STATE = r"""() => {
  const panel = window.jupyterapp.shell.currentWidget;
  const cells = panel.content.widgets.filter(c => c.model.type === 'code');
  const prompts = cells.map(c => c.model.executionCount === null ? '[ ]:' : `[${c.model.executionCount}]:`);
  const errors = cells.flatMap(c => c.model.outputs.toJSON())
    .filter(o => o.output_type === 'error')
    .map(o => `${o.ename}: ${o.evalue}\n` + (o.traceback || []).join('\n').replace(/\x1b\[[0-9;]*m/g, '').slice(-2000));
  return {prompts, errors};
}"""

WEBGL_CANVASES = """() => Array.from(document.querySelectorAll('.jp-Notebook .jp-OutputArea .jupyter-threejs canvas'))
  .map((c, i) => {
    const type = c.__spsmContext || null;
    const webgl = type === 'webgl' || type === 'webgl2' || type === 'experimental-webgl';
    const gl = webgl ? c.getContext(type) : null;
    return {index: i, type, width: c.width, height: c.height, lost: gl ? gl.isContextLost() : null};
  })"""

# The page's current widget is this notebook and its kernel is connected and idle (read from the
# application's shell and session context, not from the status bar's text).
KERNEL_IDLE = """name => {
  const app = window.jupyterapp;
  const panel = app && app.shell.currentWidget;
  if (!panel || !panel.context || panel.context.path !== name || !panel.sessionContext) return false;
  const kernel = panel.sessionContext.session && panel.sessionContext.session.kernel;
  return panel.sessionContext.isReady && !!kernel && kernel.connectionStatus === 'connected'
    && kernel.status === 'idle';
}"""

# Run All through JupyterLab's command registry; its promise settles when the last cell has run (true)
# or the run stopped at an error (false).  The outcome lands on window for the waits below.
RUN_ALL = """() => {
  const app = window.jupyterapp;
  if (!app.commands.hasCommand('notebook:run-all-cells')) return 'JupyterLab has no command notebook:run-all-cells';
  if (!app.commands.isEnabled('notebook:run-all-cells')) return 'notebook:run-all-cells is disabled';
  window.__spsmRun = null;
  app.commands.execute('notebook:run-all-cells').then(
    ok => { window.__spsmRun = {settled: true, ok: ok !== false}; },
    err => { window.__spsmRun = {settled: true, ok: false, error: String(err)}; });
  return '';
}"""
RUN_SETTLED = "() => !!(window.__spsmRun && window.__spsmRun.settled)"

HAS_WEBGL_CANVAS = """() => Array.from(document.querySelectorAll('.jp-Notebook .jp-OutputArea .jupyter-threejs canvas'))
  .some(c => ['webgl', 'webgl2', 'experimental-webgl'].includes(c.__spsmContext))"""


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _children(pid: int) -> list[int]:
    """Direct children of pid (the kernels a lab server started), read from /proc."""
    kids = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            kids.append(int(stat.parent.name))
    return kids


def _tail(path: Path, n: int = 40) -> str:
    try:
        return "\n".join(path.read_text(errors="replace").splitlines()[-n:])
    except OSError:
        return ""


def _fresh_copy(src: Path, dst: Path) -> None:
    """The notebook without outputs, counts or saved widget state: only what this run produces is checked."""
    nb = nbformat.read(src, as_version=4)
    nb.metadata.pop("widgets", None)
    for cell in nb.cells:
        if cell.cell_type == "code":
            cell.outputs = []
            cell.execution_count = None
    nbformat.write(nb, dst)


def _write_config(home: Path) -> dict:
    """Fresh Jupyter/IPython directories, and a lab that makes no request off this machine."""
    dirs = {
        "IPYTHONDIR": home / "ipython",
        "JUPYTER_CONFIG_DIR": home / "config",
        "JUPYTER_DATA_DIR": home / "data",
        "JUPYTER_RUNTIME_DIR": home / "runtime",
        "JUPYTERLAB_SETTINGS_DIR": home / "config/lab/user-settings",
        "JUPYTERLAB_WORKSPACES_DIR": home / "config/lab/workspaces",
    }
    for d in dirs.values():
        d.mkdir(parents=True, exist_ok=True)
    (dirs["JUPYTER_CONFIG_DIR"] / "jupyter_server_config.json").write_text(
        json.dumps(
            {
                "LabApp": {
                    "news_url": None,
                    "check_for_updates_class": "jupyterlab.NeverCheckForUpdate",
                    "extension_manager": "readonly",
                }
            }
        )
    )
    settings = dirs["JUPYTERLAB_SETTINGS_DIR"] / "@jupyterlab/apputils-extension/notification.jupyterlab-settings"
    settings.parent.mkdir(parents=True)
    settings.write_text(json.dumps({"fetchNews": "false", "checkForUpdates": False}))
    return {k: str(v) for k, v in dirs.items()}


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    """A JupyterLab server on 127.0.0.1 serving a temp copy of the notebooks; stopped afterwards, also on failure."""
    home = tmp_path_factory.mktemp("lab")
    work = home / "notebooks"
    work.mkdir()
    for name in NOTEBOOKS:
        _fresh_copy(ROOT / "notebooks" / name, work / name)
    env = dict(os.environ, **_write_config(home), PYTHONUNBUFFERED="1")
    env.pop("JUPYTER_PATH", None)
    port = _free_port()
    log_path = home / "lab.log"
    cmd = [
        sys.executable,
        "-m",
        "jupyterlab",
        "--no-browser",
        "--ip",
        "127.0.0.1",
        "--port",
        str(port),
        "--ServerApp.port_retries=0",
        "--ServerApp.token=",
        "--ServerApp.password=",
        "--allow-root",
        "--LabApp.expose_app_in_browser=True",
        f"--ServerApp.root_dir={work}",
    ]
    with open(log_path, "wb") as log:
        server = subprocess.Popen(
            cmd, cwd=work, env=env, stdout=log, stderr=subprocess.STDOUT, stdin=subprocess.DEVNULL
        )
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + SERVER_START_S
        while True:
            if server.poll() is not None:
                raise RuntimeError(f"jupyter lab exited with {server.returncode}:\n{_tail(log_path)}")
            try:
                with urllib.request.urlopen(f"{url}/api/status", timeout=2) as r:
                    if r.status == 200:
                        break
            except OSError:
                pass
            if time.monotonic() > deadline:
                raise RuntimeError(f"jupyter lab did not answer on {url} within {SERVER_START_S} s:\n{_tail(log_path)}")
            time.sleep(0.25)
        yield {"url": url, "log": log_path, "work": work}
    finally:
        kids = _children(server.pid)
        if server.poll() is None:
            server.send_signal(signal.SIGTERM)  # the server shuts its kernels down, then exits
            try:
                server.wait(30)
            except subprocess.TimeoutExpired:
                server.kill()
                server.wait(10)
        for pid in kids:  # only if the server could not stop them itself
            try:
                os.kill(pid, signal.SIGKILL)
            except (ProcessLookupError, PermissionError):
                pass


@pytest.fixture(scope="module")
def browser():
    yield from launched_chromium(CHROMIUM_FLAGS)


@pytest.fixture(scope="module")
def running(browser, lab):  # browser first: a skip starts no server
    """Every notebook open in its own page, Run All Cells started in all: they run side by side."""
    pages, contexts = {}, []
    try:
        for name in NOTEBOOKS:  # load all pages first: their kernels start side by side
            context = browser.new_context(viewport={"width": 1400, "height": 1000})
            contexts.append(context)
            page = context.new_page()
            page.add_init_script(RECORD_CONTEXTS)
            page.spsm_console = []
            page.on(
                "console",
                lambda m, log=page.spsm_console: (
                    log.append(f"{m.type}: {m.text[:300]}") if m.type in ("error", "warning") else None
                ),
            )
            page.on("pageerror", lambda e, log=page.spsm_console: log.append(f"pageerror: {str(e)[:300]}"))
            # A fresh workspace name each time, so no tab of an earlier session reopens.
            page.goto(f"{lab['url']}/lab/workspaces/spsm-{uuid.uuid4().hex[:12]}/tree/{name}")
            pages[name] = page
        for name, page in pages.items():
            try:
                page.wait_for_function(KERNEL_IDLE, arg=name, timeout=PAGE_READY_S * 1000, polling=250)
                ready = True
            except PlaywrightTimeout:
                ready = False
            if not ready:
                pytest.fail(
                    f"{name}: its kernel was not idle in the status bar within {PAGE_READY_S} s\n"
                    f"console:\n{_console(page)}\nlab log:\n{_tail(lab['log'])}"
                )
            if page.locator(".jp-Dialog").count():
                pytest.fail(
                    f"{name}: a dialog is open before Run All: {page.locator('.jp-Dialog').first.text_content()}"
                )
            problem = page.evaluate(RUN_ALL)
            if problem:
                pytest.fail(f"{name}: cannot start Run All: {problem}")
        yield pages
    finally:
        for context in contexts:
            context.close()


def _console(page) -> str:
    return "\n".join(page.spsm_console[-25:]) or "(none)"


def _output_text(page) -> str:
    return "\n".join(page.locator(".jp-Notebook .jp-OutputArea").all_text_contents())


def _wait_for_all_cells(page, lab, name: str) -> list[str]:
    """Wait for Run All's promise, then read every prompt: all numbered, none with an error output."""
    try:
        page.wait_for_function(RUN_SETTLED, timeout=RUN_S * 1000, polling=500)
    except PlaywrightTimeout:
        state = page.evaluate(CELL_STATE)
        pytest.fail(
            f"{name}: Run All did not finish within {RUN_S} s; prompts {state['prompts']}\n"
            f"console:\n{_console(page)}\nlab log:\n{_tail(lab['log'])}"
        )
    outcome = page.evaluate("() => window.__spsmRun")
    state = page.evaluate(CELL_STATE)
    if state["errors"]:
        pytest.fail(f"{name}: a cell raised in the browser:\n{state['errors'][0]}")
    if page.locator(".jp-Dialog").count():
        pytest.fail(f"{name}: Run All Cells stopped at a dialog: {page.locator('.jp-Dialog').first.text_content()}")
    prompts = state["prompts"]
    if not outcome["ok"] or not all(re.fullmatch(r"\[\d+\]:", p) for p in prompts):
        pytest.fail(
            f"{name}: Run All Cells stopped before the end ({outcome}); prompts {prompts}\n"
            f"console:\n{_console(page)}\nlab log:\n{_tail(lab['log'])}"
        )
    return prompts


def _distinct_colours(png: bytes) -> tuple[int, float]:
    """(number of colours, share of pixels unlike the most common one) of a screenshot."""
    from PIL import Image

    img = Image.open(io.BytesIO(png)).convert("RGB")
    colours = img.getcolors(maxcolors=img.width * img.height)
    top = max(count for count, _ in colours)
    return len(colours), 1 - top / (img.width * img.height)


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_runs_all_in_jupyterlab_and_shows_its_views(running, lab, name):
    page = running[name]
    prompts = _wait_for_all_cells(page, lab, name)
    # counted in the committed notebook: the lab's copy may be mid-autosave (briefly empty) right now
    code_cells = sum(c.cell_type == "code" for c in nbformat.read(ROOT / "notebooks" / name, as_version=4).cells)
    assert len(prompts) == code_cells, f"{name}: {len(prompts)} prompts on the page for {code_cells} code cells"
    if name not in WIDGET_NOTEBOOKS:
        assert page.locator(".jp-Notebook .jp-OutputArea-output img").count() > 0, f"{name}: no picture on the page"
        return

    try:
        page.wait_for_function(HAS_WEBGL_CANVAS, timeout=VIEW_S * 1000, polling=250)
        found = True
    except PlaywrightTimeout:
        found = False
    if not found:
        canvases = page.evaluate(WEBGL_CANVASES)
        shown = [m for m in WIDGET_ERRORS if m in _output_text(page)]
        pytest.fail(
            f"{name}: no pythreejs canvas with a WebGL context after {VIEW_S} s; canvases {canvases}; "
            f"widget errors on the page: {shown or 'none'}\nconsole:\n{_console(page)}"
        )
    canvases = [c for c in page.evaluate(WEBGL_CANVASES) if c["type"] in ("webgl", "webgl2", "experimental-webgl")]
    assert canvases and all(not c["lost"] and c["width"] > 0 and c["height"] > 0 for c in canvases), canvases

    # The scene was drawn: the canvas as composited on screen has many colours, not just the background.
    canvas = page.locator(".jp-Notebook .jp-OutputArea .jupyter-threejs canvas").nth(canvases[0]["index"])
    canvas.scroll_into_view_if_needed()
    deadline = time.monotonic() + VIEW_S  # the first frames may still be coming
    while True:
        colours, drawn = _distinct_colours(canvas.screenshot())
        if (colours >= 16 and drawn >= 0.01) or time.monotonic() > deadline:
            break
    assert colours >= 16 and drawn >= 0.01, (
        f"{name}: the WebGL canvas looks blank ({colours} colours, {drawn:.1%} drawn)"
    )

    text = _output_text(page)
    for message in WIDGET_ERRORS:
        assert message not in text, f"{name}: {message!r} on the page\nconsole:\n{_console(page)}"
    assert page.locator(".jp-Notebook .jupyter-widgets-error-widget").count() == 0, f"{name}: a widget error view"


def _poll(check, limit_s: float, interval_s: float = 0.25):
    """``check()`` until it returns something truthy or ``limit_s`` has passed; its last value."""
    deadline = time.monotonic() + limit_s
    while True:
        value = check()
        if value or time.monotonic() > deadline:
            return value
        time.sleep(interval_s)


def _drawn(canvas) -> bytes | None:
    """A screenshot of the canvas once it shows a drawn scene, else None."""
    png = canvas.screenshot()
    colours, drawn = _distinct_colours(png)
    return png if colours >= 16 and drawn >= 0.01 else None


@pytest.mark.parametrize("name", sorted(EXPLORERS))
def test_a_recomputing_widget_answers_when_its_slider_moves(running, lab, name):
    label, key, expected, other = EXPLORERS[name]
    page = running[name]
    _wait_for_all_cells(page, lab, name)
    # inner locators of ``has`` are matched inside the outer element: relative selectors only
    labelled = page.locator(".widget-slider").filter(
        has=page.locator(".widget-label", has_text=re.compile(f"^{re.escape(label)}$"))
    )
    output = page.locator(".jp-Notebook .jp-OutputArea-output").filter(has=labelled)
    slider = output.locator(labelled)
    assert output.count() == 1 and slider.count() == 1, f"{name}: {slider.count()} sliders labelled {label!r}"
    readout = output.locator(".spsm-readout").first
    readout.wait_for(state="visible", timeout=VIEW_S * 1000)
    before = readout.inner_text()
    assert expected not in before, f"{name}: the readout already says {expected!r}"
    if other == "canvas":
        canvas = output.locator(".jupyter-threejs canvas").first
        canvas.scroll_into_view_if_needed()
        picture = _poll(lambda: _drawn(canvas), VIEW_S)
        assert picture, f"{name}: the widget's canvas shows no drawn scene\nconsole:\n{_console(page)}"
    else:
        figure = output.locator("img").first
        figure.wait_for(state="visible", timeout=VIEW_S * 1000)
        picture = figure.get_attribute("src")

    handle = slider.locator(".noUi-handle").first
    value = handle.get_attribute("aria-valuenow")
    handle.scroll_into_view_if_needed()
    handle.press(key)
    moved = _poll(lambda: handle.get_attribute("aria-valuenow") != value, VIEW_S)
    assert moved, f"{name}: the {label!r} slider stayed at {value} after {key}"
    answered = _poll(lambda: expected in readout.inner_text(), RECOMPUTE_S)
    assert answered, (
        f"{name}: after {key} on {label!r} the readout never said {expected!r}; it says {readout.inner_text()!r}\n"
        f"console:\n{_console(page)}"
    )
    assert readout.inner_text() != before
    if other == "canvas":
        changed = _poll(lambda: (_drawn(canvas) or picture) != picture, VIEW_S)
        assert changed, f"{name}: the canvas looks the same after the slider moved"
    else:
        changed = _poll(lambda: figure.get_attribute("src") != picture, VIEW_S)
        assert changed, f"{name}: the figure is the same after the slider moved"
    text = _output_text(page)
    for message in WIDGET_ERRORS:
        assert message not in text, f"{name}: {message!r} on the page\nconsole:\n{_console(page)}"
