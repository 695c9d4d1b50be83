"""The generation options as command-line flags: one parser for ``generate``, ``evaluate`` and ``demo``.

Every field of ``GenerationOptions`` (the rules and numbers of test-time generation, supp. C and
Sec. 5) has a flag here; a flag left out keeps the field's default (the paper's number) or, for
``evaluate``, what ``--method`` sets.  ``chosen(args)`` returns the fields the command line set.
"""

from __future__ import annotations

import argparse

from ..generate import rules
from ..nn.how_decoys import TEST_DECOYS

OPTION = "option_"  # argparse destinations of option flags start with this


def add_generation_options(sp) -> None:
    g = sp.add_argument_group("generation options (the paper's rules and numbers unless set)")
    flag = lambda *names, **kw: g.add_argument(*names, default=argparse.SUPPRESS, **kw)  # noqa: E731
    flag("--sample", dest=OPTION + "sample", action="store_const", const=True, help="sample the modules (not MAP)")
    flag(
        "--no-symmetry",
        dest=OPTION + "symmetry",
        action="store_const",
        const=False,
        help="no symmetry-aware re-ranking (Sec. 5)",
    )
    flag(
        "--no-duplicate",
        dest=OPTION + "duplicates",
        action="store_const",
        const=False,
        help="no two parts of one source shape attached to each other (Fig. 8d)",
    )
    flag(
        "--no-duplicate-anywhere",
        dest=OPTION + "duplicate_scope",
        action="store_const",
        const="anywhere",
        help="not in the paper: no two parts of one source shape anywhere in the shape",
    )
    flag(
        "--retrieval",
        dest=OPTION + "retrieval",
        choices=("what", "random"),
        help="what (the what module's NLL, default) or random (Table 1's random baseline)",
    )
    flag(
        "--wide-window",
        dest=OPTION + "wide_window",
        choices=("all", "symmetric"),
        help="rule 3's margin of 100 with symmetry (supp. C) applies to every candidate (all, default) or to "
        "symmetric candidates only (symmetric, the official code's reading)",
    )
    flag(
        "--how-decoys",
        dest=OPTION + "how_decoys",
        metavar="K",
        type=int,
        help="not in the paper: the how module sees this many random unattached slots highlighted beside "
        f"V_target, as in its training (default {TEST_DECOYS}, the official code's; 0: V_target alone)",
    )
    flag(
        "--consistent-edges",
        dest=OPTION + "consistent_edges",
        action="store_const",
        const=True,
        help="not in the paper: a part joining at two or more slots takes the admissible edges that "
        "lay out best (spsm/generate/consistency.py)",
    )
    flag(
        "--sibling-copies",
        dest=OPTION + "sibling_copies",
        action="store_const",
        const=True,
        help="not in the paper: a symmetry group goes on with the copies of the group its first member came "
        "from, even beyond rule 3's margin (legs of one length)",
    )
    flag(
        "--where-continue-min",
        dest=OPTION + "where_continue_min",
        metavar="P",
        type=float,
        help=f"rule 1: with no slot chosen, p_continue below this rejects (default {rules.WHERE_CONTINUE_MIN})",
    )
    flag(
        "--edge-threshold-offset",
        dest=OPTION + "edge_threshold_offset",
        metavar="X",
        type=float,
        help="rule 2: an edge below 1 / (max(|V|+1, |C|) + offset) rejects its candidate "
        f"(default {rules.EDGE_THRESHOLD_OFFSET})",
    )
    flag(
        "--nll-margin",
        dest=OPTION + "nll_margin",
        metavar="M",
        type=float,
        help=f"rule 3: the NLL window above the best candidate (default {rules.NLL_MARGIN:g})",
    )
    flag(
        "--nll-margin-symmetry",
        dest=OPTION + "nll_margin_symmetry",
        metavar="M",
        type=float,
        help=f"rule 3: the window where symmetry is involved (default {rules.NLL_MARGIN_SYMMETRY:g})",
    )
    flag(
        "--max-parts",
        dest=OPTION + "max_parts",
        metavar="N",
        type=int,
        help=f"rule 4: more parts than this rejects the graph (default {rules.MAX_PARTS})",
    )
    sp.add_argument(
        "--assembly",
        dest="assembly_pairs",
        action="append",
        default=[],
        metavar="FIELD=VALUE",
        help="any AssemblyConfig field of the Sec. 6 optimizer, e.g. --assembly solver=gauss-newton (repeatable; "
        "spsm.config.AssemblyConfig lists them with their domains)",
    )


def chosen(args) -> dict:
    """The ``GenerationOptions`` fields the command line set: {field: value}."""
    out = {k[len(OPTION) :]: v for k, v in vars(args).items() if k.startswith(OPTION)}
    if out.get("duplicate_scope") == "anywhere":  # --no-duplicate-anywhere implies --no-duplicate
        out["duplicates"] = False
    return out
