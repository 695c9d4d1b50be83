"""The probes of the where / what / how module exercises: (what is compared, a thunk computing it), in order.

Each method the student writes is probed on its values and then on its gradients (what training would send back
through it, ``gradients.py``), so that a module that computes the right numbers but cannot learn is refused at
the method that cuts the gradient.  Then the loss, the gradient of the loss with respect to every parameter and
to every output of the encoders, and last the test-time choices.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator

import numpy as np
import torch

from .encoder_checks import encoder_probes
from .gradients import loss_gradients, method_gradients, projection


def _factor_inputs(seed: int):
    """Seeded logits for ``factor_nll`` alone, far from a trained module's (p_continue near 1 would hide a
    forgotten -log p_continue): (continue logit, candidates' logits, target) per case."""
    g = torch.Generator().manual_seed(seed)
    cases = []
    for n in (1, 3, 5):
        cont, logits = torch.randn((), generator=g) * 2, torch.randn(n, generator=g) * 2
        cases += [(cont, logits, None), (cont, logits, n - 1)]
    return cases


def _factor_words(target, logits) -> str:
    if target is None:
        return "the stop factor -log(1 - p_continue)"
    return f"a pick factor (target {target} of {len(logits)})"


def _where_probes(m, steps, bank, seed) -> Iterator[tuple[str, Callable]]:
    factors = _factor_inputs(seed)
    for j, (cont, logits, target) in enumerate(factors):
        yield (
            f"factor_nll for {_factor_words(target, logits)} on seeded logits (case {j + 1}: cont = {float(cont):.2f})",
            lambda c=cont, x=logits, t=target: m.factor_nll(c.clone(), x.clone(), t),
        )
    for j, (cont, logits, target) in enumerate(factors):
        yield (
            f"factor_nll's gradient for {_factor_words(target, logits)} (case {j + 1})",
            lambda c=cont, x=logits, t=target, j=j: method_gradients(
                f"{_factor_words(t, x)} (factor_nll, case {j + 1})",
                lambda c_, x_: m.factor_nll(c_, x_, t),
                [("the continue logit cont", c), ("the candidates' next logits", x)],
                m,
                seed,
            ),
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
    yield (
        "the heads' gradients",
        lambda: loss_gradients(
            f"a fixed linear function of the continue and next logits (heads) {together}",
            m,
            lambda: projection(batch()[:2], seed),
        ),
    )
    for k, s in enumerate(steps):
        local = {int(v): i for i, v in enumerate(s.partial_slots)}
        for i in range(len(s.target_slots) + 1):
            chosen = [local[int(v)] for v in s.target_slots[:i]]
            out = lambda s=s, chosen=chosen: m.score([s.graph], [s.partial_slots], [chosen])  # noqa: E731
            yield f"the continue logit (heads) on test step {k} with {i} target slot(s) chosen", lambda o=out: o()[0]
            yield f"the next logits (heads) on test step {k} with {i} target slot(s) chosen", lambda o=out: o()[1]
    loss = lambda use: m.loss(steps, np.random.default_rng(seed), use)  # noqa: E731
    yield "the loss over every factor (factor_nll)", lambda: loss("all")
    yield "the loss from one factor per step", lambda: loss("one")
    for use in ("all", "one"):
        yield (
            f"the gradients of the loss (prefixes={use!r})",
            lambda use=use: loss_gradients(f"the loss (prefixes={use!r})", m, lambda: loss(use)),
        )
    for k, s in enumerate(steps):
        yield (
            f"the MAP selection on test step {k}, given its first target slot",
            lambda s=s: torch.tensor(sorted(m.select(s.graph, s.partial_slots, s.unattached(), s.target_slots[0])[0])),
        )


def _triplet_inputs(seed: int, margin: float):
    """Seeded NLLs for ``negatives_loss`` alone: about half the (step, negative) pairs inside the margin, and
    the step's own clique among the negatives now and then (``same``, a numpy bool array)."""
    g = torch.Generator().manual_seed(seed + 1)
    nll_pos = torch.randn(6, generator=g) * margin / 2
    nll_neg = torch.randn(6, 9, generator=g) * margin / 2 + margin
    same = (torch.rand(6, 9, generator=g) < 0.1).numpy()
    return nll_pos, nll_neg, same


def _what_probes(m, steps, bank, seed) -> Iterator[tuple[str, Callable]]:
    names = ("log pi", "mu", "log sigma")
    for j, name in enumerate(names):
        yield f"the mixture's {name} (mixture_head) on the {len(steps)} test steps", lambda j=j: m.mixture(steps)[j]
    yield (
        "mixture_head's gradients",
        lambda: loss_gradients(
            f"a fixed linear function of the mixture (mixture_head) on the {len(steps)} test steps",
            m,
            lambda: projection(m.mixture(steps), seed),
        ),
    )
    sub = bank[:200]

    def bank_nll(k):
        mix = m.mixture(steps[k : k + 1])
        x = m.embed(sub)
        return m.nll(tuple(t.expand(len(sub), *t.shape[1:]) for t in mix), x)

    for k in range(min(3, len(steps))):
        yield f"the bank NLL l(X_C) of 200 cliques under test step {k}'s mixture (nll)", lambda k=k: bank_nll(k)

    def nll_gradients():
        with torch.no_grad():
            mix, x = m.mixture(steps), m.embed(sub[: len(steps)])
        inputs = [("log pi", mix[0]), ("mu", mix[1]), ("log sigma", mix[2]), ("the clique embedding x", x)]
        return method_gradients(
            f"a fixed linear function of nll on {len(steps)} (mixture, clique) rows",
            lambda lp, mu, ls, x_: m.nll((lp, mu, ls), x_),
            inputs,
            m,
            seed,
        )

    yield "nll's gradients", nll_gradients
    nll_pos, nll_neg, same = _triplet_inputs(seed, float(m.margin))
    for use in ("all", "mean"):
        yield (
            f"negatives_loss(use={use!r}) on seeded NLLs",
            lambda use=use: m.negatives_loss(
                nll_pos.clone(), nll_neg.clone(), same.copy(), np.random.default_rng(0), use
            ),
        )
        yield (
            f"negatives_loss's gradients (use={use!r})",
            lambda use=use: method_gradients(
                f"the triplet loss (negatives_loss, use={use!r}) on seeded NLLs",
                lambda p, n: m.negatives_loss(p, n, same.copy(), np.random.default_rng(0), use),
                [("the positive NLL terms l(X_target)", nll_pos), ("the negative NLL terms l(X_negative)", nll_neg)],
                m,
                seed,
            ),
        )
    loss = lambda use: m.loss(steps, bank, np.random.default_rng(seed), 32, use)  # noqa: E731
    yield "the triplet loss over the semi-hard negatives (negatives_loss, use='all')", lambda: loss("all")
    yield "the triplet loss over every negative (negatives_loss, use='mean')", lambda: loss("mean")
    for use in ("all", "mean"):
        yield (
            f"the gradients of the loss (use={use!r})",
            lambda use=use: loss_gradients(f"the triplet loss (use={use!r})", m, lambda: loss(use)),
        )


def _edge_inputs(seed: int):
    """Seeded pair logits, labels and cases for ``edge_loss`` alone: cases of 2, 6 and 3 pairs."""
    g = torch.Generator().manual_seed(seed + 2)
    case = torch.tensor([0] * 2 + [1] * 6 + [2] * 3)
    logits = torch.randn(len(case), generator=g) * 2
    labels = (torch.rand(len(case), generator=g) < 0.4).float()
    return logits, labels, case


def _how_probes(m, steps, bank, seed) -> Iterator[tuple[str, Callable]]:
    cliques = [s.graph.clique(s.target_part) for s in steps]
    for k, (s, clique) in enumerate(zip(steps, cliques)):
        yield (
            f"the pair logits (edge_logits) on test step {k}",
            lambda s=s, c=clique: m.pair_logits([s.graph], [s.partial_slots], [s.target_slots], [c])[0],
        )
    everyone = ([s.graph for s in steps], [s.partial_slots for s in steps], [s.target_slots for s in steps], cliques)
    yield (
        "edge_logits' gradients",
        lambda: loss_gradients(
            f"a fixed linear function of the pair logits (edge_logits) of all {len(steps)} test steps",
            m,
            lambda: projection(m.pair_logits(*everyone), seed),
        ),
    )
    logits, labels, case = _edge_inputs(seed)
    yield "edge_loss on seeded pair logits", lambda: m.edge_loss(logits.clone(), labels, case, 3)
    yield (
        "edge_loss's gradients",
        lambda: method_gradients(
            "edge_loss on seeded pair logits (cases of 2, 6 and 3 pairs)",
            lambda x: m.edge_loss(x, labels, case, 3),
            [("the pair logits", logits)],
            m,
            seed,
        ),
    )
    loss = lambda: m.loss(steps, np.random.default_rng(seed), 2)  # noqa: E731
    yield "the loss (edge_loss) with two extra unattached slots per step", loss
    yield "the gradients of the loss", lambda: loss_gradients("the loss (edge_loss)", m, loss)
    yield from _how_assign_probes(m, steps, bank, seed)
    for k, (s, clique) in enumerate(zip(steps, cliques)):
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
