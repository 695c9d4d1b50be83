"""A trained checkpoint written with what it is for, and kept somewhere when its own folder fails.

Each checkpoint ``spsm train`` writes records its identity: the category, the data folder, the SHA-256 of
the slot-graph file it trained on, the seed, and the spsm and torch versions (its recipe is stored beside).
Loading it for another category is then refused (``spsm.nn.checkpoint.check_made_for``).
"""

from __future__ import annotations

from pathlib import Path

from .._version import __version__
from ..data.locate import data_dir, find
from ..errors import SpsmError
from ..nn.modules_io import save_modules
from ..workflows.writable import rescue_path


def checkpoint_identity(category: str, data=None, seed: int | None = None) -> dict:
    """The identity of a checkpoint trained on ``category``'s slot graphs of ``data`` with ``seed``."""
    import torch

    from ..generate.provenance import file_sha256

    folder, chosen_by = data_dir(data)
    graphs = find(Path("graphs") / f"{category}.npz", data, "slot-graph file", "write it with `spsm graphs`")
    return {
        "category": category,
        "data": str(Path(folder).resolve()),
        "data_chosen_by": chosen_by,
        "graphs_sha256": file_sha256(graphs),
        "seed": seed,
        "spsm": __version__,
        "torch": str(torch.__version__),
    }


def save_trained(path, category: str, modules: dict, mc, metrics: dict, recipe: dict, identity: dict) -> Path:
    """``save_modules`` to ``path``; if that fails, the same file in the working directory (else the temp
    folder) and one sentence naming both, so that trained weights are never lost."""
    try:
        return save_modules(path, modules, mc, metrics, recipe=recipe, identity=identity)
    except (SpsmError, OSError) as exc:
        why = str(exc) if isinstance(exc, SpsmError) else f"cannot write {path}: {exc.strerror or exc}."
        rescue = rescue_path(f"spsm-{category}-modules.pt")
        save_modules(rescue, modules, mc, metrics, recipe=recipe, identity=identity)
        raise SpsmError(f"{why.rstrip('.')}; the trained modules are saved in {rescue} instead.") from None


def add_identity(path, category: str, data=None, recipe: dict | None = None) -> Path:
    """Write the identity into a checkpoint made before checkpoints recorded one (and its ``recipe`` when it
    stores none), leaving its weights as they are: only the metadata of the file is rewritten."""
    import torch

    from ..data.atomic import atomic_path
    from ..nn.checkpoint import load_checkpoint

    payload = load_checkpoint(path)
    extra = payload.setdefault("extra", {})
    identity = checkpoint_identity(category, data, seed=None)
    if identity["data_chosen_by"] == "the packaged data":
        identity["data"] = "toy_data"  # the package's own folder, wherever it is installed
    extra["identity"] = {
        **identity,
        "spsm": payload.get("spsm"),  # the version that wrote the weights; torch's was not recorded
        "torch": None,
        "added": f"after training, by spsm {__version__}, to a file that recorded none; the weights are unchanged",
    }
    if recipe is not None and "recipe" not in extra:
        extra["recipe"] = recipe
    with atomic_path(path, suffix=".pt") as tmp:
        torch.save(payload, tmp)
    return Path(path)
