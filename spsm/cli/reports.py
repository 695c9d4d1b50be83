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
                f"them, below the {v['training']:.3f} between training shapes; toy_data/README.md says why)"
            )
    lines += notes
    lines.append(f"pictures: {out / record['gallery']} (verdicts), {out / record['sources']} (parts' sources)")
    lines.append(f"record:   {out / 'run.json'}")
    lines.append(f"{record['seconds']:.1f} s")
    return lines


def _by_category(result: dict) -> dict:
    """``{category: record}`` for a one-category result (it has ``shapes`` or ``root``) and for ``all``."""
    if "shapes" in result or "root" in result:
        name = result.get("category") or result.get("run", {}).get("category") or "shapes"
        return {name: result}
    return result


def _rejected(rejected: dict) -> str:
    return ", ".join(f"{n} {reason}" for reason, n in sorted(rejected.items(), key=lambda kv: -kv[1])) or "none"


TABLE1 = (("root", "Root"), ("stab", "Stab"), ("fool", "Fool"), ("fd", "FD"), ("parts", "Parts"), ("novel", "Novel"))


def table1_lines(rows: dict) -> list[str]:
    """Table 1's columns (shares with their 95 % interval) as an aligned table, one row per category."""
    from ..evaluation.table import cell

    header = ["category", *(name for _, name in TABLE1)]
    body = [[category, *(cell(row, key) for key, _ in TABLE1)] for category, row in rows.items()]
    widths = [max(len(r[k]) for r in [header, *body]) for k in range(len(header))]
    return ["  ".join(f"{v:<{w}}" for v, w in zip(r, widths)).rstrip() for r in [header, *body]]


def _record_line(result: dict) -> str:
    """Where the whole record is: the run's run.json."""
    found = result.get("run_json") or next(
        (r.get("run_json") for r in result.values() if isinstance(r, dict) and r.get("run_json")), None
    )
    return f"the whole record: {found}" if found else "the whole record: --json"


def say_runs(result: dict) -> list[str]:
    """Several seeds or a sweep: the table of pooled rows, then where the record is."""
    lines = [result["table"]] if result.get("table") else [f"{len(result['variants'])} runs, none scored"]
    return [*lines, _record_line(result)]


def say_generate(result: dict) -> list[str]:
    """Per category the shapes made, from how many attempts, where; with ``--score`` Table 1's columns."""
    if "variants" in result:
        return say_runs(result)
    lines, scored = [], {}
    for category, r in _by_category(result).items():
        lines.append(
            f"{category}: {r['shapes']} shapes from {r['attempts']} attempts "
            f"(rejected: {_rejected(r.get('rejected', {}))}); in {r['out']}/"
            + (f", gallery {r['gallery']}" if r.get("gallery") else "")
        )
        if r.get("note"):
            lines.append(f"  {r['note']}")
        if r.get("score"):
            scored[category] = r["score"]
    if scored:
        lines += table1_lines(scored)
    lines.append(_record_line(result))
    return lines


def say_evaluate(result: dict) -> list[str]:
    """Table 1's row per category, then what was generated for it."""
    if "variants" in result:
        return say_runs(result)
    rows = _by_category(result)
    lines = table1_lines(rows)
    for category, r in rows.items():
        lines.append(
            f"{category}: {r.get('shapes', '?')} shapes of {r.get('method', '?')} from {r['attempts']} attempts "
            f"(rejected: {_rejected(r.get('rejected', {}))}), generated in {r.get('generate_s', 0):.1f} s"
        )
    lines.append(_record_line(result))
    return lines
