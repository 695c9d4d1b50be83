"""The attempt loop (notebook 06): right loops written three ways pass, each slip fails naming where and how."""

import pytest

from spsm.course import check, exercises
from spsm.course.checks import answers
from spsm.generate import rules


def bounded_loop(tools, rng, step):  # a for loop that cannot run forever, the end decided at one place
    graph = tools.new_graph("mine")
    first = rng.integers(0, tools.bank_size)
    graph.add_part(int(first), tools.clique(first))
    end = None
    for _ in range(10 * tools.max_parts):
        if graph.complete():
            break
        out = step(tools, graph.graph(), list(graph.unattached()))
        if isinstance(out, str):
            end = out
            break
        targets, entry, edges = out
        slots = graph.add_part(int(entry), tools.clique(entry))
        for a, c in edges:
            graph.connect(int(a), int(slots[c]))
        if graph.num_parts > tools.max_parts:
            end = rules.TOO_MANY_PARTS
            break
    if end is None:
        score = tools.outlier_score(graph.graph())
        end = rules.UNSEEN_SIZE if score is None else (rules.OUTLIER if score < 0 else "complete")
    return graph, end


def recursive_loop(tools, rng, step):  # the growth as a recursion, the OCSVM as is_outlier-style tests
    graph = tools.new_graph()
    entry = int(rng.integers(tools.bank_size))
    graph.add_part(entry, tools.clique(entry))

    def grow():
        if graph.complete():
            score = tools.outlier_score(graph.graph())
            if score is None:
                return "outlier-unseen-size"
            return "complete" if score >= 0 else "outlier"
        found = step(tools, graph.graph(), [int(s) for s in graph.unattached()])
        if isinstance(found, str):
            return found
        new = graph.add_part(found[1], tools.clique(found[1]))
        for target, k in found[2]:
            graph.connect(target, new[k])
        return "too-many-parts" if graph.num_parts > tools.max_parts else grow()

    return graph, grow()


def _variant(**change):
    """The answer key's loop with one rule changed (each a slip a student makes)."""

    def attempt(tools, rng, step):
        graph = tools.new_graph()
        start = 0 if change.get("start_zero") else int(rng.integers(tools.bank_size))
        graph.add_part(start, tools.clique(start))
        while not graph.complete():
            found = step(tools, graph.graph(), [int(f) for f in graph.unattached()])
            if isinstance(found, str):
                return graph, found
            v_target, entry, edges = found
            new = graph.add_part(entry, tools.clique(entry))
            for target, clique_slot in edges:
                graph.connect(target, new[clique_slot] if not change.get("raw_slot") else clique_slot)
            limit = tools.max_parts - 1 if change.get("at_limit") else tools.max_parts
            if not change.get("no_rule4") and graph.num_parts > limit:
                return graph, rules.TOO_MANY_PARTS
        score = tools.outlier_score(graph.graph())
        if score is None:
            return graph, "complete" if change.get("unseen_ok") else rules.UNSEEN_SIZE
        bad = score <= 0 if change.get("le") else score < 0
        return (graph.graph() if change.get("snapshot") else graph), rules.OUTLIER if bad else "complete"

    return attempt


SLIPS = {
    "start from entry 0": (_variant(start_zero=True), "starts from bank entry 0"),
    "rule 4 at max_parts itself": (_variant(at_limit=True), "max_parts = 13"),
    "no rule 4": (_variant(no_rule4=True), "max_parts = 12"),
    "an OCSVM score of 0 taken as an outlier": (_variant(le=True), "ends with 'outlier'"),
    "no OCSVM taken as accepted": (_variant(unseen_ok=True), "no OCSVM"),
    "a snapshot returned for the graph": (_variant(snapshot=True), "return (graph, end)"),
}


def clique_index_as_slot(tools, rng, step):  # the clique slot index used as if it were a slot id of G'
    return _variant(raw_slot=True)(tools, rng, step)


@pytest.mark.parametrize("right", [answers.attempt, bounded_loop, recursive_loop], ids=lambda f: f.__name__)
def test_right_loops_pass(capsys, right):
    assert check("attempt-loop", right) is True, capsys.readouterr().out


@pytest.mark.parametrize("slip", list(SLIPS), ids=list(SLIPS))
def test_each_slip_fails_naming_the_case(capsys, slip):
    answer, says = SLIPS[slip]
    assert check("attempt-loop", answer) is False
    out = capsys.readouterr().out
    assert out.startswith("attempt-loop — ") and says in out, out


def test_a_slot_index_for_a_slot_id_is_refused(capsys):
    assert check("attempt-loop", clique_index_as_slot) is False
    assert capsys.readouterr().out.startswith("attempt-loop — ")


def test_the_attempt_loop_is_listed_in_06_after_the_step():
    ids = [(e.id, e.notebook) for e in exercises()]
    assert ids.index(("attempt-loop", "06")) == ids.index(("generation-step", "06")) + 1
