"""Notebook 09: everything the student wrote, run as one method, the answer key standing in for any part left out.

The parts, each checked as in its own notebook before it is used (a part whose check fails is replaced by the
key's, and the table says so):

    encoder           notebook 02   their message passing and readouts inside all three modules
    where, what, how  notebooks 03-05, on their encoder
    training step     notebook 03   trains all three modules (``train_live(..., step=...)``)
    generation step   notebook 06   one where -> what -> how step with rules 1-3, inside ...
    attempt loop      notebook 06   ... their attempt loop: start part, steps, rule 4, the OCSVM
    optimizer loop    notebook 07   assembles the accepted graph (Sec. 6)

``Method(**parts)`` holds them; ``check``, ``train``, ``generate`` and ``assemble`` run them in that order while a
line tracer records which of their lines ran (``lines_ran.py``), and ``table`` prints part -> whose -> checked ->
lines that ran.  The rest is the package's: batching, the bank and its encodings, the OCSVMs, matching.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field, replace

import numpy as np

from .lines_ran import LinesRan

PARTS = (
    # (name in the table, keyword of Method, notebook, exercise id, the answer key's name in checks/answers.py)
    ("encoder", "encoder", "02", "encoder-module", "MyEncoder"),
    ("where module", "where", "03", "where-module", "MyWhere"),
    ("what module", "what", "04", "what-module", "MyWhat"),
    ("how module", "how", "05", "how-module", "MyHow"),
    ("training step", "train_step", "03", "where-training-step", "train_step"),
    ("generation step", "generation_step", "06", "generation-step", "generation_step"),
    ("attempt loop", "attempt", "06", "attempt-loop", "attempt"),
    ("optimizer loop", "optimize", "07", "assembly-loop", "optimize"),
)

GENERATION = {"symmetry": False}
"""The options the student's loop runs with: the generation step of notebook 06 (rules 1-3, one NLL window, no
symmetry re-ranking, which ``model.run`` adds: Sec. 5)."""

LESSON_ASSEMBLY = {"translation_iterations": 150, "alternating_iterations": 100, "alternate_every": 25}
"""Not the paper's schedule (1000 + 500 iterations, Sec. 6): a sixth of it from the slot start, which lands within
about 1 % of a shape's size, so that the student's loop (nearest points searched by brute force at every
iteration) assembles a chair in seconds on one core."""


@dataclass
class Generated:
    """What the student's attempt loop made: the first accepted graph (or None), and how every attempt ended."""

    builder: object | None
    attempts: int
    ends: Counter = field(default_factory=Counter)
    model: object = None


class Method:
    """The student's parts (``None``: the answer key's), checked, then run together as one method."""

    def __init__(self, **parts):
        from .checks import answers

        unknown = set(parts) - {p[1] for p in PARTS}
        if unknown:
            raise ValueError(f"unknown parts {sorted(unknown)}; the parts are {', '.join(p[1] for p in PARTS)}.")
        self.key = {kw: getattr(answers, key) for _, kw, _, _, key in PARTS}
        self.given = {kw: parts.get(kw) for _, kw, _, _, _ in PARTS}
        self.use = {kw: given if given is not None else self.key[kw] for kw, given in self.given.items()}
        self.checked: dict[str, bool | None] = {kw: None for kw in self.use}
        self.lines = LinesRan(self.use)

    # -- 1. check -----------------------------------------------------------------------------------------
    def check(self, say=print) -> dict:
        """Each part the student gave, checked as in its notebook; a failing one is replaced by the key's."""
        from .checks import check

        for name, kw, notebook, exercise, _ in PARTS:
            if self.given[kw] is None:
                say(f"{name}: the answer key's")
                continue
            ok = check(exercise, self.given[kw], verbose=False)
            self.checked[kw] = ok
            if ok:
                say(f"{name}: yours, and check({exercise!r}) passes")
            else:
                self.use[kw] = self.key[kw]
                say(f"{name}: yours fails check({exercise!r}) (run it in notebook {notebook}); the key's stands in")
        self.lines = LinesRan(self.use)
        return self.checked

    def module_class(self, name: str) -> type:
        """The student's where / what / how class with the student's encoder inside (``encoder_class``)."""
        base, encoder = self.use[name], self.use["encoder"]
        return type(f"{base.__name__}On{encoder.__name__}", (base,), {"encoder_class": encoder})

    # -- 2. train -----------------------------------------------------------------------------------------
    def train(self, category: str = "chair", eval_steps=None, progress: bool = True) -> dict:
        """Each module trained from scratch by the student's step (``train_live``), as in notebooks 03-05."""
        from .live_training import train_live

        with self.lines:
            return {
                name: train_live(
                    name,
                    category,
                    eval_steps=eval_steps,
                    module_class=self.module_class(name),
                    step=self.use["train_step"],
                    progress=progress,
                )
                for name in ("where", "what", "how")
            }

    # -- 3. generate --------------------------------------------------------------------------------------
    def generate(self, modules: dict, category: str = "chair", seed: int = 0, budget: int = 100) -> Generated:
        """The student's attempt loop with the student's step, attempt after attempt (rngs seeded as
        ``model.run`` seeds them), until one graph is accepted or ``budget`` attempts have run."""
        import torch

        from ..generate.loop import GenerationOptions
        from ..generate.model import GenerationModel
        from .checks.generation_tools import GenerationTools

        model = GenerationModel(modules, category)
        tools = GenerationTools(model, GenerationOptions(**GENERATION))
        ends = Counter()
        with self.lines, torch.inference_mode():
            for i in range(budget):
                builder, end = self.use["attempt"](tools, np.random.default_rng([seed, i]), self.use["generation_step"])
                ends[end] += 1
                if end == "complete":
                    return Generated(builder, i + 1, ends, model)
        return Generated(None, budget, ends, model)

    # -- 4. assemble --------------------------------------------------------------------------------------
    def assemble(self, generated: Generated, seed: int = 0):
        """The accepted graph posed by the student's optimizer loop from the slot start (``LESSON_ASSEMBLY``)."""
        import torch

        from ..assembly.objective import reference_objective, scale_prior
        from ..assembly.result import AssembledShape, placement_shift
        from ..assembly.starts import start
        from ..config import AssemblyConfig

        if generated.builder is None:
            return None
        graph = generated.model.sources.hydrate(generated.builder.graph(), generated.builder)
        config = replace(AssemblyConfig(), **LESSON_ASSEMBLY)
        t0 = torch.tensor(start(graph, "slots", 0, seed, config), dtype=torch.float64)
        with self.lines:
            t, s = self.use["optimize"](graph, t0, config)
        t = torch.as_tensor(np.asarray(t.detach() if isinstance(t, torch.Tensor) else t), dtype=torch.float64)
        s = torch.as_tensor(np.asarray(s.detach() if isinstance(s, torch.Tensor) else s), dtype=torch.float64)
        with torch.no_grad():
            loss = float(reference_objective(graph, t, s) + scale_prior(s, config.scale_prior_weight).sum())
        t, s = t.numpy(), s.numpy()
        return AssembledShape(graph, t + placement_shift(graph, t, s), s, loss, np.array([]), "slots", 1)

    # -- what ran ----------------------------------------------------------------------------------------
    def table(self) -> str:
        """part | whose | checked | lines of it that ran (of those written), one row per part."""
        rows = [("part", "whose", "checked", "lines that ran")]
        for name, kw, *_ in PARTS:
            yours = self.given[kw] is not None and self.use[kw] is self.given[kw]
            whose = "yours" if yours else ("the key's (yours failed)" if self.given[kw] is not None else "the key's")
            checked = {None: "-", True: "passed", False: "failed"}[self.checked[kw]]
            ran, written = self.lines.ran(kw)
            rows.append((name, whose, checked, f"{ran} of {written}"))
        widths = [max(len(r[i]) for r in rows) for i in range(4)]
        return "\n".join("  ".join(cell.ljust(w) for cell, w in zip(row, widths)).rstrip() for row in rows)

    def all_ran(self, assembled: bool = True) -> bool:
        """Every part ran at least one line of its own (so each one took part in the method); with
        ``assembled=False`` (no graph was accepted, so nothing was assembled) every part but the optimizer loop."""
        parts = [kw for kw in self.use if assembled or kw != "optimize"]
        return all(self.lines.ran(kw)[0] > 0 for kw in parts)


def verdict(assembled) -> dict:
    """Table 1's Root and Stab (Sec. 7) of one assembled shape, and a phrase that names what it is."""
    from ..evaluation.root import is_rooted
    from ..evaluation.shapes import as_eval_shape
    from ..evaluation.stability import stability_checks

    shape = as_eval_shape(assembled)
    rooted = is_rooted(shape.meshes)
    (result,) = stability_checks([shape], rooted=[rooted])
    does = {"stable": "stands", "tipped": "tips", "drifted": "drifts", "not-rooted": "is not rooted"}[result.reason]
    labels = Counter(shape.labels)
    parts = ", ".join(f"{label} x{k}" if k > 1 else label for label, k in sorted(labels.items()))
    return {
        "rooted": rooted,
        "stands": bool(result.stable),
        "phrase": f"{_article(shape.num_parts)} {shape.num_parts}-part shape that {does}",
        "parts": parts,
    }


def _article(number: int) -> str:
    """'an' before a number said with a vowel sound (8, 11, 18, 80 ...), else 'a'."""
    said = str(number)
    return "an" if said.startswith("8") or said in ("11", "18") else "a"
