"""Every script and style the site's pages load, written into ``DIR/static`` so that reading makes no
network request.

- ``require.js`` (RequireJS 2.3.8, MIT) and ``embed-amd.js`` (``@jupyter-widgets/html-manager`` 1.0.15,
  BSD-3-Clause: the release whose widget models are those of the locked ipywidgets 8.1 / jupyterlab_widgets
  3.0), both from the npm registry, kept in ``site/vendor/`` (embed-amd.js xz-compressed);
  ``site/vendor/README.md`` says how a maintainer refreshes them.
- ``jupyter-threejs/index.js`` and ``three.js``: pythreejs's own bundle, copied from the installed
  pythreejs package, so the JavaScript is always the version of the Python side that saved the state.
- ``lab.css``: the JupyterLab light theme of the installed nbconvert's ``lab`` template; ``site.css``: the
  site's own rules.
"""

from __future__ import annotations

import lzma
import shutil
from pathlib import Path

from ...errors import SpsmError
from .render import FILES, VENDOR

HTML_MANAGER = "1.0.15"
REQUIREJS = "2.3.8"
LICENSES = f"""The scripts in this folder, and where they come from:

require.js                  RequireJS {REQUIREJS} (npm: requirejs), MIT licence
embed-amd.js                @jupyter-widgets/html-manager {HTML_MANAGER} (npm), BSD 3-Clause licence
jupyter-threejs/index.js    jupyter-threejs, from the pythreejs {{threejs}} package, BSD 3-Clause licence
jupyter-threejs/three.js    three.js, as bundled by pythreejs, MIT licence
lab.css                     JupyterLab's light theme, from nbconvert's lab template, BSD 3-Clause licence
"""


class AssetMissing(SpsmError):
    """A script or style the site needs is not where the installed packages keep it."""


def pythreejs_bundle() -> tuple[Path, str]:
    """(the folder of pythreejs's index.js and three.js, the pythreejs version)."""
    from importlib import metadata, resources

    folder = Path(str(resources.files("pythreejs") / "static"))
    if not (folder / "index.js").is_file() or not (folder / "three.js").is_file():
        raise AssetMissing(f"pythreejs's JavaScript (index.js, three.js) is not in {folder}; reinstall pythreejs.")
    return folder, metadata.version("pythreejs")


def lab_theme() -> list[Path]:
    """The CSS files of the installed nbconvert's ``lab`` template: the page layout, then the light theme."""
    from jupyter_core.paths import jupyter_path

    for base in jupyter_path("nbconvert", "templates", "lab", "static"):
        files = [Path(base) / "index.css", Path(base) / "theme-light.css"]
        if all(f.is_file() for f in files):
            return files
    raise AssetMissing(
        "nbconvert's lab template (static/index.css, theme-light.css) is not installed; reinstall nbconvert."
    )


def write_assets(static: Path) -> list[Path]:
    """Write the site's scripts and styles into ``static``; returns the files written."""
    threejs, version = pythreejs_bundle()
    static.mkdir(parents=True, exist_ok=True)
    (static / "jupyter-threejs").mkdir(exist_ok=True)
    written = []

    def put(name: str, data: bytes) -> None:
        (static / name).write_bytes(data)
        written.append(static / name)

    put("require.js", (VENDOR / "require.js").read_bytes())
    put("embed-amd.js", lzma.decompress((VENDOR / "embed-amd.js.xz").read_bytes()))
    for name in ("index.js", "three.js"):
        shutil.copyfile(threejs / name, static / "jupyter-threejs" / name)
        written.append(static / "jupyter-threejs" / name)
    put("lab.css", b"\n".join(f.read_bytes() for f in lab_theme()))
    put("site.css", (FILES / "site.css").read_bytes())
    put("LICENSES.txt", LICENSES.format(threejs=version).encode())
    return written
