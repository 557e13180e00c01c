"""Per-generation plot like the thesis's figures: fitness, success rate, complexity and depth
(PNG). Matplotlib's object API: no pyplot, no backend switched on import."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure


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
