"""The two PointNet classifiers of Sec. 7: a category classifier (for FD) and real-vs-generated (for Fool).

- Category classifier: chair / table / storage / lamp, trained on the toy train splits, best epoch
  by validation accuracy.  Its penultimate features are FD's feature space (``frechet.py``).  Shipped
  as ``toy_data/checkpoints/pointnet-category.pt`` (fp16 state dict + config, read with
  ``torch.load(weights_only=True)``); ``python -m spsm.evaluation classifier --write`` retrains it
  from its seed.
- Realism classifier, one per category: dataset shapes (label "real") against generated ones
  ("generated").  Not in the paper: by default (``balance="counts"``) a seeded draw keeps as many real
  shapes as there are generated ones (when there are more), and the loss weights each class by the
  inverse of its count (``fit_pointnet``; all 1 once the counts are equal).  Paper, Sec. 7: "Realism
  (Fool) is the percentage of test set shapes classified as 'generated' by a PointNet trained to
  distinguish between dataset and generated shapes" -- so ``fool`` is the share of held-out *dataset*
  shapes it calls generated (up to 50 for a generator it cannot tell from the data).
  ``generated_as_real`` gives the other reading (held-out generated shapes it calls real) for comparison.
"""

from __future__ import annotations

import copy
import time
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F
from tqdm.auto import tqdm

from ..data.locate import data_path, find
from ..data.toy import CATEGORIES
from ..errors import SpsmError
from ..metrics.protocol import split_seed
from ..nn.checkpoint import CheckpointError, load_checkpoint, restore, save_checkpoint
from .pointnet import PointNet, point_clouds
from .shapes import as_eval_shapes

CATEGORY_CHECKPOINT = Path("checkpoints") / "pointnet-category.pt"
"""The category classifier's file, relative to a data folder (``spsm.data.locate``)."""
REAL, GENERATED = 0, 1


@dataclass(frozen=True)
class PointNetConfig:
    points: int = 512  # points per cloud the network sees
    widths: tuple = (32, 64, 128)
    feature: int = 64  # width of the penultimate layer (FD's features)
    epochs: int = 20
    steps: int | None = None  # when set: this many optimisation steps instead of ``epochs`` passes
    batch: int = 32
    lr: float = 1e-3
    scale_jitter: float = 0.1  # training augmentation: per-axis scale in [1 - s, 1 + s]
    noise: float = 0.01  # training augmentation: Gaussian jitter of each point
    seed: int = 0

    def to_dict(self) -> dict:
        d = asdict(self)
        d["widths"] = list(self.widths)
        return d


class Classifier:
    """A trained PointNet with its class names and the config it was trained with."""

    def __init__(
        self, model: PointNet, classes: list[str], config: PointNetConfig, kind: str, info: dict | None = None
    ):
        self.model = model.eval()
        self.classes = list(classes)
        self.config = config
        self.kind = kind
        self.info = dict(info or {})

    # ---- reading shapes
    def clouds(self, shapes, seed: int = 0) -> torch.Tensor:
        return torch.from_numpy(point_clouds(as_eval_shapes(shapes), self.config.points, seed))

    @torch.no_grad()
    def _batched(self, clouds: torch.Tensor, fn) -> torch.Tensor:
        return torch.cat([fn(clouds[i : i + 64]) for i in range(0, len(clouds), 64)])

    def features(self, shapes, seed: int = 0) -> np.ndarray:
        """(n, feature) penultimate activations; shape k is sampled with seed ``seed + k``."""
        return self._batched(self.clouds(shapes, seed), self.model.features).numpy().astype(np.float64)

    def predict(self, shapes, seed: int = 0) -> np.ndarray:
        """The class index of each shape."""
        return self._batched(self.clouds(shapes, seed), self.model).argmax(1).numpy()

    def accuracy(self, shapes, labels, seed: int = 0) -> float:
        return float(100.0 * (self.predict(shapes, seed) == np.asarray(labels)).mean())

    # ---- the realism reading
    def fool(self, dataset_shapes, seed: int = 0) -> float:
        """Paper's Fool: % of held-out dataset shapes this real-vs-generated classifier labels generated."""
        self._need_realism()
        return float(100.0 * (self.predict(dataset_shapes, seed) == GENERATED).mean())

    def generated_as_real(self, generated_shapes, seed: int = 0) -> float:
        """The other reading: % of held-out generated shapes labelled real."""
        self._need_realism()
        return float(100.0 * (self.predict(generated_shapes, seed) == REAL).mean())

    def _need_realism(self):
        if self.kind != "pointnet-realism":
            raise SpsmError(
                f"this is a {self.kind} classifier; Fool needs a real-vs-generated one "
                f"(spsm.evaluation.train_realism_classifier)."
            )

    # ---- files
    def save(self, path) -> Path:
        config = {"kind": self.kind, "classes": self.classes, **self.config.to_dict()}
        return save_checkpoint(path, {"pointnet": self.model.state_dict()}, config, extra=self.info)

    @classmethod
    def load(cls, path, kind: str | None = None) -> Classifier:
        payload = load_checkpoint(path)
        cfg = dict(payload["config"])
        found = cfg.pop("kind", None)
        if found not in ("pointnet-category", "pointnet-realism") or (kind is not None and found != kind):
            raise CheckpointError(
                f"checkpoint {path} holds {found or 'no classifier'}, not a {kind or 'PointNet classifier'}."
            )
        classes = cfg.pop("classes")
        cfg["widths"] = tuple(cfg["widths"])
        config = PointNetConfig(**cfg)
        model = PointNet(len(classes), config.widths, config.feature)
        restore(model, payload["states"]["pointnet"], path, "PointNet")
        return cls(model, classes, config, found, payload.get("extra"))


def _augment(clouds: torch.Tensor, config: PointNetConfig, gen: torch.Generator) -> torch.Tensor:
    """A random subset of ``config.points`` points, per-axis scale, jitter, renormalised."""
    b, n, _ = clouds.shape
    idx = torch.argsort(torch.rand(b, n, generator=gen), 1)[:, : config.points]
    x = torch.gather(clouds, 1, idx[..., None].expand(-1, -1, 3))
    x = x * (1 + config.scale_jitter * (2 * torch.rand(b, 1, 3, generator=gen) - 1))
    x = x + config.noise * torch.randn(x.shape, generator=gen)
    x = x - 0.5 * (x.amin(1, keepdim=True) + x.amax(1, keepdim=True))
    return x / x.norm(dim=2).amax(1)[:, None, None]


def fit_pointnet(
    clouds: np.ndarray,
    labels: np.ndarray,
    classes: list[str],
    config: PointNetConfig,
    val_clouds: np.ndarray | None = None,
    val_labels: np.ndarray | None = None,
    kind: str = "pointnet-category",
    progress: bool = True,
    desc: str = "pointnet",
) -> Classifier:
    """Train a PointNet on (M, P, 3) clouds, P >= ``config.points``; keep the best validation epoch
    (highest accuracy, then lowest loss).

    The cross-entropy weights each class by the inverse of its count (all 1 when the counts are equal,
    as ``train_realism_classifier`` draws them by default).  Without validation clouds the last epoch is
    kept.  With ``config.steps`` set, training stops after that many optimisation steps (a pass may end
    early), so the training a classifier gets does not depend on how many clouds it has.
    Deterministic for a given ``config.seed`` (call ``torch.set_num_threads(1)`` for bit-identical runs).
    """
    torch.manual_seed(config.seed)
    gen = torch.Generator().manual_seed(config.seed)
    model = PointNet(len(classes), config.widths, config.feature)
    opt = torch.optim.Adam(model.parameters(), lr=config.lr)
    x_all = torch.from_numpy(np.asarray(clouds, np.float32))
    y_all = torch.from_numpy(np.asarray(labels, np.int64))
    counts = torch.bincount(y_all, minlength=len(classes)).clamp(min=1).float()
    weight = counts.sum() / (len(classes) * counts)
    if val_clouds is not None:
        xv = torch.from_numpy(np.asarray(val_clouds, np.float32)[:, : config.points])
        yv = torch.from_numpy(np.asarray(val_labels, np.int64))
    best, best_score, best_acc, best_epoch, history = None, None, float("nan"), 0, []
    start = time.perf_counter()
    per_epoch = -(-len(x_all) // config.batch)
    epochs = config.epochs if config.steps is None else -(-config.steps // per_epoch)
    budget = epochs * per_epoch if config.steps is None else config.steps
    bar = tqdm(range(epochs), desc=desc, disable=not progress)
    for epoch in bar:
        model.train()
        order = torch.randperm(len(x_all), generator=gen)
        order = order[: min(len(order), (budget - epoch * per_epoch) * config.batch)]  # the last pass may be short
        total = 0.0
        for i in range(0, len(order), config.batch):
            b = order[i : i + config.batch]
            loss = F.cross_entropy(model(_augment(x_all[b], config, gen)), y_all[b], weight=weight)
            opt.zero_grad()
            loss.backward()
            opt.step()
            total += float(loss.detach()) * len(b)
        model.eval()
        if val_clouds is not None:
            with torch.no_grad():
                logits = model(xv)
            acc = float(100.0 * (logits.argmax(1) == yv).float().mean())
            score = (acc, -float(F.cross_entropy(logits, yv, weight=weight)))  # ties: lower validation loss
        else:
            acc, score = float("nan"), (float(epoch), 0.0)
        has_val = val_clouds is not None
        history.append(
            {
                "epoch": epoch + 1,
                "loss": round(total / len(order), 4),
                "val_accuracy": round(acc, 2) if has_val else None,
                "val_loss": round(-score[1], 4) if has_val else None,
            }
        )
        bar.set_postfix(loss=f"{total / len(order):.3f}", val=f"{acc:.1f}")
        if best is None or score > best_score:
            best, best_score, best_acc, best_epoch = copy.deepcopy(model.state_dict()), score, acc, epoch + 1
    model.load_state_dict(best)
    # what is shipped is fp16: use the fp16-rounded weights from here on, so reported figures are the file's
    model.load_state_dict({k: v.half().float() for k, v in model.state_dict().items()})
    info = {
        "best_epoch": best_epoch,
        "steps": budget,
        "seconds": round(time.perf_counter() - start, 1),
        "history": history,
    }
    if val_clouds is not None:
        info["val_accuracy"] = round(best_acc, 2)
    return Classifier(model, classes, config, kind, info)


def train_category_classifier(
    config: PointNetConfig = PointNetConfig(), root=None, progress: bool = True
) -> Classifier:
    """The category classifier from the toy train splits (validation: the val splits), with test accuracy."""
    from ..data.toy_io import load_toy

    def split(name, seed):
        clouds, labels = [], []
        for c, cat in enumerate(CATEGORIES):
            shapes = as_eval_shapes(load_toy(cat, name, root=root))
            # training clouds hold twice the points, so each epoch draws a different subset
            clouds.append(point_clouds(shapes, config.points * (2 if name == "train" else 1), seed + 100_000 * c))
            labels += [c] * len(shapes)
        return np.concatenate(clouds), np.array(labels)

    x, y = split("train", split_seed(config.seed, "train"))
    xv, yv = split("val", split_seed(config.seed, "val"))
    model = fit_pointnet(x, y, list(CATEGORIES), config, xv, yv, "pointnet-category", progress, "category PointNet")
    xt, yt = split("test", split_seed(config.seed, "test"))
    with torch.no_grad():
        pred = model._batched(torch.from_numpy(xt), model.model).argmax(1).numpy()
    model.info["test_accuracy"] = round(float(100.0 * (pred == yt).mean()), 2)
    return model


def write_category_classifier(
    path=None, config: PointNetConfig = PointNetConfig(), progress: bool = True
) -> tuple[Path, dict]:
    """Retrain the shipped category classifier from its seed and write it (by default over the data
    folder's ``checkpoints/pointnet-category.pt``); returns (path, info)."""
    model = train_category_classifier(config, progress=progress)
    return model.save(data_path(CATEGORY_CHECKPOINT) if path is None else path), model.info


def load_category_classifier(path=None) -> Classifier:
    """The shipped category classifier (found by ``spsm.data.locate``), or the one at ``path``."""
    if path is None:
        path = find(
            CATEGORY_CHECKPOINT,
            what="category classifier",
            make="retrain it with `python -m spsm.evaluation classifier --write`",
        )
    return Classifier.load(path, "pointnet-category")


BALANCES = ("counts", "weights")


def train_realism_classifier(
    real_shapes,
    generated_shapes,
    config: PointNetConfig = PointNetConfig(),
    val_real=None,
    val_generated=None,
    progress: bool = True,
    balance: str = "counts",
) -> Classifier:
    """A real-vs-generated PointNet for one category (class 0 "real", 1 "generated").

    ``real_shapes``: dataset shapes (normally the category's train split); ``generated_shapes``:
    generator output.  Optional validation lists pick the best epoch.

    ``balance`` (not in the paper, which does not say how many shapes of each class the PointNet sees):
    ``"counts"`` draws as many real shapes (seeded by ``config.seed``) as there are generated ones;
    ``"weights"`` keeps every real shape and balances the classes by loss weights only.  With 64
    "generated" shapes that are in fact dataset shapes, against the other 336 real ones, the weighted
    classifier calls 0-29 % of the test shapes generated (chair, table; two seeds), with equal counts 47-74 %
    (``rows.held_out_real_row``; ``docs/results.md``).
    """
    if balance not in BALANCES:
        raise SpsmError(f"balance must be one of {', '.join(BALANCES)}; got {balance!r}.")
    real, fake = as_eval_shapes(real_shapes), as_eval_shapes(generated_shapes)
    if balance == "counts" and len(real) > len(fake):
        keep = np.sort(np.random.default_rng(config.seed).choice(len(real), len(fake), replace=False))
        real = [real[k] for k in keep]
    n = config.points * 2
    x = np.concatenate([point_clouds(real, n, config.seed), point_clouds(fake, n, config.seed + 500_000)])
    y = np.array([REAL] * len(real) + [GENERATED] * len(fake))
    xv = yv = None
    if val_real is not None and val_generated is not None:
        vr, vg = as_eval_shapes(val_real), as_eval_shapes(val_generated)
        xv = np.concatenate(
            [point_clouds(vr, config.points, config.seed + 1), point_clouds(vg, config.points, config.seed + 500_001)]
        )
        yv = np.array([REAL] * len(vr) + [GENERATED] * len(vg))
    model = fit_pointnet(x, y, ["real", "generated"], config, xv, yv, "pointnet-realism", progress, "realism PointNet")
    model.info.update(balance=balance, trained_on={"real": len(real), "generated": len(fake)})
    return model


def train_realism_classifiers(
    real_shapes, generated_shapes, config: PointNetConfig, count: int, progress: bool = False, balance: str = "counts"
) -> list[Classifier]:
    """``count`` realism PointNets (``train_realism_classifier``) of seeds ``config.seed``, ``+ 1``, ...: each
    draws its own real shapes (with ``balance="counts"``), initial weights and batches.  Not in the paper:
    Fool read from one classifier trained on a few dozen shapes moves by tens of points with its seed."""
    if count < 1:
        raise SpsmError(f"Fool needs at least one realism classifier, got count={count}.")
    return [
        train_realism_classifier(
            real_shapes, generated_shapes, replace(config, seed=config.seed + k), progress=progress, balance=balance
        )
        for k in range(count)
    ]
