"""The class's grades: ``grades.csv`` (one row per student and exercise, full precision) and a short table."""

from __future__ import annotations

import csv

from ..data.atomic import atomic_path
from .cells import POINTS

COLUMNS = ("student", "exercise", "passed", "seconds", "sentence")


def points_of() -> dict[str, int]:
    """Each exercise's points, from its scope (the same as the nbgrader course's autograded cells)."""
    from ..course import exercises

    return {e.id: POINTS[e.scope] for e in exercises()}


def write_csv(rows: list[dict], path) -> None:
    with atomic_path(path) as tmp:
        with open(tmp, "w", newline="", encoding="utf-8") as f:
            writer = csv.DictWriter(f, fieldnames=COLUMNS, extrasaction="ignore")
            writer.writeheader()
            writer.writerows(rows)


def read_csv(path) -> list[dict]:
    with open(path, newline="", encoding="utf-8") as f:
        return [
            {**row, "passed": row["passed"] == "True", "seconds": float(row["seconds"])} for row in csv.DictReader(f)
        ]


def summary(rows: list[dict]) -> list[dict]:
    """Per student: exercises passed, points earned of the points possible, the exercises failed."""
    points = points_of()
    students = {}
    for row in rows:
        s = students.setdefault(
            row["student"], {"student": row["student"], "passed": 0, "of": 0, "points": 0, "possible": 0, "failed": []}
        )
        worth = points.get(row["exercise"], 0)
        s["of"] += 1
        s["possible"] += worth
        if row["passed"]:
            s["passed"] += 1
            s["points"] += worth
        else:
            s["failed"].append(row["exercise"])
    return list(students.values())


def table(rows: list[dict]) -> str:
    """One line per student, rounded for the terminal."""
    lines = [f"{'student':16s} {'passed':>8s} {'points':>8s} {'seconds':>8s}  failed"]
    seconds = {}
    for row in rows:
        seconds[row["student"]] = seconds.get(row["student"], 0.0) + row["seconds"]
    for s in summary(rows):
        lines.append(
            f"{s['student']:16s} {s['passed']:>3d} of {s['of']:<2d} {s['points']:>3d} of {s['possible']:<2d} "
            f"{seconds[s['student']]:>8.1f}  {', '.join(s['failed']) or '-'}"
        )
    return "\n".join(lines)
