"""The consistent-edges option (not in the paper, ``spsm/generate/consistency.py``) on a hand-built table.

The table: a top with four corner slots, four legs, and an apron between the two front legs.  Where a
top joins the two apron legs at once, the pair scores of the how module alone cannot tell adjacent
corners from diagonal ones; the slot layout can.
"""

import numpy as np
import pytest

from spsm.generate import rules
from spsm.generate.bank import RetrievalBank
from spsm.generate.build import GraphBuilder
from spsm.generate.consistency import RESIDUAL_MARGIN, admissible_assignments, consistent_assignment, layout_residual
from spsm.generate.loop import Attempt, GenerationOptions, run_attempt
from spsm.slots.graph import SlotGraph, part_edges_for

LEGS = {1: (-1.0, -0.5), 2: (1.0, -0.5), 3: (-1.0, 0.5), 4: (1.0, 0.5)}  # leg -> (x, z); apron joins 1 and 2


def apron_table() -> SlotGraph:
    """Parts 0 top (y = 0), 1-4 legs (y = -1), 5 apron (y = -0.3, z = -0.5); slot boxes are points."""
    centres = np.array([[0, 0, 0]] + [[x, -1, z] for x, z in LEGS.values()] + [[0, -0.3, -0.5]], float)
    slots = [(0, k) for k in LEGS] + [(k, 0) for k in LEGS] + [(1, 5), (2, 5), (5, 1), (5, 2)]
    world = {(0, k): (x, 0, z) for k, (x, z) in LEGS.items()}  # where each slot touches its partner
    world.update({(k, 0): (x, 0, z) for k, (x, z) in LEGS.items()})
    world.update({(1, 5): (-1, -0.3, -0.5), (2, 5): (1, -0.3, -0.5), (5, 1): (-1, -0.3, -0.5), (5, 2): (1, -0.3, -0.5)})
    local = np.array([np.subtract(world[s], centres[s[0]]) for s in slots])
    features = np.concatenate([local, local, np.zeros((len(slots), 6))], 1).astype(np.float32)
    index = {s: i for i, s in enumerate(slots)}
    contacts = sorted({tuple(sorted((index[(i, j)], index[(j, i)]))) for i, j in slots})
    slot_part = np.array([p for p, _ in slots], np.int64)
    return SlotGraph(
        part_centres=centres,
        part_extents=np.array([[2.2, 0.1, 1.2]] + [[0.1, 1, 0.1]] * 4 + [[2, 0.1, 0.1]]),
        part_labels=["top", "leg", "leg", "leg", "leg", "apron"],
        part_meshes=[None] * 6,
        part_sources=[("apron", i) for i in range(6)],
        slot_part=slot_part,
        slot_other=np.array([o for _, o in slots], np.int64),
        features=features,
        slot_points=[],
        slot_dists=[],
        contact_edges=np.array(contacts, np.int64),
        part_edges=part_edges_for(slot_part),
        name="apron",
    )


TABLE = apron_table()
TOP, LEG1, LEG3, APRON = 0, 1, 3, 5  # bank entries = part indices (one shape in the bank)
# the top's slots are its corners in LEGS order: 0 (-x, -z), 1 (+x, -z), 2 (-x, +z), 3 (+x, +z)
DIAGONAL_P = np.array(
    [
        [0.6, 0.3, 0.4, 0.3],  # leg 1 rather at corner 0, else 2
        [0.3, 0.4, 0.3, 0.6],
    ]
)  # leg 2 rather at corner 3, else 1: MAP = (0, 3), diagonal


def legs_on_apron():
    """G' = apron + two copies of leg 1 on its two ends (what the loop builds), and their top slots."""
    b = GraphBuilder()
    apron = b.add_part(APRON, TABLE.clique(APRON))
    tops = []
    for end in apron:
        leg = b.add_part(LEG1, TABLE.clique(LEG1))  # slots: top, apron
        b.connect(end, leg[1])
        tops.append(int(leg[0]))
    return b.graph(), tops


# ------------------------------------------------------------------------------ the pieces
def test_admissible_assignments_are_the_injective_maps_above_the_threshold():
    p = np.array([[0.5, 0.1, 0.5], [0.5, 0.5, 0.1]])
    assert sorted(admissible_assignments(p, 0.2)) == [(0, 1), (2, 0), (2, 1)]  # (0, 0) repeats a column
    assert admissible_assignments(p, 0.6) == []
    assert admissible_assignments(np.full((3, 4), 0.5), 0.2, limit=23) is None  # 4 * 3 * 2 = 24 > 23


def test_layout_residual_is_zero_for_a_closed_square_and_the_gap_for_a_skewed_one():
    # four parts in a ring, slot centres of a unit square: every contact can hold
    centres = np.array(
        [[0.5, 0, 0], [0, 0, 0.5], [-0.5, 0, 0], [0, 0, 0.5], [-0.5, 0, 0], [0, 0, -0.5], [0.5, 0, 0], [0, 0, -0.5]],
        float,
    )
    slot_part = np.array([0, 0, 1, 1, 2, 2, 3, 3])
    ring = [(0, 2), (3, 5), (4, 6), (7, 1)]
    assert layout_residual(slot_part, centres, ring, 4) == pytest.approx(0.0, abs=1e-12)
    # one slot moved by d along x: least squares spreads the gap d evenly over the 4 contacts of the cycle,
    # each misses by d / 4, so the RMS is d / 4
    skew = centres.copy()
    skew[0, 0] += 0.4
    assert layout_residual(slot_part, skew, ring, 4) == pytest.approx(0.1)
    assert layout_residual(slot_part, centres, [], 4) == 0.0


def test_the_hand_table_lays_out_exactly():
    """Independent check of the fixture: its own contacts leave no gap."""
    edges = [tuple(map(int, e)) for e in TABLE.contact_edges]
    assert layout_residual(TABLE.slot_part, TABLE.slot_centres_local(), edges, TABLE.num_parts) == pytest.approx(
        0, abs=1e-12
    )


def test_a_diagonal_map_is_replaced_by_adjacent_corners():
    graph, tops = legs_on_apron()
    top = TABLE.clique(TOP)
    threshold = rules.edge_threshold(2, top.num_slots)
    diagonal = [(0, 0), (1, 3)]
    chosen = consistent_assignment(graph, tops, top, DIAGONAL_P, diagonal, threshold)
    corners = top.slot_centres_local()[[c for _, c in sorted(chosen)]]
    assert chosen in ([(0, 0), (1, 1)], [(0, 2), (1, 3)])  # front or back, both hold
    assert corners[0][2] == corners[1][2] and corners[0][0] < corners[1][0]  # same side, leg 1 on the -x end


def test_a_consistent_map_is_kept_and_one_slot_joins_are_untouched():
    graph, tops = legs_on_apron()
    top = TABLE.clique(TOP)
    threshold = rules.edge_threshold(2, top.num_slots)
    p = DIAGONAL_P[:, [0, 3, 2, 1]]  # now MAP = (0, 1): already adjacent
    assert consistent_assignment(graph, tops, top, p, [(0, 0), (1, 1)], threshold) == [(0, 0), (1, 1)]
    # the back pair lays out exactly as well, and no better by the margin: the how module's choice stands
    assert consistent_assignment(graph, tops, top, p, [(0, 2), (1, 3)], threshold) == [(0, 2), (1, 3)]
    one = consistent_assignment(graph, tops[:1], top, DIAGONAL_P[:1], [(0, 0)], rules.edge_threshold(1, 4))
    assert one == [(0, 0)]
    assert 0 < RESIDUAL_MARGIN < 0.5


def test_only_admissible_assignments_are_considered():
    """If the adjacent corners score below rule 2's threshold, the diagonal MAP stays."""
    graph, tops = legs_on_apron()
    top = TABLE.clique(TOP)
    p = np.array([[0.9, 0.01, 0.01, 0.01], [0.01, 0.01, 0.01, 0.9]])
    assert consistent_assignment(graph, tops, top, p, [(0, 0), (1, 3)], rules.edge_threshold(2, 4)) == [(0, 0), (1, 3)]


# ------------------------------------------------------------------------------ in the generation loop
BANK = RetrievalBank([TABLE])


class Scripted:
    """Where: an apron end alone, else every free leg-top slot together, else one free top corner.
    What: a leg with an apron slot for an apron end, the top for leg tops, a plain leg for a corner.
    How: the leg joins the apron with its apron slot; the top scores ``DIAGONAL_P``."""

    def answer(self, kind, queries):
        # a how query may carry the test-time decoy count (spsm.nn.how_decoys); a scripted how ignores it
        return [getattr(self, kind)(*(q[:3] if kind == "how" else q)) for q in queries]

    @staticmethod
    def _free(graph):
        attached = np.zeros(graph.num_slots, bool)
        attached[np.asarray(graph.contact_edges, np.int64).ravel()] = True
        return [v for v in range(graph.num_slots) if not attached[v]]

    def where(self, graph, chosen):
        labels = [graph.part_labels[p] for p in graph.slot_part]
        free = self._free(graph)
        aprons = [v for v in free if labels[v] == "apron"]
        legs = [v for v in free if labels[v] == "leg"]
        want = aprons[:1] or legs or free[:1]
        logits = np.full(graph.num_slots, -50.0)
        nxt = [v for v in want if v not in chosen]
        if nxt:
            logits[nxt[0]] = 0.0
        return (0.9 if nxt else 0.1), logits

    def what(self, graph, v):
        label = graph.part_labels[int(graph.slot_part[v[0]])]
        nll = np.full(len(BANK), 1000.0)
        nll[{"apron": LEG1, "leg": TOP, "top": LEG3}[label]] = 0.0
        return nll

    def how(self, graph, v, cands):
        out = []
        for c in cands:
            if BANK.cliques[c].part_labels[0] == "top":
                out.append(DIAGONAL_P.copy())
            else:  # a leg on an apron end: its apron slot (index 1)
                out.append(np.array([[0.1, 0.9]]))
        return out


class AcceptAll:
    def decision(self, graph):
        return 1.0


@pytest.mark.parametrize("consistent", [False, True])
def test_the_loop_applies_the_option_to_the_top_join(consistent):
    attempt = Attempt(BANK, AcceptAll(), None, GenerationOptions(consistent_edges=consistent))
    result = run_attempt(Scripted(), attempt, np.random.default_rng(0), APRON)
    assert result.accepted, result.trace.end
    graph = result.graph
    top = graph.part_labels.index("top")
    centres = graph.slot_centres_local()
    partner = {int(a): int(b) for e in graph.contact_edges for a, b in (e, e[::-1])}
    # the corners of the top that the two apron legs (parts 1 and 2, built first) stand under
    corners = [
        centres[partner[int(s)]]
        for leg in (1, 2)
        for s in np.flatnonzero(graph.slot_part == leg)
        if graph.slot_part[partner[int(s)]] == top
    ]
    same_side = corners[0][2] == corners[1][2]
    assert same_side == consistent  # MAP alone takes the diagonal (0, 3); the option does not
    assert graph.num_parts == 6 and len(graph.contact_edges) == 6
