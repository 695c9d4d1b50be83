"""Interactive 3D views (pythreejs + ipywidgets): one display function per object kind, one file per subject.

- ``show_shape(shape)``: the parts in the paper's colours (blue = part 0), an explode slider.
- ``show_slot_graph(graph)``: the parts, slot boxes, contact edges and part edges (Sec. 4.1), with
  check boxes for each kind, an explode slider and a part picker that shows that part's clique
  (Sec. 5): its slots are filled and drawn thick, its part edges drawn, everything else dimmed.
- ``show_assembly(assembled)``: a slider over the Sec. 6 optimizer's trajectory.
- ``show_retrieval(step, candidates)``: the paper's Fig. 4 as one 3D row.
- ``show_generation(frames)``: a generation trace step by step.

Widgets that recompute (one file each, each with a pure function of what it shows):

- ``explore_theta(shape)``: supp. A's first-pass theta; each value re-extracts the slot graph
  (``theta_outcome``, ``theta_report``).
- ``explore_rules(cands)``: supp. C's rule 3 margin and rule 2 threshold over one scored generation
  step (``spsm.generate.rescore``; ``rules_table``).
- ``explore_assembly(graph)``: the Sec. 6 optimizer's scale prior weight and learning rate; each
  value re-runs it (``assembly_outcome``, ``assembly_report``).

Every pythreejs call of the package lives in this package (pythreejs is unmaintained: another back
end may replace it); ``pieces`` holds the reusable parts.  Display functions return a ``View``
with ``.renderer``, ``.scene``, ``.camera``, ``.objects`` (name -> pythreejs objects) and
``.controls`` (name -> ipywidgets) for tests and for code that drives the view.
"""

from .assembly import AssemblyView, show_assembly
from .explore_assembly import AssemblyExploreView, assembly_outcome, assembly_report, explore_assembly
from .explore_rules import RulesView, explore_rules, rules_table
from .explore_theta import ThetaView, explore_theta, theta_outcome, theta_report
from .generation import GenerationView, show_generation
from .pieces import (
    View,
    box_fill,
    box_wireframe,
    line_segments,
    make_renderer,
    mesh_object,
    set_segment_colours,
    set_segments,
)
from .retrieval import RetrievalView, show_retrieval
from .shape import ShapeView, SlotGraphView, show_shape, show_slot_graph

__all__ = [
    "AssemblyExploreView",
    "AssemblyView",
    "GenerationView",
    "RetrievalView",
    "RulesView",
    "ShapeView",
    "SlotGraphView",
    "ThetaView",
    "View",
    "assembly_outcome",
    "assembly_report",
    "box_fill",
    "box_wireframe",
    "explore_assembly",
    "explore_rules",
    "explore_theta",
    "line_segments",
    "make_renderer",
    "rules_table",
    "mesh_object",
    "set_segment_colours",
    "set_segments",
    "show_assembly",
    "show_generation",
    "show_retrieval",
    "show_shape",
    "show_slot_graph",
    "theta_outcome",
    "theta_report",
]
