"""The pipeline as one picture: where -> what -> how, repeated until no slot is open, then assembly.

``plot_pipeline()`` draws the schematic of Sec. 5 and Sec. 6 with the names the course uses: the
partial graph G', the slots to attach V_target (where), the retrieved part clique C_target (what), the
contact edges E_target between them (how), and the Sec. 6 optimizer that poses the parts.  Given a
generation trace and a step, each box also says what that step of that attempt chose.
"""

from __future__ import annotations

import matplotlib.pyplot as plt
from matplotlib.patches import FancyArrowPatch, FancyBboxPatch

from .palette import PALETTE_HEX

STAGES = (
    ("where", "Sec. 5: where to attach", "reads G'\nchooses V_target:\nthe open slots the\nnext part meets"),
    ("what", "Sec. 5: what to attach", "reads G', V_target\nretrieves C_target:\na part clique of a\ntraining shape"),
    ("how", "Sec. 5: how to attach", "reads G', V_target,\nC_target; chooses\nE_target: which slot\nmeets which"),
    ("assemble", "Sec. 6: assembly", "slot graph ->\na translation and a\nscale per part so\nslots touch"),
)


def _step_lines(trace, step: int) -> dict[str, str]:
    """What one step of a generation trace chose, stage by stage."""
    s = trace.steps[step]
    chosen = next((c for c in s.candidates if c.entry == s.chosen), None)
    what = (
        f"C_target: {chosen.label}\nfrom {chosen.source[0]}\n({chosen.slots} slots)" if chosen else "nothing retrieved"
    )
    edges = ", ".join(f"{a}<->{b}" for a, b, _ in s.edges[:3]) + (" ..." if len(s.edges) > 3 else "")
    return {
        "where": f"G': {s.parts_before} parts\nV_target: slots {', '.join(map(str, s.v_target))}",
        "what": what,
        "how": f"E_target (slot of G' <-> new slot):\n{edges or 'none'}",
        "assemble": f"after step {len(trace.steps) - 1}:\nall parts posed",
    }


def plot_pipeline(trace=None, step: int | None = None, ax=None):
    """The generation pipeline of Sec. 5-6 as a diagram; with ``trace`` and ``step``, annotated by that step.

    Returns (fig, ax).  ``trace`` is a generated shape's ``.trace`` (``spsm.generate.trace.Trace``).
    """
    if ax is None:
        fig, ax = plt.subplots(figsize=(10, 3.6))
    else:
        fig = ax.figure
    ax.set_xlim(0, 10)
    ax.set_ylim(0, 4.7)
    ax.axis("off")
    notes = _step_lines(trace, step) if trace is not None and step is not None else {}
    width, gap, y = 2.1, 0.4, 1.2
    for k, (key, title, body) in enumerate(STAGES):
        x = 0.2 + k * (width + gap)
        colour = PALETTE_HEX[k]
        ax.add_patch(FancyBboxPatch((x, y), width, 2.0, boxstyle="round,pad=0.05", fc=colour + "22", ec=colour, lw=2))
        ax.text(x + width / 2, y + 1.82, title, ha="center", va="top", fontsize=8.5, weight="bold", color=colour)
        ax.text(x + width / 2, y + 1.45, body, ha="center", va="top", fontsize=8)
        if key in notes:
            ax.text(
                x + width / 2,
                y - 0.15,
                notes[key],
                ha="center",
                va="top",
                fontsize=7.5,
                color="#333333",
                family="monospace",
            )
        if k < len(STAGES) - 1:
            ax.add_patch(
                FancyArrowPatch(
                    (x + width + 0.03, y + 1.0),
                    (x + width + gap - 0.03, y + 1.0),
                    arrowstyle="-|>",
                    mutation_scale=14,
                    color="#555555",
                )
            )
    # The loop: how hands the grown G' back to where until p_continue says stop (then rejection rules, OCSVM).
    left, right = 0.2 + width / 2, 0.2 + 2 * (width + gap) + width / 2
    ax.add_patch(
        FancyArrowPatch(
            (right, y + 2.08),
            (left, y + 2.08),
            connectionstyle="arc3,rad=0.18",
            arrowstyle="-|>",
            mutation_scale=14,
            color="#555555",
        )
    )
    ax.text(
        (left + right) / 2,
        4.68,
        "G' grows by C_target; repeat until no slot is open\n"
        "(rejection rules 1-4 and the OCSVM can end an attempt: supp. C)",
        ha="center",
        va="top",
        fontsize=7.5,
    )
    if step is not None and trace is not None:
        ax.set_title(f"step {step} of attempt {trace.attempt} (seed {trace.seed})", fontsize=9, loc="left")
    return fig, ax
