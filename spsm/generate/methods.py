"""The generators of Table 1 as named sets of generation options (Sec. 7; two rows not in the paper).

    ours           the shipped where / what / how modules, symmetry re-ranking on
    no-symmetry    the same without the symmetry re-ranking of Sec. 5
    no-duplicate   the same, never two parts of one source shape attached to each other (Fig. 8d)
    no-duplicate-anywhere  not in the paper: never two parts of one source shape anywhere in the shape
    random         the what module replaced by a uniform choice among cliques with enough slots
    consistent-edges  not in the paper: ours, with a part that joins G' at two or more slots taking the
                   admissible edges that lay out best (``spsm/generate/consistency.py``)

Standard library only, so that the command line refuses an unknown method before torch loads.
"""

from __future__ import annotations

from ..errors import SpsmError

METHOD_OPTIONS = {
    "ours": {},
    "no-symmetry": {"symmetry": False},
    "no-duplicate": {"duplicates": False},
    "no-duplicate-anywhere": {"duplicates": False, "duplicate_scope": "anywhere"},
    "random": {"retrieval": "random"},
    "consistent-edges": {"consistent_edges": True},
}
METHODS = tuple(METHOD_OPTIONS)


def method_options(method: str) -> dict:
    """Keyword options of ``GenerationModel.run`` that make up a method."""
    if method not in METHOD_OPTIONS:
        raise SpsmError(f"unknown method {method!r}; choose one of {', '.join(METHODS)}.")
    return dict(METHOD_OPTIONS[method])
