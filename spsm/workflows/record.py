"""What ``spsm train`` and ``spsm eval-modules`` ran, recorded in their JSON beside the figures: the command
line, the checkpoint (path and SHA-256 of the file written or read), the seed, the data folder with the SHA-256
of the category's files, and the spsm / torch / numpy / Python versions."""

from __future__ import annotations

from ..generate.provenance import data_record, file_sha256, versions


def module_record(result: dict, argv: list[str], category: str, data, seed: int, **settings) -> dict:
    """``result`` (its ``checkpoint`` names the file) with a ``record`` of what ran; ``settings``: the run's other
    numbers (``eval_steps`` ...)."""
    path = result.get("checkpoint")
    return {
        **result,
        "record": {
            "argv": list(argv),
            "category": category,
            "checkpoint": {"path": path, "sha256": file_sha256(path) if path else None},
            "seed": seed,
            **settings,
            "data": data_record(data, category),
            "versions": versions(),
        },
    }
