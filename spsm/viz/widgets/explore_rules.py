"""Sliders for supp. C's rule 3 margin and rule 2 threshold over one generation step.

``rules_table(cands, outcome)`` is what the widget prints: a summary line and one row per candidate
in the loop's order (the first ones of the window, and the attached one), each with its NLL above
the best, its weakest edge against rule 2's threshold and its verdict.  ``explore_rules(cands)``
is the widget: an NLL-margin slider (rule 3; the paper's 60, or 100 with symmetry) and a factor on
rule 2's edge threshold (1 = the paper's; the factor is not in the paper), each move re-applying the
rules (``spsm.generate.rescore.reapply_rules``, no network call) and redrawing the table and
``spsm.viz.generation.plot_rule_window``.
"""

from __future__ import annotations

import html

import ipywidgets as ipw

from ...generate import rules
from ...generate.rescore import KEPT, NOT_TRIED, OUTSIDE, reapply_rules

VERDICT_TEXT = {
    KEPT: "kept: attached",
    rules.FEWER_SLOTS: "rejected: |V_target| > |C_target|",
    rules.WEAK_EDGE: "rejected: weak edge",
    NOT_TRIED: "not tried",
    OUTSIDE: "outside the margin",
}
ROWS = 8
"""Rows of the table: the first candidates of the window (then the attached one, if it comes later)."""


def rules_table(cands, outcome, rows: int = ROWS) -> tuple[str, list[tuple]]:
    """(summary, rows) for ``outcome = reapply_rules(cands, ...)``; each row is (order, label, l - best,
    tier, |C|, weakest edge p or None, rule 2 threshold, verdict text)."""
    from ..generation import rule_title

    picked = [k for k, v in enumerate(outcome.verdicts) if v != OUTSIDE][:rows]
    if outcome.kept is not None and outcome.kept not in picked:
        picked.append(outcome.kept)
    out = []
    for k in picked:
        c = cands.candidates[k]
        out.append(
            (
                k,
                c.label,
                c.nll - cands.best_nll,
                c.tier,
                c.slots,
                c.weakest(),
                c.threshold(cands.num_targets, outcome.threshold_factor),
                VERDICT_TEXT[outcome.verdicts[k]],
            )
        )
    counts = ", ".join(f"{n} {r}" for r, n in sorted(outcome.rejected.items())) or "none"
    summary = f"{rule_title(cands, outcome)}; tried {outcome.tried}, rejected by rule 2: {counts}"
    return summary, out


def _table_html(summary: str, rows, symmetric: bool) -> str:
    head = ["#", "part", "l − best", *(["tier"] if symmetric else []), "|C|", "weakest p", "threshold", "verdict"]
    cells = []
    for order, label, dl, tier, slots, weakest, thr, verdict in rows:
        colour = "#2ca02c" if verdict.startswith("kept") else "#d62728" if verdict.startswith("rejected") else "#777"
        values = [
            str(order),
            html.escape(label),
            f"{dl:.1f}",
            *([str(tier)] if symmetric else []),
            str(slots),
            "–" if weakest is None else f"{weakest:.3f}",
            f"{thr:.3f}",
            f'<span style="color:{colour}">{verdict}</span>',
        ]
        cells.append("<tr>" + "".join(f'<td style="padding:0 8px">{v}</td>' for v in values) + "</tr>")
    header = "<tr>" + "".join(f'<th style="padding:0 8px;text-align:left">{h}</th>' for h in head) + "</tr>"
    return (
        f'<div class="spsm-readout" style="font-size:12px"><b>{html.escape(summary)}</b>'
        f'<table style="font-family:monospace;font-size:11px">{header}{"".join(cells)}</table></div>'
    )


class RulesView(ipw.VBox):
    """What ``explore_rules`` returns: ``.controls`` (``margin``, ``factor``), ``.readout`` (the table),
    ``.plot`` (an Image of the figure), ``.outcome`` (the current ``RuleOutcome``)."""

    def __init__(self, children, summary: str, controls: dict, readout, plot, state: dict, **kwargs):
        super().__init__(children, **kwargs)
        self.summary, self.controls, self.readout, self.plot, self._state = summary, controls, readout, plot, state

    @property
    def outcome(self):
        return self._state["outcome"]

    def set_rules(self, margin: float | None = None, factor: float | None = None):
        """Move the sliders (None leaves one where it is)."""
        if margin is not None:
            self.controls["margin"].value = float(margin)
        if factor is not None:
            self.controls["factor"].value = float(factor)

    def __repr__(self) -> str:
        return f"RulesView({self.summary})"


def explore_rules(cands, rows: int = ROWS, plot: bool = True) -> RulesView:
    """Sliders for rule 3's NLL margin (0 .. ``cands.reach``) and a factor on rule 2's edge threshold
    (0 .. 2) over one scored step (``spsm.generate.rescore.step_candidates``); every move re-applies
    rules 2 and 3 and redraws the table (``rules_table``) and, with ``plot``, ``plot_rule_window``."""
    from ..generation import plot_rule_window
    from .pieces import figure_png

    margin = ipw.FloatSlider(
        value=cands.margin,
        min=0.0,
        max=cands.reach,
        step=5.0,
        description="NLL margin",
        readout_format=".0f",
        continuous_update=False,
        style={"description_width": "90px"},
    )
    factor = ipw.FloatSlider(
        value=1.0,
        min=0.0,
        max=2.0,
        step=0.05,
        description="threshold ×",
        readout_format=".2f",
        continuous_update=False,
        style={"description_width": "90px"},
    )
    readout, out = ipw.HTML(), ipw.Image(format="png", layout=ipw.Layout(display="block" if plot else "none"))
    state = {"outcome": None}

    def apply(_=None):
        outcome = reapply_rules(cands, margin.value, factor.value)
        state["outcome"] = outcome
        summary, table = rules_table(cands, outcome, rows)
        readout.value = _table_html(summary, table, cands.symmetric)
        if plot:
            out.value = figure_png(plot_rule_window(cands, outcome)[0])

    margin.observe(apply, "value")
    factor.observe(apply, "value")
    apply()
    note = ipw.HTML(
        '<div style="font-size:11px;color:#555">margin: rule 3 (supp. C: 60, 100 with symmetry); '
        "threshold ×: a factor on rule 2's 1 / (max(|V|+1, |C|) + 0.5), 1 = the paper's (the factor is not "
        "in the paper)</div>"
    )
    summary = f"step {cands.step}: {len(cands.candidates)} candidates within {cands.reach:g} of the best"
    return RulesView(
        [ipw.HBox([margin, factor]), note, readout, out],
        summary,
        {"margin": margin, "factor": factor},
        readout,
        out,
        state,
    )
