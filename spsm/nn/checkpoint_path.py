"""The one rule for where a category's where / what / how checkpoint lies in a folder."""

from __future__ import annotations

from pathlib import Path

from ..data.locate import data_dir, missing_message
from ..data.toy_io import check_category
from .checkpoint import PretrainedMissing


def checkpoint_path(category: str, folder=None, data=None) -> Path:
    """The checkpoint of ``category`` in ``folder``: ``<category>/modules.pt`` (what ``spsm train`` writes
    and the package ships) if it exists, else ``<category>.pt``; ``folder`` may also be the file itself.

    Without ``folder``: the ``checkpoints/`` folder of the data folder (``data``, else ``$SPSM_DATA``, else
    the packaged data; ``spsm.data.locate``).  When neither file exists, ``PretrainedMissing`` names the
    places spsm looks.
    """
    check_category(category)
    if folder is None:
        base, why = data_dir(data)
        base, why = (
            base / "checkpoints",
            f"checkpoints/ of {why}" if why.startswith("the ") else f"checkpoints/ of the data folder {why}",
        )
    elif Path(folder).is_file():
        return Path(folder)
    else:
        base, why = Path(folder), "given by --checkpoints / folder="
    for path in (base / category / "modules.pt", base / f"{category}.pt"):
        if path.exists():
            return path
    raise PretrainedMissing(
        "no trained checkpoint for "
        + repr(category)
        + ": "
        + missing_message(
            f"{category}/modules.pt or {category}.pt",
            base,
            why,
            f"train one with `spsm train --category {category} --out {base}`",
            first="--checkpoints DIR",
        )
    )
