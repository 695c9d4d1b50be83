"""Sliders for the assembly optimizer's scale prior weight and learning rate (Sec. 6): each move re-runs it.

``assembly_outcome(graph, weight, rate)`` runs ``spsm.assemble`` once with those two settings and
collects what the widget reads out; ``assembly_report(outcome)`` words it.  ``explore_assembly(graph)``
is the widget: the parts in 3D in the pose the run found, a readout and the loss curve.

A re-run uses ``EXPLORE_SCHEDULE``, a shorter schedule than the paper's so that it takes a few
seconds: 600 translation-only iterations, then 300 with scale and translation in turns of 50 (Sec. 6:
1000, then 500), one attempt.  The scale prior 100 sum (1 - s)^4 is not in the paper either
(``AssemblyConfig.scale_prior_weight``: the official code computes it but never adds it); the
learning rate is Adam's (0.005 by default; Adam is ours, Sec. 6 says "gradient descent").
"""

from __future__ import annotations

from dataclasses import dataclass

import ipywidgets as ipw
import numpy as np

from ...config import AssemblyConfig
from ..palette import part_colour
from ..scene import bounds_of
from .pieces import HEIGHT, PART_OPACITY, WIDTH, View, legend_html, make_renderer, mesh_object

EXPLORE_SCHEDULE = AssemblyConfig(translation_iterations=600, alternating_iterations=300, restarts=0)
"""Not in the paper: 600 + 300 iterations (the paper's 1000 + 500), one attempt: one re-run in a few seconds."""

WEIGHTS = (0.0, 1.0, 10.0, 100.0, 1000.0)
"""The scale prior weights the slider offers (100 is ``AssemblyConfig``'s)."""

RATES = (0.001, 0.002, 0.005, 0.01, 0.02)
"""The learning rates the slider offers (0.005 is ``AssemblyConfig``'s)."""


@dataclass
class AssemblyOutcome:
    """One run of the optimizer with one scale prior weight and one learning rate."""

    weight: float
    rate: float
    config: AssemblyConfig
    init: str
    seed: int
    assembled: object  # AssembledShape

    @property
    def loss(self) -> float:
        """The Sec. 6 objective at the pose found (without the prior)."""
        return float(self.assembled.loss)

    @property
    def prior(self) -> float:
        """The scale prior at the pose found: weight * sum (1 - s)^4."""
        return float(self.weight * ((1.0 - np.asarray(self.assembled.scales)) ** 4).sum())

    @property
    def stretch(self) -> tuple[int, np.ndarray]:
        """(part, its scales) of the part whose scale is furthest from 1 on some axis."""
        s = np.asarray(self.assembled.scales, float)
        i = int(np.argmax(np.abs(s - 1.0).max(1)))
        return i, s[i]

    @property
    def worst_error(self) -> float | None:
        """Worst part-centre error as a share of the diagonal (``spsm.assembly.truth``), for a graph whose
        parts all come from one shape (its source pose is the truth); None otherwise."""
        from ...assembly.truth import worst_error

        g = self.assembled.graph
        sources = {name for name, _ in (g.part_sources or [])}
        return worst_error(self.assembled) if len(sources) <= 1 else None


def _check(value, name: str) -> float:
    value = float(value)
    if not np.isfinite(value) or value < 0:
        raise ValueError(f"{name} must be a number >= 0, got {value!r}.")
    return value


def assembly_outcome(
    graph,
    weight: float = 100.0,
    rate: float = 0.005,
    config: AssemblyConfig = EXPLORE_SCHEDULE,
    init: str = "random",
    seed: int = 0,
) -> AssemblyOutcome:
    """Assemble ``graph`` (Sec. 6) with scale prior weight ``weight`` and Adam learning rate ``rate``,
    the rest from ``config`` (default ``EXPLORE_SCHEDULE``, shorter than the paper's), from the
    ``init`` start ("random": the official code's; "slots": the package's default; neither is in the paper)."""
    from ...assembly import assemble

    weight, rate = _check(weight, "the scale prior weight"), _check(rate, "the learning rate")
    if rate == 0:
        raise ValueError("the learning rate must be above 0 (at 0 nothing moves).")
    cfg = config.replace(scale_prior_weight=weight, learning_rate=rate)
    return AssemblyOutcome(weight, rate, cfg, init, int(seed), assemble(graph, seed=seed, config=cfg, init=init))


def assembly_report(outcome: AssemblyOutcome) -> list[str]:
    """The widget's readout as lines: the settings, the loss and prior, the error and the most stretched part."""
    o, cfg = outcome, outcome.config
    labels = o.assembled.graph.part_labels
    part, s = o.stretch
    lines = [
        f"scale prior weight {o.weight:g}, learning rate {o.rate:g} ({cfg.translation_iterations} + "
        f"{cfg.alternating_iterations} iterations, {o.init} start)",
        f"loss {o.loss:.2g} (Sec. 6 objective), scale prior {o.prior:.2g}",
    ]
    err = o.worst_error
    if err is not None:
        lines.append(
            f"worst part-centre error {err:.1%} of the diagonal ({'in place' if err <= 0.01 else 'not in place'})"
        )
    lines.append(f"most stretched: part {part} ({labels[part]}), scale ({', '.join(f'{v:.2f}' for v in s)})")
    return lines


class AssemblyExploreView(View):
    """What ``explore_assembly`` returns; ``.set(weight=..., rate=...)`` moves the sliders, ``.outcome``
    is the current ``AssemblyOutcome``."""

    def set(self, weight: float | None = None, rate: float | None = None):
        if weight is not None:
            self.controls["weight"].value = float(weight)
        if rate is not None:
            self.controls["rate"].value = float(rate)

    @property
    def outcome(self) -> AssemblyOutcome:
        return self._state["outcome"]


def explore_assembly(
    graph,
    init: str = "random",
    seed: int = 0,
    config: AssemblyConfig = EXPLORE_SCHEDULE,
    weight: float = 100.0,
    rate: float = 0.005,
    known=(),
    width: int = WIDTH,
    height: int = HEIGHT,
) -> AssemblyExploreView:
    """``graph`` assembled in 3D with two sliders: the scale prior weight (``WEIGHTS``) and Adam's
    learning rate (``RATES``).  Each move re-runs ``assembly_outcome`` (a few seconds; results are
    kept, so going back is instant), poses the parts, rewrites the readout (``assembly_report``) and
    redraws the loss curve beside the first run's.  ``known``: outcomes already computed with the same
    graph, ``init``, ``seed`` and ``config`` (``assembly_outcome``); they are not run again.

    Objects: ``parts`` (one mesh per part, posed by position = t_i and scale = s_i).
    Controls: ``weight``, ``rate``.
    """
    import matplotlib.pyplot as plt
    import trimesh

    from ..still import plot_loss_curves
    from .pieces import figure_png

    weight, rate = float(weight), float(rate)
    if weight not in WEIGHTS or rate not in RATES:
        raise ValueError(f"weight must be one of {WEIGHTS} and rate one of {RATES}, got {weight!r} and {rate!r}.")
    cache = {}
    for o in known:
        same = config.replace(scale_prior_weight=o.weight, learning_rate=o.rate)
        if o.assembled.graph is not graph or o.init != init or o.config != same or o.seed != seed:
            raise ValueError(
                "explore_assembly(known=...): an outcome of another graph, start, seed or schedule; "
                "pass outcomes of assembly_outcome(graph, ...) with this widget's init, seed and config."
            )
        cache[(o.weight, o.rate)] = o

    def outcome_at(w, r):
        if (w, r) not in cache:
            cache[(w, r)] = assembly_outcome(graph, w, r, config, init, seed)
        return cache[(w, r)]

    start = outcome_at(weight, rate)
    parts = []
    for i, mesh in enumerate(graph.part_meshes):
        local = trimesh.Trimesh(
            np.asarray(mesh.vertices) - graph.part_centres[i], np.asarray(mesh.faces), process=False
        )
        parts.append(mesh_object(local, part_colour(i), PART_OPACITY + 0.3))
    b = bounds_of(start.assembled.part_meshes)
    renderer = make_renderer(parts, b + np.array([[-0.15], [0.15]]) * (b[1] - b[0]), width, height)
    style = {"description_width": "110px"}
    controls = {
        "weight": ipw.SelectionSlider(
            options=[(f"{w:g}", w) for w in WEIGHTS],
            value=weight,
            description="scale prior",
            continuous_update=False,
            style=style,
        ),
        "rate": ipw.SelectionSlider(
            options=[(f"{r:g}", r) for r in RATES],
            value=rate,
            description="learning rate",
            continuous_update=False,
            style=style,
        ),
    }
    info, curve = ipw.HTML(), ipw.Image(format="png")
    state = {"outcome": start}

    def apply(_=None):
        info.value = '<div class="spsm-readout" style="font-size:12px"><i>assembling ...</i></div>'
        o = outcome_at(controls["weight"].value, controls["rate"].value)
        state["outcome"] = o
        for obj, t, s in zip(parts, o.assembled.translations, o.assembled.scales):
            obj.position = tuple(map(float, t))
            obj.scale = tuple(map(float, s))
        info.value = (
            '<div class="spsm-readout" style="font-size:12px;line-height:1.5">'
            + "<br>".join(assembly_report(o))
            + "</div>"
        )
        runs = [start] if o is start else [start, o]
        labels = [f"weight {x.weight:g}, rate {x.rate:g}" for x in runs]
        fig, ax = plt.subplots(figsize=(4.6, 2.4))
        plot_loss_curves([x.assembled.loss_curve for x in runs], labels=labels, ax=ax, config=config)
        ax.tick_params(labelsize=7)
        ax.xaxis.label.set_fontsize(8)
        ax.yaxis.label.set_fontsize(7)
        fig.tight_layout()
        curve.value = figure_png(fig)

    for c in controls.values():
        c.observe(apply, "value")
    apply()
    view = AssemblyExploreView(
        [
            ipw.HBox([controls["weight"], controls["rate"]]),
            info,
            ipw.HBox([renderer, curve]),
            ipw.HTML(legend_html(graph.part_labels)),
        ],
        summary=f"{graph.name!r}: {graph.num_parts} parts, {init} start, weight {weight:g}, rate {rate:g}",
        renderer=renderer,
        objects={"parts": parts},
        controls=controls,
    )
    view._state, view.readout = state, info
    return view
