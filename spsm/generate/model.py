"""``spsm.load_pretrained``: trained where / what / how modules + bank + outlier models, ready to generate.

    model = spsm.load_pretrained("chair")          # the shipped chair checkpoint, or a path
    shapes = model.generate(n=8, seed=0)           # accepted shapes: .graph, .assembled, .trace
    report = model.run(n=8, seed=0)                # the same, with attempts and rejections by reason

Loading builds, from the category's training graphs, the retrieval bank (supp. C: parts of shapes
with < 20 parts), encodes it once (``scoring.py``) and fits the OCSVMs (``outliers.py``).
"""

from __future__ import annotations

import time
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import torch
from tqdm.auto import tqdm

from ..assembly.optimize import one_thread  # module queries are small tensors: one thread is faster
from ..config import AssemblyConfig
from ..data.toy import CATEGORIES
from ..data.toy_io import check_category, check_category_in
from ..device import resolve_device
from ..errors import SpsmError
from ..nn.checkpoint import CheckpointError, PretrainedMissing
from ..nn.checkpoint_path import checkpoint_path
from ..nn.modules_io import load_modules
from ..slots.cache import toy_graphs
from .bank import RetrievalBank
from .driver import run_lockstep
from .loop import Attempt, GenerationOptions
from .outliers import OutlierModel
from .provenance import generation_options, run_provenance
from .scoring import BankScorer
from .sources import SourceStore
from .symmetry import ApproxSymmetry

WAVE = 8
"""Not in the paper: attempts run in lockstep per wave (``driver.py``); part of what a seed means."""

MAX_ATTEMPTS_PER_SHAPE = 25
"""Not in the paper: ``generate(n)`` gives up after 25 n attempts (and returns what it has)."""

ASSEMBLY = AssemblyConfig(restarts=0)
"""Generated graphs mix parts of several shapes, so no pose makes every slot touch exactly and the
restart test of the assembly optimizer (RMS residual) would always fire: one attempt each."""


@dataclass
class GeneratedShape:
    """One accepted generation: its slot graph (with points and meshes), assembled pose, trace."""

    name: str
    graph: object  # SlotGraph, hydrated (slot points, meshes)
    assembled: object | None  # AssembledShape, or None with assemble=False
    trace: object  # Trace
    part_bank: list  # bank entry of each part
    slot_bank: list  # bank entry and index inside its clique of each slot
    slot_local: list

    @property
    def part_meshes(self) -> list:
        """Parts in the assembled pose (source pose if not assembled)."""
        return self.assembled.part_meshes if self.assembled is not None else list(self.graph.part_meshes)

    def __repr__(self) -> str:
        return f"GeneratedShape({self.name!r}: {self.graph.num_parts} parts, {len(self.graph.contacts)} contacts)"


@dataclass
class GenerationReport:
    shapes: list  # the first n accepted GeneratedShape, attempt order
    attempts: int
    accepted: int  # all accepted attempts: a wave runs to its end, so this may exceed n
    rejected: dict = field(default_factory=dict)  # reason -> count
    rejected_traces: list = field(default_factory=list)
    seconds_generation: float = 0.0  # the Sec. 5 loop, rejected attempts included
    seconds_hydration: float = 0.0  # slot points and meshes of the kept graphs (``sources.py``)
    seconds_assembly: float | None = None  # the Sec. 6 optimisation; None when nothing was assembled
    provenance: dict = field(default_factory=dict)  # options, checkpoint, data (``provenance.py``)

    @property
    def shapes_per_s(self) -> float:
        """Accepted slot graphs per second of graph generation (assembly not counted)."""
        return self.accepted / self.seconds_generation if self.seconds_generation > 0 else float("nan")

    def summary(self) -> dict:
        return {
            "shapes": len(self.shapes),
            "attempts": self.attempts,
            "accepted": self.accepted,
            # accepted attempts past the n asked for: the last wave runs to its end; they are not kept
            "accepted_beyond_n": self.accepted - len(self.shapes),
            "rejected": dict(self.rejected),
            "shapes_per_s": round(self.shapes_per_s, 2),
            "generation_s": round(self.seconds_generation, 2),
            "hydration_s": round(self.seconds_hydration, 2),
            "assembly_s": None if self.seconds_assembly is None else round(self.seconds_assembly, 2),
            **self.provenance,
        }


class GenerationModel:
    """The trained modules of one category with the bank, its encodings and the OCSVMs."""

    def __init__(
        self, modules: dict, category: str, train_graphs=None, data=None, checkpoint=None, metrics=None, device="cpu"
    ):
        self.category = check_category(category)
        self.device = resolve_device(device)  # the modules, the bank's encodings and the assembly run here
        self.modules = {k: m.to(self.device).eval() for k, m in modules.items()}
        missing = {"where", "what", "how"} - set(self.modules)
        if missing:
            raise CheckpointError(f"checkpoint {checkpoint or ''} lacks the {', '.join(sorted(missing))} module(s).")
        self.checkpoint, self.metrics, self.data = checkpoint, metrics or {}, data
        graphs = toy_graphs(category, "train", root=data) if train_graphs is None else list(train_graphs)
        self.bank = RetrievalBank(graphs)
        with one_thread():
            self.scorer = BankScorer(self.modules, self.bank)
        self.outliers = OutlierModel(graphs)
        self.sources = SourceStore(self.bank, category, "train", data)
        self.approx = ApproxSymmetry(self.bank, self.sources.points_of)

    def __repr__(self) -> str:
        return f"GenerationModel({self.category!r}: {len(self.bank)} bank cliques, OCSVMs for {self.outliers.sizes})"

    # -- generation ------------------------------------------------------------------------------
    def attempts(self, indices, seed: int, options: GenerationOptions, start=None) -> list:
        """The ``AttemptResult`` of each attempt index (one lockstep batch)."""
        runner = Attempt(self.bank, self.outliers, self.sources.points_of, options, self.approx)
        start = self._start(start)
        gens = [
            runner.run(
                np.random.default_rng([seed, int(i)]), start, int(i), seed, f"{self.category}-gen-s{seed}-{int(i):04d}"
            )
            for i in indices
        ]
        with torch.inference_mode(), one_thread():
            return run_lockstep(gens, self.scorer)

    def _start(self, start):
        if start is None or isinstance(start, (int, np.integer)):
            if start is not None and not 0 <= int(start) < len(self.bank):
                raise SpsmError(f"start part: bank entry {start} is out of range (0 to {len(self.bank) - 1}).")
            return start
        name, part = start
        return self.bank.entry_of(name, int(part))

    def run(
        self,
        n: int = 8,
        seed: int = 0,
        options: GenerationOptions | None = None,
        *,
        start=None,
        assemble: bool = True,
        max_attempts: int | None = None,
        progress: bool = False,
        wave: int = WAVE,
        assembly: AssemblyConfig | None = None,
        **fields,
    ) -> GenerationReport:
        """Generate until ``n`` graphs are accepted (or ``max_attempts``), then hydrate and assemble them.

        ``options``: the ``GenerationOptions`` (default: the paper's rules and numbers); ``fields``: any of
        its fields on top (``sample=True``, ``symmetry=False``, ``nll_margin=30``, ...).
        ``start``: a bank entry or (training shape name, part index) to start every attempt from
        (default: a random part per attempt).  ``wave``: attempts per lockstep batch.  ``assembly``: the
        Sec. 6 optimizer's configuration (default ``ASSEMBLY``, Adam on the paper's schedule, one attempt; a dict:
        changes to ``ASSEMBLY``);
        ``spsm.FAST_ASSEMBLY`` minimises the same objective with Gauss-Newton steps, many times faster; pass it as
        ``spsm.FAST_ASSEMBLY.replace(restarts=0)``: a generated graph never passes the restart test (``ASSEMBLY``).
        """
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n <= 0:
            raise SpsmError(f"generate needs a positive number of shapes, got n={n!r}.")
        max_attempts = max_attempts or MAX_ATTEMPTS_PER_SHAPE * int(n)
        options = generation_options(options, **fields)
        if isinstance(assembly, dict):  # changes to ASSEMBLY (``spsm generate --assembly FIELD=VALUE``)
            assembly = ASSEMBLY.replace(**assembly)
        assembly = ASSEMBLY if assembly is None else assembly
        accepted, rejected_traces, reasons = [], [], Counter()
        done = 0
        t0 = time.perf_counter()
        bar = tqdm(total=int(n), desc=f"generate {self.category}", disable=not progress)
        while len(accepted) < n and done < max_attempts:
            indices = range(done, min(done + wave, max_attempts))
            for result in self.attempts(indices, seed, options, start):
                if result.accepted:
                    accepted.append(result)
                    bar.update(1 if len(accepted) <= n else 0)
                else:
                    rejected_traces.append(result.trace)
                    reasons[result.trace.end] += 1
            done = indices.stop
            bar.set_postfix(attempts=done)
        bar.close()
        t1 = time.perf_counter()
        graphs = [self.sources.hydrate(r.graph, r.builder) for r in accepted[:n]]
        t2 = time.perf_counter()
        assembled = [None] * len(graphs)
        if assemble and graphs:
            from ..assembly import assemble_many

            assembled = assemble_many(
                graphs, seed=seed, config=assembly, device=self.device, progress=progress, label=self.category
            )
        report = GenerationReport(
            [self._shape(g, a, r) for g, a, r in zip(graphs, assembled, accepted)],
            done,
            len(accepted),
            dict(sorted(reasons.items())),
            rejected_traces,
            t1 - t0,
            t2 - t1,
            time.perf_counter() - t2 if assemble and graphs else None,
        )
        report.provenance = run_provenance(
            self, options, seed, assembly if assemble else None, n=n, max_attempts=max_attempts
        )
        return report

    def generate(self, n: int = 8, seed: int = 0, options: GenerationOptions | None = None, **fields) -> list:
        """``n`` accepted generated shapes (fewer if ``max_attempts`` ran out); see ``run``."""
        return self.run(n, seed, options, **fields).shapes

    @staticmethod
    def _shape(graph, assembled, result) -> GeneratedShape:
        b = result.builder
        return GeneratedShape(
            graph.name, graph, assembled, result.trace, list(b.part_bank), list(b.slot_bank), list(b.slot_local)
        )


# ------------------------------------------------------------------------------------ loading
def _category_of(path: Path, category: str | None) -> str:
    if category is not None:
        return check_category(category)
    for guess in (path.stem, path.parent.name):
        if guess in CATEGORIES:
            return guess
    raise SpsmError(
        f"cannot tell the category of checkpoint {path} from its name; pass category=... "
        f"({', '.join(CATEGORIES)} or your data's own)."
    )


def _is_category_name(name) -> bool:
    from ..data.toy_io import CATEGORY_NAME

    return isinstance(name, str) and CATEGORY_NAME.fullmatch(name) is not None and not Path(name).exists()


def load_pretrained(category_or_path, category: str | None = None, data=None, device="auto") -> GenerationModel:
    """A ``GenerationModel`` from a shipped category checkpoint ("chair") or a checkpoint file.

    ``device``: "auto" (a GPU when torch sees one, else the CPU), "cpu", "cuda" or a ``torch.device``;
    the checkpoint loads onto it whatever device wrote it (``spsm.device``).
    ``data``: a folder in the toy_data format whose ``graphs/<category>.npz`` train split is the
    bank (default: the shipped toy data).  A category's checkpoint is found by
    ``spsm.nn.checkpoint_path.checkpoint_path`` (in ``checkpoints/`` of ``data``); a missing checkpoint
    raises ``PretrainedMissing``.
    """
    if str(category_or_path) in CATEGORIES or _is_category_name(category_or_path):
        category = str(category_or_path)
        check_category_in(category, data)
        path = checkpoint_path(category, data=data)
    else:
        path = Path(category_or_path)
        if not path.exists():
            hint = f" (categories: {', '.join(CATEGORIES)})" if path.suffix == "" else ""
            raise PretrainedMissing(f"checkpoint {path} does not exist{hint}.")
        category = _category_of(path, category)
    modules, _, metrics = load_modules(path, device=device, category=category)
    return GenerationModel(modules, category, data=data, checkpoint=path, metrics=metrics, device=device)
