"""Module-scope exercises: the student's encoder and where / what / how modules checked against the package's.

The student subclasses a scaffold (``spsm/course/checks/scaffolds.py``) and writes the methods that hold the module's
equations.  ``check("where-module", MyWhere)`` then

1. builds the student's class with the shipped checkpoint's configuration and loads the shipped weights
   into it (the parameter names are the scaffold's, so they must load);
2. runs the student's module and the package's on the same seeded test steps of the toy chairs and compares
   every probe in order (each method's values and then its gradients, the loss and its gradient with respect
   to every parameter and every output of the encoders, the test-time choice), naming the first that differs;

and ``train_live(name, module_class=MyWhere)`` trains it from the same seed as the package's (notebooks 03-05
print both runs' metrics side by side).
"""

from __future__ import annotations

import functools

import numpy as np
import torch

from .gradients import Gradients, gradient_difference
from .hints import ask_for_hint
from .kinds import ModuleExercise
from .module_probes import PROBES
from .values import NoGradient, tensor_difference

PROBE_STEPS = 12  # seeded test steps per check: a few seconds, and multi-slot targets among them


@functools.lru_cache(maxsize=2)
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
        mine = f"My{ex.module.capitalize()}"
        say(f"{ex.id} — check takes your class itself (e.g. {mine}), not an object of {type(answer).__name__}.")
        return False
    if not issubclass(answer, scaffold):
        base = scaffold.__name__
        say(f"{ex.id} — build your class on spsm.course.{base}: class {answer.__name__}({base}).")
        return False
    for hook in HOOKS[ex.module]:
        if getattr(answer, hook) in (getattr(scaffold, hook), getattr(package_class(ex.module), hook)):
            say(f"{ex.id} — your class does not write {hook} yet{ask_for_hint(ex.id)}.")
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
        except NoGradient as cut:
            what = str(cut) or name
            cut = "(.detach(), .item() or numpy inside it?)"
            say(f"{ex.id} — {what} carries no gradient at all {cut}{ask_for_hint(ex.id)}.")
            return False
        except Exception as exc:  # the student's code: report it, never raise
            say(f"{ex.id} — your module raised {type(exc).__name__} on {name}: {exc}{ask_for_hint(ex.id)}.")
            return False
        if isinstance(want, Gradients):
            why = gradient_difference(got, want) if isinstance(got, Gradients) else f"{name}: not computed"
            if why is not None:
                say(f"{ex.id} — {why}{ask_for_hint(ex.id)}.")
                return False
        else:
            why = tensor_difference(got, want)
            if why is not None:
                say(f"{ex.id} — {name} differs: {why}{ask_for_hint(ex.id)}.")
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
            "class MyEncoder(EncoderScaffold) with one round of Sec. 4.3's message passing and the readouts (supp. D). "
            "message(t, h, h0, edges): h and h0 (N, 64) the current and initial node states, edges a (2, E) long "
            "tensor of (receiver u, sender v); returns (E, 64), one message per edge. aggregate(messages, edges, "
            "num_nodes): (N, 64), the sum at each receiver. update(t, h, m, h0): (N, 64), the states after round t. "
            "gated(k, h): (N, graph_dim), readout k's gated terms. readout(z, graph, num_graphs, mask=None): "
            "(num_graphs, graph_dim), z summed per graph (graph (N,) says whose each node is; mask (N,) bool keeps "
            "some nodes). forward(batch, subset=None): (node features (N, node_dim), graph features (G, graph_dim), "
            "the subset's readout (G, graph_dim) or None) after self.rounds rounds",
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
            "class MyWhere(WhereScaffold) with the where module's heads and one factor of its likelihood (Sec. 5). "
            "heads(node_feat, graph_feat, chosen_feat, node_graph): node_feat (N, 64) for every slot of a batch, "
            "graph_feat and chosen_feat (G, 128) per graph (h_G' and the readout over the chosen slots), node_graph "
            "(N,) long, the graph of each slot; returns (continue logit per graph (G,), next logit per slot (N,)). "
            "factor_nll(cont, next_logits, target): cont a 0-d tensor, next_logits (n,) over the candidate slots, "
            "target None for the stop or the index of the picked candidate; returns the factor's NLL, a 0-d tensor",
            "heads: f_continue reads [graph_feat, chosen_feat] (in that order), f_next reads [node_feat, "
            "chosen_feat of the slot's graph] (chosen_feat[node_graph]); squeeze the last dimension. factor_nll: "
            "the stop is -log(1 - sigmoid(cont)) = softplus(cont); a pick is softplus(-cont) plus "
            "-log_softmax(next_logits)[target].",
        ),
        ModuleExercise(
            "what-module",
            "04",
            "what",
            "class MyWhat(WhatScaffold) with the MDN's head, the mixture NLL and the triplet loss (supp. B). "
            "mixture_head(g, g_target): h_G' and the readout over V_target, each (B, 128); returns (log pi (B, K), mu "
            "(B, K, D), log sigma (B, K, D)). nll(mixture, x): mixture that triple, x (B, D) clique embeddings; "
            "returns l(X) (B,). negatives_loss(nll_pos, nll_neg, same, rng, use): nll_pos (B,) the targets' NLLs, "
            "nll_neg (B, n) the negatives', same a (B, n) numpy bool array (True where a negative is the step's own "
            "clique; torch.as_tensor(same) makes it a tensor), rng a numpy Generator; use='all' (training) averages "
            "over the semi-hard pairs only (a loss above zero, not same), use='mean' over every pair not same; "
            "returns a 0-d tensor",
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
            "class MyHow(HowScaffold) with f_edge, its loss and the MAP edges (Sec. 5). edge_logits(h_target, "
            "h_clique): (P, 64) node features of a G' slot and a clique slot per pair; returns (P,) logits. "
            "edge_loss(logits, labels, case, num_cases): logits and labels (P,) float, case (P,) long (the case of "
            "each pair, 0 .. num_cases - 1); returns a 0-d tensor. assign(p): p a (|V|, |C|) numpy array of "
            "probabilities; returns the one-to-one (row, column) pairs as a list of int tuples",
            "edge_logits: self.f_edge on cat([h_target, h_clique], 1), last dimension squeezed. edge_loss: "
            "binary_cross_entropy_with_logits per pair, averaged within each case (index_add by case, divided "
            "by the case's pair count), then over cases. assign: linear_sum_assignment on -log p.",
        ),
    ]
}
