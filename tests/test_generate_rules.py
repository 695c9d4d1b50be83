"""Supplement B's rejection rules, symmetry re-ranking and OCSVM features on constructed cases.

The generation loop runs here on hand-made banks with a scripted scorer (fixed where / what / how
answers), so each threshold can be put just above and just below.
"""

import numpy as np
import pytest

from spsm.generate import rules
from spsm.generate.bank import RetrievalBank
from spsm.generate.loop import Attempt, GenerationOptions, run_attempt
from spsm.generate.outliers import OutlierModel, graph_features
from spsm.generate.symmetry import (
    TIER_CHAMFER,
    TIER_IN_GROUP,
    TIER_OTHER,
    TIER_SIBLING_GROUP,
    ApproxSymmetry,
    group_tiers,
    symmetric_chamfer,
)
from spsm.slots.graph import SlotGraph, part_edges_for


# ------------------------------------------------------------------------------ constructed cases
def hand_graph(name, labels, slots, contacts, groups=()):
    """A point-free slot graph: ``slots`` = (part, part it touches), ``contacts`` = slot pairs."""
    rng = np.random.default_rng(abs(hash(name)) % 2**32)
    slot_part = np.array([p for p, _ in slots], np.int64)
    n = len(labels)
    return SlotGraph(
        part_centres=np.zeros((n, 3)),
        part_extents=np.ones((n, 3)),
        part_labels=list(labels),
        part_meshes=[None] * n,
        part_sources=[(name, i) for i in range(n)],
        slot_part=slot_part,
        slot_other=np.array([o for _, o in slots], np.int64),
        features=rng.normal(size=(len(slots), 12)).astype(np.float32),
        slot_points=[],
        slot_dists=[],
        contact_edges=np.array(contacts, np.int64).reshape(-1, 2),
        part_edges=part_edges_for(slot_part),
        symmetry_groups=list(groups),
        name=name,
    )


def star():
    """A seat with two symmetric legs: bank entries 0 (seat, 2 slots), 1 and 2 (legs, 1 slot)."""
    return hand_graph(
        "star", ["seat", "leg", "leg"], [(0, 1), (0, 2), (1, 0), (2, 0)], [(0, 2), (1, 3)], [("translation", (1, 2))]
    )


def rod():
    """Two one-slot parts: entries 3 and 4 (not in any symmetry group)."""
    return hand_graph("rod", ["end", "end"], [(0, 1), (1, 0)], [(0, 1)])


def hub():
    """A part with two slots and two one-slot parts: entries 5 (hub), 6, 7."""
    return hand_graph("hub", ["hub", "a", "b"], [(0, 1), (0, 2), (1, 0), (2, 0)], [(0, 2), (1, 3)])


def twin():
    """Another symmetric pair on a base: entries 8 (base, 2 slots), 9 and 10 (one slot, in a group)."""
    return hand_graph(
        "twin", ["base", "post", "post"], [(0, 1), (0, 2), (1, 0), (2, 0)], [(0, 2), (1, 3)], [("translation", (1, 2))]
    )


def link():
    """A chain: entries 11 (end, 1 slot), 12 (link, 2 slots), 13 (end)."""
    return hand_graph("link", ["end", "link", "end"], [(0, 1), (1, 0), (1, 2), (2, 1)], [(0, 1), (2, 3)])


def pedestal():
    """A column with four feet in a quarter-turn group: entries 14 (column, 4 slots), 15 ... 18 (feet)."""
    return hand_graph(
        "pedestal",
        ["column"] + ["foot"] * 4,
        [(0, j) for j in range(1, 5)] + [(j, 0) for j in range(1, 5)],
        [(j, 4 + j) for j in range(4)],
        [("rotation-y4", (1, 2, 3, 4))],
    )


BANK = RetrievalBank([star(), rod(), hub(), twin(), link(), pedestal()])


class Scripted:
    """Answers module queries from three functions instead of networks."""

    def __init__(self, where, what, how=None):
        self.fns = {
            "where": where,
            "what": what,
            "how": how or (lambda g, v, cands: [np.ones((len(v), BANK.num_slots[c])) for c in cands]),
        }
        self.log = []

    def answer(self, kind, queries):
        self.log.append(kind)
        # a how query may carry the test-time decoy count (spsm.nn.how_decoys); a scripted how ignores it
        return [self.fns[kind](*(q[:3] if kind == "how" else q)) for q in queries]


class AcceptAll:
    def decision(self, graph):
        return 1.0


def first_free_where(p_first=0.9, p_more=0.1, count=1):
    """Pick the ``count`` lowest free slots: p_continue ``p_first`` before any pick, then p_more."""

    def where(graph, chosen):
        partner = np.zeros(graph.num_slots, bool)
        partner[np.asarray(graph.contact_edges).ravel()] = True
        logits = np.where(partner, -50.0, -np.arange(graph.num_slots, dtype=float))
        p = p_first if not chosen else (0.9 if len(chosen) < count else p_more)
        return p, logits

    return where


def nll_table(values, default=1000.0):
    out = np.full(len(BANK), default)
    for entry, v in values.items():
        out[entry] = v
    return lambda graph, v: out.copy()


def attempt(scorer, start, symmetry=True, duplicates=True, outliers=None, points_of=None, **options):
    opts = GenerationOptions(symmetry=symmetry, duplicates=duplicates, **options)
    a = Attempt(BANK, outliers or AcceptAll(), points_of, opts)
    return run_attempt(scorer, a, np.random.default_rng(0), start)


# ------------------------------------------------------------------------------ the rules as functions
def test_rule_thresholds_are_the_numbers_of_supplement_b():
    assert rules.WHERE_CONTINUE_MIN == 0.5 and rules.NLL_MARGIN == 60 and rules.NLL_MARGIN_SYMMETRY == 100
    assert rules.MAX_PARTS == 20 and rules.EDGE_THRESHOLD_OFFSET == 0.5
    assert rules.edge_threshold(1, 3) == pytest.approx(1 / 3.5)  # max(|V| + 1, |C|) = 3
    assert rules.edge_threshold(3, 3) == pytest.approx(1 / 4.5)  # max(4, 3) = 4
    assert rules.edge_threshold(2, 6) == pytest.approx(1 / 6.5)


def test_where_rule_just_below_and_at_one_half():
    assert rules.where_rejects(0.5 - 1e-9) and not rules.where_rejects(0.5) and not rules.where_rejects(0.5 + 1e-9)


def test_candidate_rule_just_above_and_below():
    t = rules.edge_threshold(2, 3)  # 1 / (3 + 0.5)
    assert rules.candidate_rejection(2, 3, [0.9, t - 1e-9]) == rules.WEAK_EDGE
    assert rules.candidate_rejection(2, 3, [0.9, t]) is None
    assert rules.candidate_rejection(3, 2, [1.0, 1.0]) == rules.FEWER_SLOTS
    assert rules.candidate_rejection(2, 2, [1.0, 1.0]) is None


def test_margin_and_part_count_just_above_and_below():
    nll = np.array([10.0, 70.0, 70.0 + 1e-9, 109.9])
    assert list(rules.within_margin(nll, rules.nll_margin(False))) == [True, True, False, False]
    assert list(rules.within_margin(nll, rules.nll_margin(True))) == [True, True, True, True]
    assert not rules.too_many_parts(20) and rules.too_many_parts(21)


# ------------------------------------------------------------------------------ the rules in the loop
def test_loop_rule_1_where_stop_just_below_one_half():
    below = attempt(Scripted(first_free_where(p_first=0.5 - 1e-6), nll_table({1: 0})), start=0)
    assert below.trace.end == rules.WHERE_STOP and not below.accepted and below.graph.num_parts == 1
    at = attempt(Scripted(first_free_where(p_first=0.5), nll_table({1: 0})), start=0)
    assert at.accepted and at.graph.num_parts == 3


def test_loop_rule_2_edge_probability_just_below_and_at_the_threshold():
    t = rules.edge_threshold(1, 2)  # |V| = 1 onto a 2-slot clique: 1 / 2.5
    for p_a, want in ((t - 1e-6, 12), (t, 5)):

        def how(graph, v, cands, p_a=p_a):
            # entry 5 (hub, 2 slots) gets p_a on its best pair; entry 12 (link, 2 slots) is fine
            return [np.array([[p_a, 0.0]]) if c == 5 else np.array([[0.9, 0.0]]) for c in cands]

        # start on a rod end (1 slot); the hub is the best candidate, the link second; then close with an end
        def what(graph, v):
            return nll_table({5: 0.0, 12: 1.0, 4: 2.0} if graph.num_parts == 1 else {4: 0.0})(graph, v)

        res = attempt(Scripted(first_free_where(), what, how), start=3)
        assert res.accepted
        step = res.trace.steps[0]
        assert step.chosen == want
        assert step.candidates[0].entry == 5
        assert step.candidates[0].reason == (rules.WEAK_EDGE if want == 12 else None)


def test_loop_rule_2_more_targets_than_clique_slots():
    # start on the seat, choose both of its slots at once: one-slot cliques cannot take them
    res = attempt(Scripted(first_free_where(count=2), nll_table({1: 0.0, 3: 0.5, 5: 1.0})), start=0)
    step = res.trace.steps[0]
    assert step.v_target == [0, 1]
    assert [c.reason for c in step.candidates if c.evaluated][:2] == [rules.FEWER_SLOTS, rules.FEWER_SLOTS]
    assert step.chosen == 5 and len(step.edges) == 2


def test_loop_rule_3_margin_just_inside_and_outside():
    def how(graph, v, cands):
        return [np.array([[0.0, 0.0]]) if c == 5 else np.array([[0.9, 0.9]]) for c in cands]

    for gap, accepted in ((60.0, True), (60.0 + 1e-6, False)):
        # start on a rod end: the hub (best) always fails rule 2; the link sits ``gap`` above it
        res = attempt(Scripted(first_free_where(), nll_table({5: 10.0, 12: 10.0 + gap}), how), start=3)
        step = res.trace.steps[0]
        if accepted:
            assert step.chosen == 12
        else:
            assert res.trace.end == rules.ALL_CANDIDATES_REJECTED and step.outcome == rules.ALL_CANDIDATES_REJECTED
            assert step.window == 1 and step.rejected == {rules.WEAK_EDGE: 1}


def test_loop_rule_3_margin_is_100_where_symmetry_is_involved():
    # start on the seat: its slot 0 touched leg 1 of the star's symmetry group
    def how(graph, v, cands):
        return [np.ones((1, 1)) for _ in cands]

    table = nll_table({3: 0.0, 1: 99.0, 2: 99.0})  # a rod end (no group) is best, legs 99 worse
    sym = attempt(Scripted(first_free_where(), table, how), start=0, symmetry=True)
    assert sym.trace.steps[0].symmetric and sym.trace.steps[0].margin == 100
    assert sym.trace.steps[0].chosen == 1  # a part from a symmetry group first (tier 1)
    plain = attempt(Scripted(first_free_where(), table, how), start=0, symmetry=False)
    assert plain.trace.steps[0].margin == 60 and plain.trace.steps[0].chosen == 3


def test_loop_rule_4_twenty_parts_kept_twenty_one_rejected():
    for cap_at, want in ((19, "complete"), (20, rules.TOO_MANY_PARTS)):

        def what(graph, v, cap_at=cap_at):
            # grow a chain with 2-slot links, then close it with a one-slot end
            return nll_table({13: 0.0} if graph.num_parts >= cap_at else {12: 0.0})(graph, v)

        res = attempt(Scripted(first_free_where(), what), start=11)
        assert res.trace.end == want
        assert res.trace.num_parts == (20 if want == "complete" else 21)


def test_how_module_skipped_when_both_sides_have_one_slot():
    scorer = Scripted(first_free_where(), nll_table({1: 0.0}))
    res = attempt(scorer, start=0)
    assert res.accepted and "how" not in scorer.log
    assert all(p == 1.0 for s in res.trace.steps for _, _, p in s.edges)


def test_no_duplicate_anywhere_excludes_the_source_shapes_already_used():
    table = nll_table({1: 0.0, 2: 0.0, 3: 5.0})
    res = attempt(Scripted(first_free_where(), table), start=0, duplicates=False, duplicate_scope="anywhere")
    sources = [BANK.source_name(e) for e in res.builder.part_bank]
    assert len(set(sources)) == len(sources)
    assert res.trace.steps[0].pool == len(BANK) - 3  # the star's three parts are out


def test_no_duplicate_bans_only_parts_of_one_source_attached_to_each_other():
    # hub (entry 5) has two free slots; its own parts (6, 7) score well but are banned at both of them;
    # the rod's ends (3, 4) score best.  Fig. 8d's rule lets the second rod end join the hub too (it
    # touches the hub, not the first rod end); the stricter "anywhere" reading bans the rod there.
    table = nll_table({3: 0.0, 4: 0.0, 6: 1.0, 7: 1.0, 11: 2.0})
    paper = attempt(Scripted(first_free_where(), table), start=5, duplicates=False)
    strict = attempt(Scripted(first_free_where(), table), start=5, duplicates=False, duplicate_scope="anywhere")
    assert [BANK.source_name(e) for e in paper.builder.part_bank] == ["hub", "rod", "rod"]
    assert [BANK.source_name(e) for e in strict.builder.part_bank] == ["hub", "rod", "link"]
    assert paper.trace.steps[0].pool == strict.trace.steps[0].pool == len(BANK) - 3  # the hub's three parts
    assert paper.trace.steps[1].pool == len(BANK) - 3 and strict.trace.steps[1].pool == len(BANK) - 5
    with pytest.raises(ValueError, match="duplicate_scope"):
        GenerationOptions(duplicate_scope="nowhere")


def test_rule_3_wide_window_for_every_candidate_or_symmetric_ones_only():
    # the seat's first slot held a leg of a symmetry group, so rule 3's margin is 100.  The hub (entry 5,
    # NLL 0) fails rule 2; the hub's part a (entry 6, NLL 70, in no symmetry group) lies beyond 60:
    # "all" tries it, "symmetric" (the official code's reading) keeps only symmetric candidates there.
    def how(graph, v, cands):
        return [np.full((len(v), BANK.num_slots[c]), 0.01 if c == 5 else 1.0) for c in cands]

    table = nll_table({5: 0.0, 6: 70.0})
    wide = attempt(Scripted(first_free_where(), table, how), start=0)
    narrow = attempt(Scripted(first_free_where(), table, how), start=0, wide_window="symmetric")
    assert wide.trace.steps[0].symmetric and wide.trace.steps[0].margin == 100
    assert wide.trace.steps[0].chosen == 6
    assert narrow.trace.steps[0].chosen is None and narrow.trace.end == rules.ALL_CANDIDATES_REJECTED
    assert [c.entry for c in narrow.trace.steps[0].candidates if c.evaluated] == [5]
    with pytest.raises(ValueError, match="wide_window"):
        GenerationOptions(wide_window="some")


def test_sibling_copies_beyond_rule_3s_margin_only_with_the_option():
    # start from one of the star's legs: the seat joins it, and the seat's other slot held the leg's
    # group mate in the source.  The star's legs score 150 there, beyond rule 3's margin of 100 above the
    # twin's posts (0, tier 1): the paper's loop takes a post; sibling_copies tries the leg's own group first.
    table = nll_table({0: 0.0, 9: 0.0, 10: 0.0, 1: 150.0, 2: 150.0})
    paper = attempt(Scripted(first_free_where(), table), start=1)
    copies = attempt(Scripted(first_free_where(), table), start=1, sibling_copies=True)
    for res in (paper, copies):
        assert res.accepted and res.builder.part_bank[:2] == [1, 0]
        assert res.trace.steps[1].siblings == [1] and res.trace.steps[1].margin == 100
    assert paper.trace.steps[1].chosen == 9
    assert copies.trace.steps[1].chosen in (1, 2)
    assert copies.trace.steps[1].window == paper.trace.steps[1].window + 2
    # no sibling (the first step): the option changes nothing
    assert copies.trace.steps[0].window == paper.trace.steps[0].window


def test_symmetric_siblings_come_first():
    # seat + leg on slot 0; for slot 1 the twin's posts (tier 1) score best, the star's other leg worse
    table = nll_table({1: 0.0, 9: 1.0, 10: 1.0, 2: 50.0})
    res = attempt(Scripted(first_free_where(), table), start=0)
    first, second = res.trace.steps
    assert first.chosen == 1 and second.siblings == [1]
    assert second.chosen in (1, 2)  # the sibling itself or its group mate (tier 0)
    assert second.candidates[0].tier == TIER_SIBLING_GROUP


def test_turned_copies_come_from_the_group_not_the_same_mesh_again():
    # translation group (the star's legs): the same leg may stand at every slot
    # rotation group (the pedestal's feet): each foot slot gets another member of the group,
    # even though foot 15 keeps the best NLL, because assembly cannot turn a part
    res = attempt(Scripted(first_free_where(), nll_table({15: 0.0, 16: 1.0, 17: 2.0, 18: 3.0})), start=14)
    assert res.accepted and res.builder.part_bank == [14, 15, 16, 17, 18]
    assert [s.siblings for s in res.trace.steps] == [[], [15], [15, 16], [15, 16, 17]]
    plain = attempt(
        Scripted(first_free_where(), nll_table({15: 0.0, 16: 1.0, 17: 2.0, 18: 3.0})), start=14, symmetry=False
    )
    assert plain.builder.part_bank == [14, 15, 15, 15, 15]


# ------------------------------------------------------------------------------ symmetry helpers
def test_group_tiers_and_chamfer_tiers():
    cands = np.array([1, 2, 3, 9])
    assert list(group_tiers(cands, BANK, set())) == [TIER_IN_GROUP, TIER_IN_GROUP, TIER_OTHER, TIER_IN_GROUP]
    assert list(group_tiers(cands, BANK, {1})) == [TIER_SIBLING_GROUP, TIER_SIBLING_GROUP, TIER_OTHER, TIER_IN_GROUP]
    feet = np.array([15, 16, 17, 18, 3])
    assert list(group_tiers(feet, BANK, {15}, used=[14, 15])) == [TIER_IN_GROUP] + [TIER_SIBLING_GROUP] * 3 + [
        TIER_OTHER
    ]
    assert list(group_tiers(np.array([3, 4]), BANK, {3})) == [TIER_SIBLING_GROUP, TIER_OTHER]  # no group: itself
    rng = np.random.default_rng(0)
    leg = rng.uniform([-0.05, 0, -0.05], [0.05, 1, 0.05], size=(128, 3))
    mirrored = leg * [-1, 1, 1] + [3, 0, 0]  # a mirror image elsewhere: symmetric
    fat = leg * [3, 1, 3]  # a thicker leg: not
    points = {3: mirrored, 4: fat, 1: leg}
    turned = np.stack([leg[:, 2], leg[:, 1], -leg[:, 0]], 1)  # a quarter turn about y
    assert symmetric_chamfer(leg, mirrored) < 1e-6 and symmetric_chamfer(leg, turned) < 1e-6
    assert symmetric_chamfer(leg, fat) > 0.05
    approx = ApproxSymmetry(BANK, points.__getitem__)
    assert list(approx.tiers(np.array([3, 4]), {1})) == [TIER_CHAMFER, TIER_OTHER]
    assert list(approx.tiers(np.array([4, 3]), {1})) == [TIER_OTHER, TIER_CHAMFER]  # from the kept answers


# ------------------------------------------------------------------------------ OCSVM features
def test_ocsvm_features_of_a_hand_drawn_graph():
    # 0 - 1 - 2, 1 - 3 - 4  (N = 5)
    f = graph_features(5, [(0, 1), (1, 2), (1, 3), (3, 4)])
    degree = [3, 1, 1, 0]  # parts 0, 2, 4 have degree 1; part 3 degree 2; part 1 degree 3
    within_two = [0, 1, 2, 2]  # part 4 reaches 2 parts within distance 2; 0, 2 reach 3; 1, 3 reach 4
    furthest = [0, 2, 3, 0]  # eccentricity 2 for parts 1 and 3, 3 for parts 0, 2, 4
    assert f.tolist() == degree + within_two + furthest
    assert len(f) == 3 * (5 - 1)


def test_ocsvm_features_count_a_pair_once_and_refuse_disconnected_graphs():
    assert graph_features(2, [(0, 1), (1, 0), (0, 1)]).tolist() == [2, 2, 2]
    with pytest.raises(ValueError, match="not connected"):
        graph_features(3, [(0, 1)])


def test_ocsvm_flags_about_one_percent_of_training_graphs_and_unusual_structures():
    from spsm.slots.cache import toy_graphs

    graphs = toy_graphs("chair", "train")
    model = OutlierModel(graphs)
    assert model.sizes == sorted({g.num_parts for g in graphs})
    flagged = np.mean([model.is_outlier(g) for g in graphs])
    assert flagged <= 0.05
    # the same fit twice gives the same decisions (refitting at load time is deterministic)
    again = OutlierModel(graphs)
    assert [model.decision(g) for g in graphs[:20]] == [again.decision(g) for g in graphs[:20]]
    # a 10-part chair where every part touches part 0 only: a structure no chair has
    n = 10
    spokes = hand_graph(
        "spokes",
        ["p"] * n,
        [(0, j) for j in range(1, n)] + [(j, 0) for j in range(1, n)],
        [(j - 1, n - 1 + j - 1) for j in range(1, n)],
    )
    assert model.decision(spokes) < 0 and model.is_outlier(spokes)
    assert model.decision(hand_graph("odd", ["p"] * 2, [(0, 1), (1, 0)], [(0, 1)])) is None  # no 2-part chairs
