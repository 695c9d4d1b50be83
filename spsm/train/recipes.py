"""Named training recipes: the runs that make a category's checkpoint, one command away.

``SHIPPED`` is the history of the shipped checkpoints (toy_data/checkpoints/README.md), run by run: a
first run of all three modules, then ``update`` runs (one module trained again from scratch) and
``resume`` runs (one module continued from its stored fp16 weights, a warm restart of the rate).  A
module's weights depend only on its own runs from its last fresh start on (every run seeds itself), so
``module_chains`` drops the runs a later fresh start replaced and ``spsm train --recipe shipped`` trains
each module's chain on its own, the chains in parallel.

Not in the paper (it gives no schedule): every number here.  The runs were made when the what module
drew its 32 negatives as 32 random cliques, so the recipe pins ``negatives_from="cliques"``.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import UnknownNameError
from .config import TrainConfig


@dataclass(frozen=True)
class Run:
    """One ``spsm train`` run of a recipe: which module(s), how it starts, epochs of 100 steps, rate, seed."""

    module: str  # "all", "where", "what" or "how"
    start: str = "fresh"  # "fresh" (a first run or --update) or "resume" (continues the stored weights)
    epochs: int = 15
    lr: float = 1e-3
    seed: int = 0
    steps_per_epoch: int = 100

    def config(self) -> TrainConfig:
        # the settings of the time: 32 random cliques as the what negatives, the other defaults as today
        return TrainConfig(
            epochs=self.epochs,
            steps_per_epoch=self.steps_per_epoch,
            lr=self.lr,
            seed=self.seed,
            negatives_from="cliques",
        )

    def command(self, category: str) -> str:
        """The ``spsm train`` command line of this run, as toy_data/checkpoints/README.md lists it."""
        parts = [f"spsm train --category {category} --module {self.module}"]
        if self.epochs != 15:
            parts.append(f"--epochs {self.epochs}")
        if self.steps_per_epoch != 100:
            parts.append(f"--steps {self.steps_per_epoch}")
        if self.seed:
            parts.append(f"--seed {self.seed}")
        if self.lr != 1e-3:
            parts.append("--lr " + f"{self.lr:.0e}".replace("e-0", "e-"))
        if self.module != "all":
            parts.append("--resume" if self.start == "resume" else "--update")
        return " ".join(parts)


SHIPPED = {
    "chair": (
        Run("all"),
        Run("what", epochs=60),
        Run("how", epochs=60),
        Run("what", "resume", epochs=60, lr=5e-4, seed=1),
        Run("what", "resume", epochs=60, lr=3e-4, seed=1),
        Run("where", epochs=80, lr=3e-4),
    ),
    "table": (
        Run("all"),
        Run("what", epochs=60),
        Run("what", "resume", epochs=60, lr=5e-4, seed=1),
        Run("where", "resume", epochs=45, lr=5e-4, seed=1),
        Run("how", epochs=200),
    ),
    "storage": (
        Run("all"),
        Run("what", epochs=60),
        Run("how", epochs=60),
        Run("what", "resume", epochs=60, lr=5e-4, seed=1),
        Run("how", "resume", epochs=30, lr=5e-4, seed=1),
        Run("where", epochs=80, lr=3e-4),
    ),
    "lamp": (
        Run("all"),
        Run("what", epochs=80, lr=3e-4),
        Run("what", "resume", epochs=40, lr=3e-4, seed=1),
    ),
}
"""The runs that made each shipped checkpoint, in order."""

RECIPES = {"shipped": SHIPPED}


def recipe_runs(name: str, category: str) -> tuple[Run, ...]:
    if name not in RECIPES:
        raise UnknownNameError(f"unknown recipe {name!r}; choose one of {', '.join(RECIPES)}.")
    return RECIPES[name][category]


def module_chains(runs) -> dict[str, list[Run]]:
    """Per module, the runs its final weights come from: its last fresh start and the resumes after it."""
    chains: dict[str, list[Run]] = {}
    for run in runs:
        for module in ("where", "what", "how") if run.module == "all" else (run.module,):
            one = Run(module, run.start, run.epochs, run.lr, run.seed, run.steps_per_epoch)
            chains[module] = [one] if run.start == "fresh" else [*chains[module], one]
    return chains
