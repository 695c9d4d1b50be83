"""The three modules of a generation model as one query each (Sec. 5), for the generation-step and attempt-loop
exercises (notebook 06) and for a student's own generation in notebook 09; and the package's attempts replayed
with every answer its modules gave recorded, so that a student's loop is asked the very same numbers.
"""

from __future__ import annotations

import functools

import numpy as np
import torch


def _graph_key(graph) -> tuple:
    """What the modules read of G': slot features, parts, contacts."""
    return (
        np.asarray(graph.features, np.float32).tobytes(),
        np.asarray(graph.slot_part, np.int64).tobytes(),
        np.asarray(graph.contact_edges, np.int64).reshape(-1, 2).tobytes(),
    )


class _Recorder:
    """The model's scorer, keeping every answer it gives an attempt under the query it answered."""

    def __init__(self, scorer):
        self.scorer, self.seen = scorer, {}

    def answer(self, kind: str, queries):
        out = self.scorer.answer(kind, queries)
        for q, a in zip(queries, out):
            graph, v = _graph_key(q[0]), np.asarray(q[1], np.int64)
            if kind == "where":
                self.seen[("where", graph, tuple(int(c) for c in v))] = a
            elif kind == "what":
                self.seen[("what", graph, v.tobytes())] = a
            else:
                for entry, matrix in zip(q[2], a):
                    self.seen[("how", graph, v.tobytes(), int(entry))] = matrix
        return out


class GenerationTools:
    """The three modules of a ``GenerationModel`` as one query each (Sec. 5), for the generation-step exercise.

    ``where(graph, chosen)``: (p_continue, f_next logits of every slot of G') with the slots ``chosen`` so far
    highlighted; ``what(graph, v_target)``: the NLL l(X_C) of every bank entry (supp. B); ``how(graph, v_target,
    entry)``: the (|V_target|, |C|) edge probabilities for one bank entry, with the same decoys as generation
    (``GenerationOptions.how_decoys``); ``num_slots(entry)``: |C|.  They are the package's own query functions
    (``BankScorer``); a query the replayed attempt asked gets the very numbers it got (so that a float rounding of
    another batch never decides a comparison), any other one is computed."""

    def __init__(self, model, options, seen: dict | None = None):
        self.model, self.options = model, options
        self._seen = {} if seen is None else seen

    def where(self, graph, chosen):
        chosen = [int(c) for c in chosen]
        key = ("where", _graph_key(graph), tuple(chosen))
        if key not in self._seen:
            self._seen[key] = self.model.scorer.where_scores([(graph, chosen)])[0]
        p_continue, logits = self._seen[key]
        return float(p_continue), np.array(logits)

    def what(self, graph, v_target):
        v = np.asarray(v_target, np.int64)
        key = ("what", _graph_key(graph), v.tobytes())
        if key not in self._seen:
            self._seen[key] = self.model.scorer.what_nll([(graph, v)])[0]
        return np.array(self._seen[key])

    def how(self, graph, v_target, entry):
        v, entry = np.asarray(v_target, np.int64), int(entry)
        key = ("how", _graph_key(graph), v.tobytes(), entry)
        if key not in self._seen:
            decoys = self.options.how_decoys
            query = (graph, v, [entry], decoys) if decoys else (graph, v, [entry])
            self._seen[key] = self.model.scorer.how_probs([query])[0][0]
        return np.array(self._seen[key])

    def num_slots(self, entry) -> int:
        return int(self.model.bank.num_slots[int(entry)])

    # -- what the attempt loop needs besides the three modules ----------------------------------------------
    @property
    def bank_size(self) -> int:
        """The number of part cliques in the retrieval bank (entries 0 .. bank_size - 1)."""
        return len(self.model.bank)

    @property
    def max_parts(self) -> int:
        """Rule 4's limit (supp. C: 20): a graph with more parts is rejected."""
        return int(self.options.max_parts)

    def clique(self, entry):
        """The part clique of bank entry ``entry`` (one part, its slots and part edges), to add to a graph."""
        return self.model.bank.cliques[int(entry)]

    def new_graph(self, name: str = "generated"):
        """An empty ``GraphBuilder``: ``add_part(entry, clique)`` returns the new part's slot ids, ``connect(a, b)``
        joins two slots, ``complete()``, ``unattached()``, ``graph()`` and ``num_parts`` say where it stands."""
        from ...generate.build import GraphBuilder

        return GraphBuilder(name)

    def outlier_score(self, graph) -> float | None:
        """The OCSVM's decision value for a complete graph (supp. C): negative for an outlier, None when no training
        graph has its number of parts."""
        return self.model.outliers.decision(graph)


@functools.lru_cache(maxsize=1)
def chair_model():
    from ...generate.model import load_pretrained

    return load_pretrained("chair", device="cpu")


def package_attempts(model, seed: int, indices, options):
    """The ``AttemptResult`` of each attempt index, run as ``GenerationModel.attempts`` runs them, and the
    answers the modules gave them."""
    from ...assembly.optimize import one_thread
    from ...generate.driver import run_lockstep
    from ...generate.loop import Attempt

    recorder = _Recorder(model.scorer)
    runner = Attempt(model.bank, model.outliers, model.sources.points_of, options, model.approx)
    gens = [runner.run(np.random.default_rng([seed, int(i)]), None, int(i), seed) for i in indices]
    with torch.inference_mode(), one_thread():
        return run_lockstep(gens, recorder), recorder.seen
