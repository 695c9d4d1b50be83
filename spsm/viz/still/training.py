"""The still of a training run: loss per step and validation metric per epoch, per module."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from ..palette import part_colour
from .axes import save_png


def plot_training_curves(histories: dict, path=None, dpi=100):
    """Training loss per step and the validation metric per epoch, one panel per module.

    ``histories`` maps a module name to its ``spsm.train.loop.History``; with ``path`` the figure is
    also written as a PNG (atomically).  Returns the figure.
    """
    names = list(histories)
    fig, axes = plt.subplots(1, len(names), figsize=(4.2 * len(names), 3.2), squeeze=False)
    for ax, name in zip(axes[0], names):
        h = histories[name]
        losses = np.asarray(h.losses, float)
        ax.plot(losses, color=part_colour(0), alpha=0.35, linewidth=0.8)
        if len(losses) >= 10:
            k = max(1, len(losses) // 20)
            smooth = np.convolve(losses, np.ones(k) / k, mode="valid")
            ax.plot(np.arange(k - 1, len(losses)), smooth, color=part_colour(0), linewidth=1.5)
        ax.set_xlabel("step")
        ax.set_ylabel("loss", color=part_colour(0))
        ax.set_title(name)
        if h.val:
            epochs = list(getattr(h, "val_epochs", None) or range(len(h.val)))  # the validated epochs
            per_epoch = len(losses) / (epochs[-1] + 1)
            twin = ax.twinx()
            twin.plot((np.asarray(epochs) + 1) * per_epoch, h.val, "o-", color=part_colour(1))
            twin.set_ylabel("validation metric (0-100)", color=part_colour(1))
    fig.tight_layout()
    if path is not None:
        save_png(fig, path, dpi=dpi)
    return fig


def plot_live_run(run):
    """A lesson's short run (``spsm.course.train_live``): its loss per step with the validation metric per
    epoch, and its test metric before training, after, and for the shipped checkpoint."""
    fig, axes = plt.subplots(1, 2, figsize=(8.4, 3.2), gridspec_kw={"width_ratios": [1.6, 1]})
    ax = axes[0]
    losses = np.asarray(run.losses, float)
    ax.plot(losses, color=part_colour(0), alpha=0.35, linewidth=0.8)
    k = max(1, len(losses) // 15)
    smooth = np.convolve(losses, np.ones(k) / k, mode="valid")
    ax.plot(np.arange(k - 1, len(losses)), smooth, color=part_colour(0), linewidth=1.5)
    ax.set_xlabel("step")
    ax.set_ylabel("loss", color=part_colour(0))
    ax.set_title(f"{run.name}: this run")
    if run.val:
        per_epoch = len(losses) / len(run.val)
        twin = ax.twinx()
        twin.plot((np.arange(len(run.val)) + 1) * per_epoch, run.val, "o-", color=part_colour(1))
        twin.set_ylabel("validation " + run.metric, color=part_colour(1))
    bars = axes[1].bar(
        ["before", "after", "shipped"], [run.before, run.after, run.shipped], color=[part_colour(i) for i in (7, 0, 2)]
    )
    axes[1].bar_label(bars, fmt="%.1f")
    axes[1].set(ylim=(0, 105), ylabel=run.metric, title="the 200 test steps")
    fig.tight_layout()
    return fig


LABELS = {"attach_acc": "Attach Acc", "avg_rank": "Avg Rank", "edge_acc": "Edge Acc"}


def plot_time_to_accuracy(curves: dict, targets: dict | None = None, budgets: dict | None = None, path=None, dpi=100):
    """Metric against training CPU seconds, one panel per module (``benchmarks/train.py --curve --test-curve``).

    ``curves`` maps a module to its curve (``cpu_s``, ``val``, optional ``test_each_validation``, ``metric``);
    ``targets`` draws a horizontal line per module, ``budgets`` a vertical one (seconds of one core).
    """
    names = list(curves)
    fig, axes = plt.subplots(1, len(names), figsize=(4.2 * len(names), 3.2), squeeze=False)
    for ax, name in zip(axes[0], names):
        c = curves[name]
        ax.plot(c["cpu_s"], c["val"], "o--", color=part_colour(1), markersize=3, label="validation (100 steps)")
        if c.get("test_each_validation"):
            ax.plot(c["cpu_s"], c["test_each_validation"], "o-", color=part_colour(0), markersize=3, label="test (200)")
        if targets and name in targets:
            ax.axhline(targets[name], color="grey", linewidth=0.8, linestyle=":", label=f"target {targets[name]:g}")
        if budgets and name in budgets:
            ax.axvline(budgets[name], color="grey", linewidth=0.8, label="budget")
        ax.set(xlabel="training CPU seconds (one thread)", ylabel=LABELS.get(c.get("metric"), c.get("metric", "")))
        ax.set_title(name)
        ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    if path is not None:
        save_png(fig, path, dpi=dpi)
    return fig
