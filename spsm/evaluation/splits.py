"""A data folder's splits checked before a scored run: an empty split that a score needs is named with it."""

from __future__ import annotations

from ..data.toy import CATEGORIES, SPLITS
from ..errors import SpsmError


def check_scoring_splits(category: str, data=None, fd: bool = True, fool: bool = True, command: str = "evaluate"):
    """Refuse in one sentence, before any generation, a split of ``data`` that holds no shape while a score
    of the run reads it: the train split (the retrieval bank, Novel, Fool's real shapes) or the test split
    (FD's reference for the toy four, the held-out shapes Fool is read on)."""
    from ..slots.cache import toy_graphs

    needs = {
        "train": ["the retrieval bank", "Novel"] + (["Fool's training"] if fool else []),
        "test": (["FD"] if fd and category in CATEGORIES else []) + (["Fool"] if fool else []),
    }
    counts = {s: len(toy_graphs(category, s, root=data)) for s in SPLITS}
    for split, readers in needs.items():
        if readers and counts[split] == 0:
            held = ", ".join(f"{s} {k}" for s, k in counts.items())
            hint = " or pass --no-fool" if readers == ["Fool"] and command == "evaluate" else ""
            raise SpsmError(
                f"{category}: the {split} split of the data holds no shape (shapes per split: {held}); "
                f"{command} needs it for {' and '.join(readers)} (convert shapes into it{hint})."
            )
