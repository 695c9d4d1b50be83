"""A slider for the first-pass adjacency threshold theta (supp. A, "Detecting Adjacency"): tau = theta * r.

``theta_outcome(shape, theta)`` re-extracts the slot graph with another first-pass theta and says what
came out (adjacent pairs, pruned pairs, contacts, slots, against the toy ground truth);
``theta_report(outcome, reference)`` words it.  ``explore_theta(shape)`` is the widget: a theta
slider that re-extracts the shape's slot graph and redraws its slot boxes and contact edges.

Only the first pass moves: the second pass's 0.1 and 0.3 next to symmetry groups stay
(``ExtractionConfig.theta_symmetric``, ``theta_symmetric_large``), and theta is capped at the larger
of them, the farthest any pair is looked at.  The same tau cuts the slots (Sec. 4.2), so a larger
theta also makes every slot larger.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import ipywidgets as ipw
import numpy as np

from ...config import ExtractionConfig
from ...errors import ShapeRejected
from ..palette import mix, part_colour
from ..scene import bounds_of, box_segments, edge_segments, explode_offsets, slot_boxes_world
from .pieces import BLACK, HEIGHT, PART_OPACITY, WIDTH, View, legend_html, line_segments, make_renderer, mesh_object

THETA_MIN = 0.005
"""The slider's lowest theta (0 would make every part touch nothing: supp. A rejects the shape)."""


@dataclass
class ThetaOutcome:
    """What ``extract_slot_graph`` made of one shape at one first-pass theta."""

    theta: float
    labels: list  # part labels of the shape
    graph: object | None  # the SlotGraph, or None when supp. A's filters reject the shape
    rejected: str | None = None  # why (the ShapeRejected message)
    adjacency: dict = field(default_factory=dict)  # (i, j) -> the theta that made the pair adjacent
    pruned: dict = field(default_factory=dict)  # (i, j) -> the pruning rule that removed it
    contacts: list = field(default_factory=list)  # kept pairs (i, j), i < j: one contact edge each
    truth: list | None = None  # the toy ground truth's contacts (None for shapes without one)

    @property
    def num_slots(self) -> int:
        return 0 if self.graph is None else int(self.graph.num_slots)

    @property
    def mean_slot_points(self) -> float:
        """Points per slot, on average (0 without slots): how big the tau-cut slots are."""
        if self.graph is None or not self.graph.num_slots:
            return 0.0
        return float(np.mean([len(p) for p in self.graph.slot_points]))

    @property
    def slot_sizes(self) -> dict:
        """(i, j) -> number of points of slot u_ij (on part i, where it touches part j)."""
        if self.graph is None:
            return {}
        g = self.graph
        return {(int(a), int(b)): len(p) for a, b, p in zip(g.slot_part, g.slot_other, g.slot_points)}

    @property
    def missing(self) -> list:
        """Ground-truth contacts this theta did not find."""
        return [] if self.truth is None else sorted(set(self.truth) - set(self.contacts))

    @property
    def extra(self) -> list:
        """Contacts this theta found that the ground truth does not have."""
        return [] if self.truth is None else sorted(set(self.contacts) - set(self.truth))


def _config(theta: float, config: ExtractionConfig | None) -> ExtractionConfig:
    config = config or ExtractionConfig()
    theta = float(theta)
    if not np.isfinite(theta) or theta <= 0:
        raise ValueError(f"theta must be a positive number, got {theta!r}.")
    cap = max(config.theta_symmetric, config.theta_symmetric_large)
    if theta > cap:
        raise ValueError(
            f"theta = {theta:g} is above {cap:g}, the farthest the adjacency test looks at a pair "
            f"(ExtractionConfig.theta_symmetric_large); raise that too to go further."
        )
    return config.replace(theta=theta)


def theta_outcome(shape, theta: float, config: ExtractionConfig | None = None) -> ThetaOutcome:
    """Extract ``shape``'s slot graph with first-pass ``theta`` (supp. A: tau = theta * r) and collect
    what the slider shows.  A shape that supp. A's filters reject at this theta (a part touching
    nothing: "disconnected") gives ``graph=None`` and the reason, not an exception."""
    from ...slots.extract import extract_slot_graph

    cfg = _config(theta, config)
    labels = [p.label for p in shape.parts]
    truth = getattr(getattr(shape, "truth", None), "contacts", None)
    truth = None if truth is None else sorted(tuple(map(int, c)) for c in truth)
    details: dict = {}
    try:
        graph = extract_slot_graph(shape, cfg, details=details)
    except ShapeRejected as e:
        return ThetaOutcome(cfg.theta, labels, None, str(e), truth=truth)
    return ThetaOutcome(
        cfg.theta,
        labels,
        graph,
        None,
        dict(details["adjacency"]),
        dict(details["pruned"]),
        list(graph.contacts),
        truth,
    )


def _pairs(pairs, labels) -> str:
    return ", ".join(f"({i}, {j}) {labels[i]}-{labels[j]}" for i, j in pairs) or "none"


def theta_report(outcome: ThetaOutcome, reference: ThetaOutcome | None = None) -> list[str]:
    """The slider's readout as lines of text: counts at this theta, against the ground truth, and what
    changed from ``reference`` (another theta's outcome, e.g. the paper's 0.05)."""
    o, labels = outcome, outcome.labels
    if o.graph is None:
        return [f"theta = {o.theta:.3f}: no slot graph. {o.rejected}"]
    second = sum(1 for t in o.adjacency.values() if t > o.theta)
    lines = [
        f"theta = {o.theta:.3f}: {len(o.adjacency)} adjacent pairs ({second} with a larger theta from the second "
        f"pass), "
        f"{len(o.pruned)} pruned, {len(o.contacts)} contacts, {o.num_slots} slots of "
        f"{o.mean_slot_points:.0f} points on average"
    ]
    if o.truth is not None:
        if not o.missing and not o.extra:
            lines.append(f"ground truth: {len(o.truth)} contacts, the same")
        else:
            lines.append(
                f"ground truth: {len(o.truth)} contacts; missing {_pairs(o.missing, labels)}; "
                f"extra {_pairs(o.extra, labels)}"
            )
    if reference is not None and reference.theta != o.theta:
        r = reference
        if r.graph is None:
            lines.append(f"at theta = {r.theta:.3f} there is no slot graph to compare with")
        else:
            gained = sorted(set(o.contacts) - set(r.contacts))
            lost = sorted(set(r.contacts) - set(o.contacts))
            new_adj = sorted(set(o.adjacency) - set(r.adjacency))
            gone_adj = sorted(set(r.adjacency) - set(o.adjacency))
            both = sorted(set(r.slot_sizes) & set(o.slot_sizes))
            sizes = (
                f"; the {len(both)} slots both have: {np.mean([r.slot_sizes[k] for k in both]):.0f} -> "
                f"{np.mean([o.slot_sizes[k] for k in both]):.0f} points on average"
                if both
                else ""
            )
            lines.append(
                f"against theta = {r.theta:.3f}: contacts gained {_pairs(gained, labels)}; lost "
                f"{_pairs(lost, labels)}; adjacent pairs +{len(new_adj)} / -{len(gone_adj)}{sizes}"
            )
    return lines


class ThetaView(View):
    """What ``explore_theta`` returns; ``.set_theta(t)`` moves the slider, ``.outcome`` is the current
    ``ThetaOutcome``."""

    def set_theta(self, theta: float):
        self.controls["theta"].value = float(theta)

    @property
    def outcome(self) -> ThetaOutcome:
        return self._state["outcome"]


def _overlay(outcome: ThetaOutcome, offsets) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(slot box edges, their colours, contact edge segments) in world pose with parts moved by ``offsets``."""
    g = outcome.graph
    if g is None or not g.num_slots:
        return np.zeros((0, 2, 3)), np.zeros((0, 3)), np.zeros((0, 2, 3))
    lo, hi = slot_boxes_world(g, offsets)
    boxes = np.concatenate([box_segments(a, b) for a, b in zip(lo, hi)])
    colours = np.repeat([mix(part_colour(int(i)), BLACK, 0.3) for i in g.slot_part], 12, axis=0)
    return boxes, colours, edge_segments(0.5 * (lo + hi), g.contact_edges)


def explore_theta(
    shape, theta: float = 0.05, config: ExtractionConfig | None = None, width: int = WIDTH, height: int = HEIGHT
) -> ThetaView:
    """A slider for supp. A's first-pass theta over ``shape`` in 3D: each new value re-extracts the
    slot graph (about a second) and redraws its slot boxes (outlined in their part's colour) and
    contact edges (black, between slot centres); the readout (``theta_report``) counts adjacent
    pairs, contacts and slots, compares them with the ground truth and with ``theta``.

    Controls: ``theta`` (0.005 .. 0.3), ``explode`` (pulls parts apart so contact edges show).
    Objects: ``parts`` (one mesh per part), ``slot_boxes`` and ``contact_edges`` (one line object each).
    """
    meshes = [p.mesh for p in shape.parts]
    if not meshes:
        raise ValueError("explore_theta() needs a shape with at least one part.")
    cfg = config or ExtractionConfig()
    cache = {}

    def outcome_at(t: float) -> ThetaOutcome:
        key = round(float(t), 6)
        if key not in cache:
            cache[key] = theta_outcome(shape, key, cfg)
        return cache[key]

    reference = outcome_at(theta)
    centres = np.array([np.asarray(m.bounds, float).mean(0) for m in meshes])
    parts = []
    for i, (m, c) in enumerate(zip(meshes, centres)):
        local = m.copy()
        local.apply_translation(-c)  # each part in its own frame, placed (and exploded) by its position
        parts.append(mesh_object(local, part_colour(i), PART_OPACITY, transparent=True, position=c))
    boxes = line_segments(np.zeros((0, 2, 3)), colours=np.zeros((1, 3)), linewidth=1.5)
    contacts = line_segments(np.zeros((0, 2, 3)), BLACK, 2.5)
    b = bounds_of(meshes)
    renderer = make_renderer([*parts, boxes, contacts], b + np.array([[-0.4], [0.4]]) * (b[1] - b[0]), width, height)
    slider = ipw.FloatSlider(
        value=reference.theta,
        min=THETA_MIN,
        max=max(cfg.theta_symmetric, cfg.theta_symmetric_large),
        step=0.005,
        description="theta",
        readout_format=".3f",
        continuous_update=False,
    )
    explode = ipw.FloatSlider(
        value=0.5, min=0.0, max=1.0, step=0.05, description="explode", readout_format=".2f", continuous_update=True
    )
    info = ipw.HTML()
    state = {"outcome": reference}

    def draw(_=None):
        offsets = explode_offsets(centres, explode.value)
        for obj, c, o in zip(parts, centres, offsets):
            obj.position = tuple(map(float, c + o))
        seg, colours, edges = _overlay(state["outcome"], offsets)
        with boxes.geometry.hold_sync():
            boxes.geometry.positions = _nonempty(seg)
            boxes.geometry.colors = _nonempty(np.repeat(colours[:, None, :], 2, axis=1), fill=1.0)
        boxes.visible = bool(len(seg))
        contacts.geometry.positions = _nonempty(edges)
        contacts.visible = bool(len(edges))

    def on_theta(_=None):
        info.value = "<i>extracting ...</i>"
        state["outcome"] = outcome_at(slider.value)
        draw()
        info.value = _report_html(theta_report(state["outcome"], reference))

    slider.observe(on_theta, "value")
    explode.observe(draw, "value")
    on_theta()
    view = ThetaView(
        [ipw.HBox([slider, explode]), info, renderer, ipw.HTML(legend_html(reference.labels))],
        summary=f"{shape.name!r}: {len(meshes)} parts, theta {reference.theta:.3f}",
        renderer=renderer,
        objects={"parts": parts, "slot_boxes": boxes, "contact_edges": contacts},
        controls={"theta": slider, "explode": explode},
    )
    view._state, view.readout = state, info
    return view


def _nonempty(array, fill: float = 0.0) -> np.ndarray:
    """three.js dislikes empty geometry: one degenerate segment stands in for none."""
    a = np.asarray(array, np.float32)
    return a if len(a) else np.full((1, 2, 3), fill, np.float32)


def _report_html(lines) -> str:
    return '<div class="spsm-readout" style="font-size:12px;line-height:1.5">' + "<br>".join(lines) + "</div>"
