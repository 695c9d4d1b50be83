"""A generation run made again from its record: what ``spsm evaluate --json`` prints or a run's ``run.json``.

The record's ``run`` (``provenance.py``) names the category, seed, n, ``max_attempts``, the options, the
assembly config, the checkpoint (path and SHA-256) and the data folder; the same run on the same machine
gives the same shapes, so scoring them again gives the record's row (``spsm.score_report(record)``).
"""

from __future__ import annotations

from ..config import AssemblyConfig
from ..errors import SpsmError
from .provenance import file_sha256

NEEDED = ("category", "seed", "n", "max_attempts", "options", "assembly", "checkpoint", "data")


def row_of(record: dict) -> dict:
    """The scored row of a record: a row itself, a ``generate --json`` summary's ``score``, or a run.json's
    only row (a run.json of several rows is refused: pass the one meant)."""
    if "variants" in record.get("record", {}):
        rows = [r for v in record["record"]["variants"] for r in v["rows"].values()]
        if len(rows) != 1:
            raise SpsmError(
                f"the run.json holds {len(rows)} rows; pass one of them (record['variants'][k]['rows'][category])."
            )
        return rows[0]
    row = record.get("score", record) if "root" not in record else record
    if not isinstance(row, dict) or "root" not in row:
        raise SpsmError("the record holds no scored row (root, stab, ...); run with --score or evaluate.")
    return row


def run_of(record: dict) -> dict:
    """The ``run`` that made a record's row (``provenance.py``), checked for what making it again needs."""
    row = row_of(record)
    run = row.get("run", record if "options" in record else None)
    if not isinstance(run, dict):
        raise SpsmError("the row names no generation run (a pooled row of several seeds: pass one seed's row).")
    missing = [k for k in NEEDED if k not in run or (k in ("n", "assembly") and run[k] is None)]
    if missing:
        raise SpsmError(f"the record's run lacks {', '.join(missing)}: it cannot be made again.")
    return run


def scored_as(record: dict) -> tuple[bool, bool]:
    """(fd, fool): whether the record's row has FD and Fool, so that scoring again computes the same columns."""
    row = row_of(record)
    return row.get("fd") is not None, row.get("fool") is not None


def report_from_record(record: dict, progress: bool = False):
    """The ``GenerationReport`` of the run a record names, made again (checkpoint checked by its SHA-256)."""
    from .model import load_pretrained

    run = run_of(record)
    checkpoint = run["checkpoint"]
    if checkpoint["path"] is not None and file_sha256(checkpoint["path"]) != checkpoint["sha256"]:
        raise SpsmError(f"checkpoint {checkpoint['path']} has changed since the record was made (SHA-256 differs).")
    data = None if run["data"]["chosen_by"] == "the packaged data" else run["data"]["folder"]
    model = load_pretrained(checkpoint["path"] or run["category"], category=run["category"], data=data, device="cpu")
    return model.run(
        run["n"],
        run["seed"],
        max_attempts=run["max_attempts"],
        assembly=AssemblyConfig(**_tuples(run["assembly"])),
        progress=progress,
        **run["options"],
    )


def _tuples(fields: dict) -> dict:
    """JSON lists back to the tuples a frozen config holds."""
    return {k: tuple(v) if isinstance(v, list) else v for k, v in fields.items()}
