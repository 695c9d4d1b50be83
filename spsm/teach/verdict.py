"""The check as a grader runs it, in the student's kernel: the course's ``check`` with its sentence kept.

``verdict`` is what an autograded cell calls: ``passed, sentence = verdict(id, answer)`` then ``assert passed,
sentence``, so a failed cell's feedback ends on the check's own sentence (what differs, where), its details printed
above, not on a bare AssertionError.  ``record`` is the same check for ``spsm course --grade``: one marked line of
JSON on stdout that the class grader reads back from the cell's output.
"""

from __future__ import annotations

import contextlib
import io
import json
import time

MARK = "spsm-verdict: "


def verdict(exercise_id: str, answer, seed: int = 0) -> tuple[bool, str]:
    """Run ``spsm.course.check`` on the answer; print its message and return (passed, its first sentence)."""
    from ..course import check

    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        passed = check(exercise_id, answer, seed=seed, verbose=True)
    message = out.getvalue().strip()
    print(message)
    sentence = message.splitlines()[0] if message else f"{exercise_id} — {'passed' if passed else 'failed'}."
    return bool(passed), sentence


def record(exercise_id: str, answer) -> dict:
    """``verdict`` with its time, printed as one ``spsm-verdict:`` JSON line (the check's own text kept out)."""
    start = time.perf_counter()
    try:
        with contextlib.redirect_stdout(io.StringIO()):
            passed, sentence = verdict(exercise_id, answer)
    except Exception as exc:  # a check that cannot run still gives a row, never a missing one
        passed, sentence = False, f"{exercise_id} — the check could not run ({type(exc).__name__}: {exc})."
    row = {"exercise": exercise_id, "passed": passed, "seconds": time.perf_counter() - start, "sentence": sentence}
    print(MARK + json.dumps(row), flush=True)
    return row
