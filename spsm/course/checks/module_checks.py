"""Module-scope exercises: the student's encoder and where / what / how modules checked against the package's.

The student subclasses a scaffold (``spsm/course/checks/scaffolds.py``) and writes the methods that hold the module's
equations.  ``check("where-module", MyWhere)`` then

1. builds the student's class with the shipped checkpoint's configuration and loads the shipped weights
   into it (the parameter names are the scaffold's, so they must load);
2. runs the student's module and the package's on the same seeded test steps of the toy chairs and compares
   every probe in order (forward values, the loss, its gradient, the test-time choice), naming the first
   that differs;

and ``train_live(name, module_class=MyWhere)`` trains it from the same seed as the package's (notebooks 03-05
print both runs' metrics side by side).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator

import numpy as np
import torch

from .encoder_checks import encoder_probes
from .kinds import ModuleExercise
from .values import NoGradient, gradient, tensor_difference

PROBE_STEPS = 12  # seeded test steps per check: a few seconds, and multi-slot targets among them


def _chair_setup(seed: int):
    from ...metrics.protocol import test_steps
    from ...nn.checkpoint_path import checkpoint_path
    from ...nn.modules_io import load_modules
    from ...slots.cache import toy_graphs
    from ...train.loop import bank_of

    modules, mc, _ = load_modules(checkpoint_path("chair"))
    graphs = toy_graphs("chair", "test")
    steps = test_steps(graphs, 200)
    rng = np.random.default_rng(seed)
    # the first two multi-slot steps (the back rail of notebooks 03-05, whose slat rows tie), two more at random
    multi = [s for s in steps if len(s.target_slots) > 1]
    picked = list(rng.choice(len(steps), PROBE_STEPS - 4, replace=False))
    chosen = (
        [steps[int(i)] for i in sorted(picked)]
        + multi[:2]
        + [multi[2 + int(i)] for i in rng.choice(len(multi) - 2, 2, replace=False)]
    )
    return modules, mc, chosen, bank_of(graphs)


# ------------------------------------------------------------------------------ probes: (name, thunk) in order
def _factor_inputs(seed: int):
    """Seeded logits for ``factor_nll`` alone, far from a trained module's (p_continue near 1 would hide a
    forgotten -log p_continue): (continue logit, candidates' logits, target) per case."""
    g = torch.Generator().manual_seed(seed)
    cases = []
    for n in (1, 3, 5):
        cont, logits = torch.randn((), generator=g) * 2, torch.randn(n, generator=g) * 2
        cases += [(cont, logits, None), (cont, logits, n - 1)]
    return cases


def _where_probes(m, steps, bank, seed) -> Iterator[tuple[str, Callable]]:
    for j, (cont, logits, target) in enumerate(_factor_inputs(seed)):
        kind = "the stop, -log(1 - p_continue)" if target is None else f"a pick (target {target} of {len(logits)})"
        yield (
            f"factor_nll for {kind} on seeded logits (case {j + 1}: cont = {float(cont):.2f})",
            lambda c=cont, x=logits, t=target: m.factor_nll(c.clone(), x.clone(), t),
        )
    everyone = (
        [s.graph for s in steps],
        [s.partial_slots for s in steps],
        [[{int(v): i for i, v in enumerate(s.partial_slots)}[int(s.target_slots[0])]] for s in steps],
    )
    batch = lambda: m.score(*everyone)  # noqa: E731  (every graph in one batch: per-graph indexing shows)
    together = f"of all {len(steps)} test steps in one batch, one slot chosen"
    yield f"the continue logits (heads) {together}", lambda: batch()[0]
    yield f"the next logits (heads) {together}", lambda: batch()[1]
    for k, s in enumerate(steps):
        local = {int(v): i for i, v in enumerate(s.partial_slots)}
        for i in range(len(s.target_slots) + 1):
            chosen = [local[int(v)] for v in s.target_slots[:i]]
            out = lambda s=s, chosen=chosen: m.score([s.graph], [s.partial_slots], [chosen])  # noqa: E731
            yield f"the continue logit (heads) on test step {k} with {i} target slot(s) chosen", lambda o=out: o()[0]
            yield f"the next logits (heads) on test step {k} with {i} target slot(s) chosen", lambda o=out: o()[1]
    yield "the loss over every factor (factor_nll)", lambda: m.loss(steps, np.random.default_rng(seed), "all")
    yield "the loss from one factor per step", lambda: m.loss(steps, np.random.default_rng(seed), "one")
    yield (
        "the loss's gradient for f_next's first layer",
        lambda: gradient(m.loss(steps, np.random.default_rng(seed), "all"), m, "f_next.0.weight"),
    )
    for k, s in enumerate(steps):
        yield (
            f"the MAP selection on test step {k}, given its first target slot",
            lambda s=s: torch.tensor(sorted(m.select(s.graph, s.partial_slots, s.unattached(), s.target_slots[0])[0])),
        )


def _what_probes(m, steps, bank, seed) -> Iterator[tuple[str, Callable]]:
    names = ("log pi", "mu", "log sigma")
    for j, name in enumerate(names):
        yield f"the mixture's {name} (mixture_head) on the {len(steps)} test steps", lambda j=j: m.mixture(steps)[j]
    sub = bank[:200]

    def bank_nll(k):
        mix = m.mixture(steps[k : k + 1])
        x = m.embed(sub)
        return m.nll(tuple(t.expand(len(sub), *t.shape[1:]) for t in mix), x)

    for k in range(min(3, len(steps))):
        yield f"the bank NLL l(X_C) of 200 cliques under test step {k}'s mixture (nll)", lambda k=k: bank_nll(k)
    loss = lambda use: m.loss(steps, bank, np.random.default_rng(seed), 32, use)  # noqa: E731
    yield "the triplet loss over the semi-hard negatives (negatives_loss, use='all')", lambda: loss("all")
    yield "the triplet loss over every negative (negatives_loss, use='mean')", lambda: loss("mean")
    yield "the loss's gradient for the MDN's last layer", lambda: gradient(loss("all"), m, "mdn.5.weight")


def _how_probes(m, steps, bank, seed) -> Iterator[tuple[str, Callable]]:
    for k, s in enumerate(steps):
        clique = s.graph.clique(s.target_part)
        yield (
            f"the pair logits (edge_logits) on test step {k}",
            lambda s=s, c=clique: m.pair_logits([s.graph], [s.partial_slots], [s.target_slots], [c])[0],
        )
    loss = lambda: m.loss(steps, np.random.default_rng(seed), 2)  # noqa: E731
    yield "the loss (edge_loss) with two extra unattached slots per step", loss
    yield "the loss's gradient for f_edge's first layer", lambda: gradient(loss(), m, "f_edge.0.weight")
    yield from _how_assign_probes(m, steps, bank, seed)
    for k, s in enumerate(steps):
        clique = s.graph.clique(s.target_part)
        yield (
            f"the MAP edges (assign) on test step {k}",
            lambda s=s, c=clique: torch.tensor(sorted(m.attach(s.graph, s.partial_slots, s.target_slots, c)[0])),
        )


def _how_assign_probes(m, steps, bank, seed) -> Iterator[tuple[str, Callable]]:
    """``assign`` on matrices where the sum of p and the sum of log p, or greedy rows, choose differently."""
    rng = np.random.default_rng(seed)
    mats = [np.array([[0.9, 0.1], [0.8, 0.01]]), np.array([[0.5, 0.45, 0.05], [0.5, 0.05, 0.45]])]
    mats += [rng.uniform(0.01, 1.0, (r, r + int(rng.integers(0, 2)))) for r in (2, 3, 3, 4)]
    for p in mats:
        shown = np.array2string(p, precision=2, separator=", ").replace("\n", "")
        yield (
            f"the MAP edges (assign) on the matrix {shown}",
            lambda p=p: torch.tensor(sorted((int(a), int(b)) for a, b in m.assign(p))),
        )


PROBES = {"encoder": encoder_probes, "where": _where_probes, "what": _what_probes, "how": _how_probes}


def package_class(module: str) -> type:
    """spsm's own class of a module exercise (a student's class overrides its methods)."""
    from ...nn.build import CLASSES
    from ...nn.encoder import SlotGraphEncoder

    return SlotGraphEncoder if module == "encoder" else CLASSES[module]


def build_student(module: str, mc, cls) -> torch.nn.Module:
    """The student's class built with the shipped configuration: the where module's encoder (ten rounds, one
    highlight bit) for the encoder exercise, else the module itself (``build_module``)."""
    from ...nn.build import build_module

    if module == "encoder":
        return cls(mc.rounds, highlight=1, node_dim=mc.node_dim, graph_dim=mc.graph_dim)
    return build_module(module, mc, cls)


def shipped_part(modules: dict, module: str) -> torch.nn.Module:
    """spsm's trained counterpart of the student's class: the where module's encoder, or the module."""
    return modules["where"].encoder if module == "encoder" else modules[module]


def check_module(ex: ModuleExercise, answer, seed: int = 0, say=print) -> bool:
    from .scaffolds import HOOKS, SCAFFOLDS

    scaffold = SCAFFOLDS[ex.module]
    if not isinstance(answer, type):
        say(f"{ex.id} — check takes your class itself (e.g. MyWhere), not {type(answer).__name__}.")
        return False
    if not issubclass(answer, scaffold):
        base = scaffold.__name__
        say(f"{ex.id} — build your class on spsm.course.{base}: class {answer.__name__}({base}).")
        return False
    for hook in HOOKS[ex.module]:
        if getattr(answer, hook) in (getattr(scaffold, hook), getattr(package_class(ex.module), hook)):
            say(f"{ex.id} — your class does not write {hook} yet.\nHint: {ex.hint}")
            return False
    modules, mc, steps, bank = _chair_setup(seed)
    reference = shipped_part(modules, ex.module)
    try:
        torch.manual_seed(seed)
        mine = build_student(ex.module, mc, answer)
    except Exception as exc:
        say(f"{ex.id} — building your class raised {type(exc).__name__}: {exc}")
        return False
    try:
        mine.load_state_dict(reference.state_dict())
    except RuntimeError as exc:
        first = [line.strip() for line in str(exc).splitlines()[1:2]] or [str(exc)]
        say(f"{ex.id} — the shipped weights do not load into your module (keep the scaffold's parameters): {first[0]}")
        return False
    mine.eval()
    count = 0
    for (name, thunk), (_, want_thunk) in zip(
        PROBES[ex.module](mine, steps, bank, seed), PROBES[ex.module](reference, steps, bank, seed)
    ):
        want = want_thunk()
        try:
            got = thunk()
        except NoGradient:
            say(f"{ex.id} — your loss carries no gradient (numpy, .item() or .detach() inside it?): {name}.")
            return False
        except Exception as exc:  # the student's code: report it, never raise
            say(f"{ex.id} — your module raised {type(exc).__name__} on {name}: {exc}\nHint: {ex.hint}")
            return False
        why = tensor_difference(got, want)
        if why is not None:
            say(f"{ex.id} — {name} differs: {why}.\nHint: {ex.hint}")
            return False
        count += 1
    say(
        f"{ex.id} — your module agrees with spsm's on all {count} probes ({len(steps)} seeded test steps of the toy "
        "chairs, the shipped weights loaded into both)."
    )
    return True


MODULE_EXERCISES = {
    e.id: e
    for e in [
        ModuleExercise(
            "encoder-module",
            "02",
            "encoder",
            "class MyEncoder(EncoderScaffold) with message, aggregate, update (one round of Sec. 4.3's message "
            "passing), gated and readout (the graph readout) and forward (T rounds, then the node and graph features)",
            "message: self.f_msg[t] on cat([h[u], h[v], h0[u], h0[v]], 1) with (u, v) = edges. aggregate: index_add "
            "of the messages at edges[0]. update: self.norm[t](self.f_update[t](cat([h, m, h0], 1))). gated: "
            "self.f_project[k](h) * sigmoid(self.f_gate[k](h)). readout: index_add of z (times the mask) by graph. "
            "forward: h0 = f_init(x); round t over part_edges for even t, contact_edges for odd t; keep h0 and the "
            "state after every second round; f_node on their concatenation; f_graph on the concatenated readouts.",
        ),
        ModuleExercise(
            "where-module",
            "03",
            "where",
            "class MyWhere(WhereScaffold) with heads(...) (f_continue, f_next) and factor_nll(...) (Sec. 5)",
            "heads: f_continue reads [graph_feat, chosen_feat] (in that order), f_next reads [node_feat, "
            "chosen_feat of the slot's graph] (chosen_feat[node_graph]); squeeze the last dimension. factor_nll: "
            "the stop is -log(1 - sigmoid(cont)) = softplus(cont); a pick is softplus(-cont) plus "
            "-log_softmax(next_logits)[target].",
        ),
        ModuleExercise(
            "what-module",
            "04",
            "what",
            "class MyWhat(WhatScaffold) with mixture_head(...) (the MDN), nll(...) and negatives_loss(...) (supp. B)",
            "mixture_head: out = self.mdn(cat([g, g_target], 1)); the first self.k columns are the mixture "
            "logits (log_softmax), the next self.k * self.d the means, the rest the log sigmas, clamped to [-3, 3]. "
            "negatives_loss(use='all'): one mean of max(m + l_pos - l_neg, 0) over every (step, negative) pair of "
            "the batch whose loss is above zero and whose negative is not the step's own clique (same), pooled, "
            "not per step; use='mean': the same over every pair that is not same.",
        ),
        ModuleExercise(
            "how-module",
            "05",
            "how",
            "class MyHow(HowScaffold) with edge_logits(...) (f_edge), edge_loss(...) and assign(...) (Sec. 5)",
            "edge_logits: self.f_edge on cat([h_target, h_clique], 1), last dimension squeezed. edge_loss: "
            "binary_cross_entropy_with_logits per pair, averaged within each case (index_add by case, divided "
            "by the case's pair count), then over cases. assign: linear_sum_assignment on -log p.",
        ),
    ]
}
