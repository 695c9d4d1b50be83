"""What a person reads on the terminal: a few sentences per run; the whole record is in a file or ``--json``.

Each ``say_*`` takes the command's result and returns its lines (at most a dozen for the demo).
"""

from __future__ import annotations

from pathlib import Path


def _counts(shapes: list[dict]) -> str:
    """``"2 of 3 stand, 1 tips"``: the verdicts of a category's shapes."""
    verdicts = [s["verdict"] for s in shapes]
    others = [f"{verdicts.count(v)} {v}" for v in ("tips", "drifts", "not rooted") if v in verdicts]
    return ", ".join([f"{verdicts.count('stands')} of {len(verdicts)} stand", *others])


def say_demo(manifest: dict) -> list[str]:
    """Per category what stands and tips and its folder, a line for near-identical shapes, then pictures,
    record and seconds."""
    record = manifest["record"]
    out = Path(record["out"])
    width = max(len(c) for c in record["categories"])
    lines, notes = [], []
    for category, c in record["categories"].items():
        tried = f"{c['accepted']} of {c['attempts']} attempts accepted"
        if not c["shapes"]:
            lines.append(f"{category:<{width}}  no shape: {tried} ({', '.join(c['rejected']) or 'none'} rejected)")
            continue
        lines.append(f"{category:<{width}}  {_counts(c['shapes'])}; {tried}; in {out / category}/")
        v = c["variety"] or {}
        if v.get("near_identical"):
            notes.append(
                f"{category}: the {len(c['shapes'])} shapes shown are near-identical (chamfer {v['shown']:.3f} between "
                f"them, {v['training']:.3f} between training shapes): the toy data's variety, not a failure"
            )
    lines += notes
    lines.append(f"pictures: {out / record['gallery']} (verdicts), {out / record['sources']} (parts' sources)")
    lines.append(f"record:   {out / 'run.json'}")
    lines.append(f"{record['seconds']:.1f} s")
    return lines
