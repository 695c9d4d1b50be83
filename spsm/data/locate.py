"""Where spsm finds its data: the toy dataset, slot graphs, shipped checkpoints and notebooks.

One rule for every file: an explicit folder (``data=`` in Python, ``--data`` on the command line)
first, then the folder the environment variable ``SPSM_DATA`` names, then the data packaged with
spsm.  A folder, wherever it comes from, has the ``toy_data`` layout: ``<category>.npz``,
``graphs/<category>.npz`` and ``checkpoints/``.

The packaged data is ``spsm/toy_data`` inside an installed wheel (pyproject.toml maps the
repository's ``toy_data/`` there) and ``toy_data/`` beside the package in a clone or an editable
install; the notebooks (``notebooks/``) and the committed Table 1 (``benchmarks/results/``) likewise.
"""

from __future__ import annotations

import os
from pathlib import Path

from ..errors import DataMissing

ENV = "SPSM_DATA"
_PACKAGE = Path(__file__).resolve().parents[1]


def _packaged(installed: str, source: str) -> Path:
    """``spsm/<installed>`` when installed from a wheel, else ``<source>`` of the source tree."""
    for path in (_PACKAGE / installed, _PACKAGE.parent / source):
        if path.is_dir():
            return path
    return _PACKAGE / installed


def packaged_data() -> Path:
    """The toy data shipped with spsm."""
    return _packaged("toy_data", "toy_data")


def packaged_notebooks() -> Path:
    """The course notebooks shipped with spsm (with their outputs and ``sanitize.cfg``)."""
    return _packaged("notebooks", "notebooks")


def packaged_results() -> Path:
    """The committed benchmark results (``table.json``: Table 1 on the toy data)."""
    return _packaged("results", "benchmarks/results")


def data_dir(data=None) -> tuple[Path, str]:
    """(folder, how it was chosen): ``data``, else ``$SPSM_DATA``, else the packaged data."""
    if data is not None:
        return Path(data), "given by data= / --data"
    if os.environ.get(ENV):
        return Path(os.environ[ENV]), f"named by {ENV}"
    return packaged_data(), "the packaged data"


def check_data_folder(data, flag: str = "--data") -> None:
    """Refuse, naming it as such, a given data folder that does not exist or is a file (before anything is
    looked for in it: a missing folder is not a missing checkpoint)."""
    if data is None:
        return
    from ..errors import SpsmError

    folder = Path(data)
    if not folder.exists():
        raise SpsmError(f"{flag} {folder}: the data folder does not exist.")
    if not folder.is_dir():
        raise SpsmError(f"{flag} {folder} is a file, not a data folder.")


def data_path(relative, data=None) -> Path:
    """The path of ``relative`` in the chosen data folder (which need not exist: files to write)."""
    return data_dir(data)[0] / relative


def find(relative, data=None, what: str = "data file", make: str | None = None) -> Path:
    """The existing file ``relative`` of the chosen data folder, or one sentence naming all three places.

    ``what`` names the kind of file, ``make`` how to make it (both for the error).
    """
    folder, why = data_dir(data)
    path = folder / relative
    if path.exists():
        return path
    raise DataMissing(missing_message(f"{what} {relative}", folder, why, make))


def missing_message(
    thing: str, folder: Path, why: str, make: str | None = None, first: str = "data= / --data DIR"
) -> str:
    """ "<thing> does not exist in <folder> (<why>); ..." with the lookup order and the fix.

    ``first`` names the explicit folder of the lookup (the checkpoint commands take ``--checkpoints``).
    """
    fix = f"; or {make}" if make else ""
    return (
        f"{thing} does not exist in {folder} ({why}); spsm looks in {first} first, "
        f"then in the folder {ENV} names, then in its packaged data ({packaged_data()}){fix}."
    )
