"""``spsm generate``: one category's generated shapes, from the shipped or a given checkpoint, into a folder."""

from __future__ import annotations

from pathlib import Path

from ..nn.checkpoint_path import checkpoint_path
from .model import load_pretrained
from .output import write_generated


def generate_to_folder(
    category: str,
    n: int,
    seed: int,
    out,
    checkpoints=None,
    data=None,
    gallery=None,
    progress: bool = True,
    device="auto",
    score=None,
    verdicts=None,
    **options,
) -> dict:
    """Generate ``n`` accepted shapes (``GenerationModel.run`` options), write them to ``<out>/<category>/``.

    ``checkpoints``: a checkpoint file or a folder (``spsm.nn.checkpoint_path`` rule), default the shipped
    checkpoints; ``data``: the folder whose training graphs are the bank; ``gallery`` as ``write_generated``
    takes it.  ``score``: a scoring function of the report (``spsm.score_report``), passed in so that
    generation never imports evaluation; its result is the summary's ``score``.  ``verdicts``: a function of
    the report's shapes giving each one's Root / Stab verdict for the gallery's marks (passed in likewise).
    Returns the run's summary with the folder, the gallery and the number of shapes.
    """
    source = category if checkpoints is None else checkpoint_path(category, checkpoints)
    model = load_pretrained(source, category=category, data=data, device=device)
    report = model.run(n, seed, progress=progress, **options)
    folder = Path(out) / category
    assembled = report.shapes and all(s.assembled is not None for s in report.shapes)
    said = verdicts(report.shapes) if verdicts is not None and assembled else None
    files = write_generated(
        report.shapes, folder, category, gallery=gallery, provenance=report.provenance, verdicts=said
    )
    summary = {**report.summary(), "out": str(folder), "gallery": files["gallery"]}
    if score is not None and report.shapes:
        row = score(report)
        row.pop("run", None)
        summary["score"] = row
    elif score is not None:
        summary["score"] = None
        summary["note"] = f"no attempt of {report.attempts} was accepted: nothing to score (see rejected)."
    return summary
