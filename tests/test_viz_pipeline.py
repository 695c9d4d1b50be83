"""The pipeline diagram: four stages in order, and a trace step's own choices written under them."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.patches import FancyBboxPatch

from spsm.generate.trace import CandidateTrace, StepTrace, Trace
from spsm.viz.pipeline import plot_pipeline


def _texts(ax) -> list[str]:
    return [t.get_text() for t in ax.texts]


def _trace() -> Trace:
    leg = CandidateTrace(
        order=0,
        entry=17,
        source=("table-train-0042", 2),
        label="leg",
        nll=12.5,
        tier=0,
        slots=2,
        evaluated=True,
        edge_probs=[0.9, 0.8],
    )
    other = CandidateTrace(
        order=-1, entry=3, source=("table-train-0001", 1), label="apron", nll=13.0, tier=0, slots=2, evaluated=False
    )
    steps = [
        StepTrace(
            step=0,
            parts_before=1,
            where=[],
            p_continue_last=0.0,
            v_target=[0],
            symmetric=False,
            siblings=[],
            margin=60.0,
            pool=10,
            window=2,
            best_nll=1.0,
        ),
        StepTrace(
            step=1,
            parts_before=3,
            where=[],
            p_continue_last=0.0,
            v_target=[4, 6],
            symmetric=False,
            siblings=[],
            margin=60.0,
            pool=10,
            window=2,
            best_nll=12.5,
            candidates=[other, leg],
            chosen=17,
            edges=[(4, 9, 0.9), (6, 10, 0.8)],
        ),
    ]
    return Trace(attempt=3, seed=5, start_entry=0, start_source=("table-train-0000", 0), sample=False, steps=steps)


def test_four_stages_in_the_order_of_the_method():
    fig, ax = plot_pipeline()
    boxes = sorted((p for p in ax.patches if isinstance(p, FancyBboxPatch)), key=lambda p: p.get_x())
    assert len(boxes) == 4
    titles = [t for t in _texts(ax) if t.startswith("Sec.")]
    assert [t.split(": ")[1] for t in titles] == ["where to attach", "what to attach", "how to attach", "assembly"]
    plt.close(fig)


def test_a_trace_step_names_its_own_v_target_clique_and_edges():
    trace = _trace()
    fig, ax = plot_pipeline(trace, 1)
    text = "\n".join(_texts(ax))
    assert "G': 3 parts" in text and "V_target: slots 4, 6" in text
    assert "C_target: leg" in text and "table-train-0042" in text and "(2 slots)" in text  # the chosen one, not apron
    assert "4<->9, 6<->10" in text
    assert "step 1 of attempt 3 (seed 5)" in ax.get_title(loc="left")
    plt.close(fig)
