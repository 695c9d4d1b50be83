"""``spsm generate`` and ``spsm evaluate`` as runs: seeds and a swept flag into one folder, one manifest.

Each (variant, seed, category) runs into ``<out>/[<FIELD=value>/][seed-<s>/]<category>/`` (the brackets only
for a sweep or several seeds); a scored one writes its ``shapes.csv`` there.  A variant's rows are per category,
its seeds pooled into one row with intervals.  The folder is claimed before any work (``manifest.claim_folder``),
and ``run.json`` lists every file written, with the record: per variant its label, options, seeds, rows (full
precision, each with the ``run`` that made it, its per-shape verdicts and FD features) and each seed's rows.
"""

from __future__ import annotations

from pathlib import Path

from .manifest import claim_folder, write_manifest
from .shapes_csv import shape_rows, write_shapes_csv
from .variants import Variant

BULK = ("per_shape", "fd_sets")  # kept in run.json, left out of what is printed


def printed(row: dict | None) -> dict | None:
    """A row without its per-shape data, for the terminal and ``--json``."""
    return None if row is None else {k: v for k, v in row.items() if k not in BULK}


def _folder(out: Path, variant: Variant, seed: int, seeds: list[int], category: str) -> Path:
    folder = out / variant.folder if variant.folder else out
    return (folder / f"seed-{seed}" if len(seeds) > 1 else folder) / category


def _drive(command, argv, out, force, categories, seeds, variants, run_one) -> dict:
    """Run ``run_one(category, seed, variant, folder) -> (summary, row or None)`` over everything, write the
    manifest, and return what the command prints."""
    from ..evaluation.differences import pooled_row
    from .compare import rows_table

    out = claim_folder(out, force)
    record, shown = {"variants": []}, []
    for variant in variants:
        by_seed, summaries = {}, {}
        for seed in seeds:
            for category in categories:
                try:
                    summary, row = run_one(category, seed, variant, _folder(out, variant, seed, seeds, category))
                except BaseException as exc:  # what was written stays listed: --force can replace it
                    if out.exists():
                        record["stopped"] = f"{variant.label or 'run'} seed {seed} {category}: {exc!r}"
                        write_manifest(out, command, argv, [p for p in out.rglob("*") if p.is_file()], record)
                    raise
                summaries.setdefault(seed, {})[category] = summary
                if row is not None:
                    by_seed.setdefault(seed, {})[category] = row
        rows = {}
        if by_seed and len(seeds) == 1:
            rows = by_seed[seeds[0]]
        elif by_seed:
            rows = {c: pooled_row([by_seed[s][c] for s in seeds if c in by_seed[s]]) for c in categories}
        entry = {"label": variant.label, "options": variant.options, "method": variant.method, "seeds": seeds}
        record["variants"].append({**entry, "rows": rows, "by_seed": by_seed if len(seeds) > 1 else {}})
        shown.append({**entry, "rows": {c: printed(r) for c, r in rows.items()}, "summaries": summaries})
    files = [p for p in out.rglob("*") if p.is_file()]
    manifest = write_manifest(out, command, argv, files, record)
    if len(variants) == 1 and len(seeds) == 1:
        summaries = shown[0]["summaries"][seeds[0]]
        for summary in summaries.values():
            summary["run_json"] = str(manifest)
        return summaries if len(summaries) > 1 else next(iter(summaries.values()))
    scored = [(v["label"] or f"seeds {' '.join(map(str, seeds))}", v["rows"]) for v in record["variants"]]
    table = rows_table(scored)[0] if all(rows for _, rows in scored) else None
    return {"table": table, "run_json": str(manifest), "variants": shown}


def _verdicts(shapes) -> list[str]:
    """Each assembled shape's Root / Stab verdict, for the gallery's marks."""
    from .demo import shape_verdicts

    return [v["verdict"] for v in shape_verdicts([(None, s) for s in shapes])]


def generate_runs(
    categories, n, seeds, out, variants, *, argv, force=False, score=None, checkpoints=None, data=None, gallery=None,
    progress=True, assemble=True, max_attempts=None, device="auto", options=None,
) -> dict:  # fmt: skip
    """``spsm generate``: ``generate_to_folder`` per (variant, seed, category); ``score`` None, "basic" or "full"."""
    from ..evaluation.rows import score_report
    from ..generate.to_folder import generate_to_folder

    def run_one(category, seed, variant, folder):
        kept = []

        def scorer(report):
            full = score == "full"
            row = score_report(report, fd=full, fool=full, progress=progress, details=True)
            kept.append(row)
            write_shapes_csv(folder / "shapes.csv", shape_rows(row, report, seed))
            return printed(row)

        summary = generate_to_folder(
            category, n, seed, folder.parent, checkpoints, data, gallery, progress=progress, assemble=assemble,
            max_attempts=max_attempts, device=device, score=scorer if score else None,
            verdicts=_verdicts if score else None, **{**(options or {}), **variant.options},
        )  # fmt: skip
        return summary, kept[0] if kept else None

    return _drive("generate", argv, out, force, categories, seeds, variants, run_one)


def evaluate_runs(
    categories, method, n, seeds, out, variants, *, argv, force=False, checkpoints=None, data=None, fool=True,
    progress=True, max_attempts=None, device="auto", options=None,
) -> dict:  # fmt: skip
    """``spsm evaluate``: a Table 1 row per (variant, seed, category), with its ``shapes.csv``."""
    from ..evaluation.rows import evaluate_method
    from ..generate.model import load_pretrained
    from ..nn.checkpoint_path import checkpoint_path

    models = {}

    def run_one(category, seed, variant, folder):
        if category not in models:
            source = category if checkpoints is None else checkpoint_path(category, checkpoints)
            models[category] = load_pretrained(source, category=category, data=data, device=device)
        reports = []
        row = evaluate_method(
            category, variant.method or method, n, seed, model=models[category], fool=fool, progress=progress,
            options={**(options or {}), **variant.options}, max_attempts=max_attempts, details=True,
            report_out=reports,
        )  # fmt: skip
        write_shapes_csv(folder / "shapes.csv", shape_rows(row, reports[0], seed))
        return printed(row), row

    return _drive("evaluate", argv, out, force, categories, seeds, variants, run_one)
