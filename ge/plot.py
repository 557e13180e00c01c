"""Per-generation plot like the thesis's figures: fitness, success rate, complexity and depth
(PNG). Matplotlib's object API: no pyplot, no backend switched on import."""

from __future__ import annotations

import statistics
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure


def plot_runs(histories: Sequence[Sequence[dict[str, Any]]], path: str | Path, title: str = "",
              labels: Sequence[str] | None = None) -> Path:
    """Best fitness so far, population success rate, best complexity and depth per generation
    of several runs: a line per run (thin grey, or coloured with ``labels``) and their mean (the
    thesis's figures, over several seeds)."""
    panels = (("best_so_far", "best fitness so far"), ("success_rate", "population success rate"),
              ("complexity_best", "best tree: nodes"), ("depth_best", "best tree: depth"))
    fig = Figure(figsize=(7, 9))
    axes = fig.subplots(len(panels), 1, sharex=True, squeeze=False)[:, 0]
    common = min(len(h) for h in histories)  # the mean only where every run has a record
    for ax, (key, label) in zip(axes, panels, strict=True):
        mean = [statistics.fmean(float("nan") if h[g][key] is None else h[g][key]
                                 for h in histories) for g in range(common)]
        ax.plot(range(common), mean, color="C0" if not labels else "0.3", lw=2.5,
                alpha=0.6 if labels else 1.0, label=f"mean of {len(histories)} runs", zorder=1)
        for k, h in enumerate(histories):
            style = {"color": f"C{(k + 1) % 10}", "lw": 1.2, "label": labels[k]} if labels \
                else {"color": "0.7", "lw": 0.8}
            ax.plot([r["generation"] for r in h], _series(h, key), zorder=2, **style)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    axes[0].legend(loc="lower right", fontsize=8)
    if title:
        axes[0].set_title(title)
    axes[-1].set_xlabel("generation")
    fig.tight_layout()
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    return out


def _series(history: Sequence[dict[str, Any]], key: str) -> list[float]:
    return [float("nan") if h[key] is None else h[key] for h in history]


def plot_history(history: Sequence[dict[str, Any]], path: str | Path, title: str = "") -> Path:
    """Draw best/mean/median fitness, the population's success rate (when the fitness reports
    one), best/mean complexity and depth per generation."""
    gens = [h["generation"] for h in history]
    panels = (
        ("fitness", (("best", "best"), ("mean", "mean"), ("median", "median"),
                     ("best_so_far", "best so far"))),
        ("success rate", (("success_rate", "population"),)),
        ("complexity (nodes)", (("complexity_best", "best individual"),
                                ("complexity_mean", "population mean"))),
        ("depth", (("depth_best", "best individual"), ("depth_mean", "population mean"))),
    )
    if not any(h.get("success_rate") for h in history):
        panels = tuple(p for p in panels if p[0] != "success rate")
    fig = Figure(figsize=(7, 2.6 * len(panels)))
    axes = fig.subplots(len(panels), 1, sharex=True, squeeze=False)[:, 0]
    for ax, (label, lines) in zip(axes, panels, strict=True):
        for key, name in lines:
            style = "--" if key == "best_so_far" else "-"
            ax.plot(gens, _series(history, key), style, label=name)
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
        ax.legend(loc="best", fontsize=8)
    axes[-1].set_xlabel("generation")
    if title:
        axes[0].set_title(title)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, dpi=110)
    return out
