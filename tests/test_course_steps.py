"""Step-scope exercises: the student's step replayed beside the package's loop from the same seed."""

import json
from pathlib import Path

import numpy as np
import pytest
import torch

from spsm.course import check, exercises


# -- 06: one generation step (Sec. 5, supp. C), written from the rules' text ------------------------------------
def generation_step(tools, graph, free):  # rules 1-3 as supp. C states them, Python lists throughout
    from spsm.generate import rules
    from spsm.nn.how import one_to_one

    chosen = []
    while True:
        p_continue, logits = tools.where(graph, chosen)
        if not chosen and p_continue < 0.5:  # rule 1: only before the first pick
            return rules.WHERE_STOP
        if chosen and p_continue < 0.5:
            break
        open_slots = [f for f in free if f not in chosen]
        chosen.append(max(open_slots, key=lambda f: logits[f]))
        if len(chosen) == len(free):
            break
    v = sorted(chosen)
    nll = tools.what(graph, v)
    best = min(nll)
    for entry in sorted((e for e in range(len(nll)) if nll[e] <= best + 60), key=lambda e: nll[e]):
        n = tools.num_slots(entry)
        if len(v) > n:  # rule 2: fewer slots than targets
            continue
        p = [[1.0]] if len(v) == 1 and n == 1 else tools.how(graph, v, entry)
        pairs = one_to_one(np.asarray(p))
        if all(p[r][c] >= 1 / (max(len(v) + 1, n) + 0.5) for r, c in pairs):
            return v, entry, [(v[r], c) for r, c in pairs]
    return rules.ALL_CANDIDATES_REJECTED  # rule 3


def generation_step_arrays(tools, graph, free):  # the rules module's functions, numpy arrays returned
    from spsm.generate import rules
    from spsm.nn.how import one_to_one

    chosen = []
    while len(chosen) < len(free):
        p_continue, logits = tools.where(graph, chosen)
        if not chosen and rules.where_rejects(p_continue):
            return rules.WHERE_STOP
        if chosen and p_continue < rules.WHERE_CONTINUE_MIN:
            break
        rest = np.setdiff1d(free, chosen)
        chosen.append(int(rest[np.argmax(logits[rest])]))
    v = np.sort(chosen)
    nll = tools.what(graph, v)
    window = np.flatnonzero(rules.within_margin(nll, rules.nll_margin(False)))
    for entry in window[np.argsort(nll[window], kind="stable")]:
        n = tools.num_slots(entry)
        if rules.too_few_slots(len(v), n):
            continue
        p = np.ones((1, 1)) if len(v) == n == 1 else tools.how(graph, v, entry)
        pairs = np.array(one_to_one(p))
        if rules.candidate_rejection(len(v), n, p[pairs[:, 0], pairs[:, 1]]) is None:
            return v, entry, np.stack([v[pairs[:, 0]], pairs[:, 1]], 1)
    return rules.ALL_CANDIDATES_REJECTED


def generation_slip(
    rule1_always=False,
    no_window=False,
    bank_order=False,
    no_plus1=False,
    skip_fewer=False,
    edges="one-to-one",
    margin=60.0,
    continue_at_most=False,
    repick=False,
    any_slot=False,
    window_below=False,
    edge_above=False,
):
    from spsm.generate import rules
    from spsm.nn.how import one_to_one

    def step(tools, graph, free):
        chosen = []
        while True:
            p_continue, logits = tools.where(graph, chosen)
            low = p_continue <= 0.5 if continue_at_most else p_continue < 0.5
            if (rule1_always or not chosen) and low:
                return rules.WHERE_STOP
            if chosen and low:
                break
            rest = list(free) if repick else [f for f in free if f not in chosen]
            chosen.append(int(np.argmax(logits)) if any_slot else rest[int(np.argmax(logits[rest]))])
            if len(chosen) == len(free):
                break
        v = sorted(chosen)
        nll = tools.what(graph, v)
        inside = nll < nll.min() + margin if window_below else nll <= nll.min() + margin
        order = range(len(nll)) if no_window else np.flatnonzero(inside)
        if not bank_order:
            order = sorted(order, key=lambda e: nll[e])
        for entry in order:
            n = tools.num_slots(entry)
            if len(v) > n and not skip_fewer:
                continue
            p = np.ones((1, 1)) if len(v) == n == 1 else tools.how(graph, v, entry)
            if edges == "row-wise":  # each target slot's most probable clique slot, shared or not
                pairs = [(r, int(np.argmax(p[r]))) for r in range(len(p))]
            elif edges == "greedy":  # row by row, each taking the best clique slot still free
                pairs, used = [], set()
                for r in range(len(p)):
                    free_cols = [c for c in np.argsort(-p[r]) if c not in used]
                    if free_cols:
                        pairs.append((r, int(free_cols[0])))
                        used.add(int(free_cols[0]))
            else:
                pairs = one_to_one(p)
            threshold = 1 / (max(len(v) + (0 if no_plus1 else 1), n) + 0.5)
            if all((p[r, c] > threshold) if edge_above else (p[r, c] >= threshold) for r, c in pairs):
                return v, int(entry), [(v[r], c) for r, c in pairs]
        return rules.ALL_CANDIDATES_REJECTED

    return step


@pytest.mark.parametrize("right", [generation_step, generation_step_arrays])
def test_a_right_generation_step_passes(capsys, right):
    assert check("generation-step", right) is True, capsys.readouterr().out


@pytest.mark.parametrize(
    "slip",
    [
        {"rule1_always": True},  # rule 1 after picks too: a stop after a pick rejects the graph
        {"no_window": True},  # candidates beyond rule 3's margin
        {"bank_order": True},  # the window in bank order, not NLL order
        {"no_plus1": True},  # rule 2's threshold 1 / (max(|V|, |C|) + 0.5)
        {"skip_fewer": True},  # rule 2's |V_target| > |C_target| test skipped
        {"edges": "greedy"},  # row by row instead of the best one-to-one assignment
        {"edges": "row-wise"},  # each row's argmax, two target slots may share a clique slot
        {"any_slot": True},  # the best logit of all slots, free or not
    ],
    ids=lambda d: next(iter(d)) if "edges" not in d else d["edges"],
)
def test_a_generation_slip_fails_with_a_sentence(capsys, slip):
    assert check("generation-step", generation_slip(**slip)) is False
    out = capsys.readouterr().out
    (sentence,) = out.rstrip("\n").split("\n")  # one sentence, ending with how to ask for a hint
    assert sentence.startswith("generation-step — ") and "step" in sentence, out
    assert sentence.endswith("— spsm.course.hint('generation-step', 1) gives a hint."), out


BOUNDARY_SLIPS = {  # a slip on a rule's boundary, and the crafted step its message must name
    "margin": (100.0, "rule 3: an NLL exactly 100 above the best"),
    "continue_at_most": (True, "rule 1: p_continue exactly 0.5 before any pick"),
    "repick": (True, "picking: the highest logit on a slot already chosen"),
    "window_below": (True, "rule 3: an NLL exactly 60 above the best"),
    "edge_above": (True, "rule 2: an edge exactly at the threshold"),
}


@pytest.mark.parametrize("slip", list(BOUNDARY_SLIPS))
def test_a_slip_on_a_rules_boundary_fails_naming_the_rule(capsys, slip):
    value, named = BOUNDARY_SLIPS[slip]
    assert check("generation-step", generation_slip(**{slip: value})) is False
    out = capsys.readouterr().out
    assert named in out.splitlines()[0] and out.startswith("generation-step — "), out


def test_wrong_generation_forms_get_a_sentence(capsys):
    assert check("generation-step", lambda tools, graph, free: None) is False
    assert "your step returned None" in capsys.readouterr().out
    assert check("generation-step", lambda tools, graph, free: (free, 0)) is False
    assert "your step returned a tuple of 2 items" in capsys.readouterr().out
    assert check("generation-step", lambda tools, graph: "where-stop") is False
    assert "raised TypeError" in capsys.readouterr().out
    assert check("generation-step", lambda tools, graph, free: "stop") is False
    assert "your step ends with 'stop'" in capsys.readouterr().out


# -- 07: the optimizer loop (Sec. 6) ---------------------------------------------------------------------------
def optimize(graph, t0, config):  # the schedule as Sec. 6 states it: translation only, then turns, scale first
    from spsm.assembly.objective import reference_matches, reference_objective, scale_prior

    t = t0.detach().clone().requires_grad_(True)
    s = torch.ones_like(t, requires_grad=True)
    adam_t = torch.optim.Adam([t], lr=config.learning_rate)
    adam_s = torch.optim.Adam([s], lr=config.learning_rate)
    for it in range(config.translation_iterations + config.alternating_iterations):
        turn = (it - config.translation_iterations) // config.alternate_every
        moving = adam_t if it < config.translation_iterations or turn % 2 == 1 else adam_s
        matches = reference_matches(graph, t, s)
        loss = reference_objective(graph, t, s, matches) + scale_prior(s, config.scale_prior_weight).sum()
        adam_t.zero_grad(set_to_none=True)
        adam_s.zero_grad(set_to_none=True)
        loss.backward()
        moving.step()
        with torch.no_grad():
            s.clamp_(min=config.min_scale)
    return t.detach().numpy(), s.detach().numpy()


def optimize_with_phase(graph, t0, config):  # the package's schedule functions, tensors returned
    from spsm.assembly.objective import reference_matches, reference_objective, scale_prior
    from spsm.assembly.schedule import phase, total_iterations

    t, s = t0.clone().requires_grad_(), torch.ones_like(t0).requires_grad_()
    opts = {
        "translation": torch.optim.Adam([t], config.learning_rate),
        "scale": torch.optim.Adam([s], config.learning_rate),
    }
    for it in range(total_iterations(config)):
        opt = opts[phase(it, config)]
        opt.zero_grad()
        loss = reference_objective(graph, t, s, reference_matches(graph, t, s))
        (loss + scale_prior(s, config.scale_prior_weight).sum()).backward()
        opt.step()
        s.data.clamp_(min=config.min_scale)
    return t, s


def assembly_slip(
    no_schedule=False,
    scale_first=False,
    no_prior=False,
    match_once=False,
    no_zero=False,
    no_clamp=False,
    one_adam=False,
    turns_swapped=False,
    double_lr=False,
):
    from spsm.assembly.objective import reference_matches, reference_objective, scale_prior
    from spsm.assembly.schedule import phase, total_iterations

    def loop(graph, t0, config):
        t, s = t0.clone().requires_grad_(), torch.ones_like(t0).requires_grad_()
        lr = config.learning_rate * (2 if double_lr else 1)
        adam_t, adam_s = torch.optim.Adam([t], lr), torch.optim.Adam([s], lr)
        if one_adam:  # one optimiser over both, stepped at every iteration
            adam_t = adam_s = torch.optim.Adam([t, s], config.learning_rate)
        matches = None
        for it in range(total_iterations(config)):
            if matches is None or not match_once:
                matches = reference_matches(graph, t, s)
            loss = reference_objective(graph, t, s, matches)
            if not no_prior:
                loss = loss + scale_prior(s, config.scale_prior_weight).sum()
            translating = phase(it, config) == "translation"
            if turns_swapped and it >= config.translation_iterations:  # the turns translation first
                translating = not translating
            if no_schedule or (scale_first and translating):
                moving = [adam_t, adam_s]
            else:
                moving = [adam_t if translating else adam_s]
            for opt in moving if not no_zero else []:
                opt.zero_grad()
            loss.backward()
            for opt in moving:
                opt.step()
            if not no_clamp:
                with torch.no_grad():
                    s.clamp_(min=config.min_scale)
        return t.detach(), s.detach()

    return loop


@pytest.mark.parametrize("right", [optimize, optimize_with_phase])
def test_a_right_assembly_loop_passes(capsys, right):
    assert check("assembly-loop", right) is True, capsys.readouterr().out


ASSEMBLY_SLIPS = {  # each slip, and what its message must name
    "no_schedule": "stepped the scales too",  # both optimisers stepped at every iteration
    "scale_first": "(a translation step): your loop stepped the scales too",
    "one_adam": "one optimiser holds both t and s",
    "no_prior": "prior: your loss has no scale_prior",
    "match_once": "matching: at iteration 1 your objective used matches searched at iteration 0",
    "no_zero": "iteration 1 (a translation step): the gradient of the translations",
    "no_clamp": "clamp: after iteration",
    "turns_swapped": "iteration 60 (a scale step): your loop stepped the translations too",
    "double_lr": "iteration 0 (a translation step): from spsm's pose your step leads to other translations",
}


@pytest.mark.parametrize("slip", list(ASSEMBLY_SLIPS))
def test_an_assembly_slip_fails_naming_where(capsys, slip):
    assert check("assembly-loop", assembly_slip(**{slip: True})) is False
    out = capsys.readouterr().out
    assert out.startswith("assembly-loop — on table-test-") and ASSEMBLY_SLIPS[slip] in out, out
    assert out.rstrip().endswith("spsm.course.hint('assembly-loop', 1) gives a hint."), out


def test_wrong_assembly_forms_get_a_sentence(capsys):
    assert check("assembly-loop", lambda graph, t0, config: t0) is False
    assert "not (t, s)" in capsys.readouterr().out
    assert check("assembly-loop", lambda graph, t0, config: (t0, "scales")) is False
    assert "a str as the scales" in capsys.readouterr().out
    assert check("assembly-loop", lambda graph, t0: (t0, t0)) is False
    assert "raised TypeError" in capsys.readouterr().out


def test_the_new_steps_are_listed():
    listed = {(e.id, e.notebook, e.scope) for e in exercises()}
    assert {("generation-step", "06", "step"), ("assembly-loop", "07", "step")} <= listed


@pytest.mark.parametrize(
    "exercise_id, notebook",
    [("generation-step", "06_generation_and_outliers"), ("assembly-loop", "07_assembly_optimizer")],
)
def test_the_notebook_saves_what_an_unanswered_check_prints(capsys, exercise_id, notebook):
    path = Path(__file__).resolve().parents[1] / "notebooks" / f"{notebook}.ipynb"
    (cell,) = [
        c for c in json.loads(path.read_text())["cells"] if f'check("{exercise_id}", answer)' in "".join(c["source"])
    ]
    assert "answer = None" in "".join(cell["source"])
    assert check(exercise_id, None) is False
    assert capsys.readouterr().out == "".join(cell["outputs"][0]["text"])
    assert cell["outputs"][1]["data"]["text/plain"] == ["False"]
