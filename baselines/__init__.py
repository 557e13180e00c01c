"""Hand-coded baseline recon trees, and the comparison and robustness experiments.

``baselines.load_tree(name)`` reads a shipped tree (``baselines/trees/NAME.bt``: the hand-coded
baselines, and ``evolved_experimentN``, the tree experiment report N picked and evaluated);
``baselines.list_trees()`` names them. ``python -m baselines.compare`` evaluates trees on
scenarios x seeds x flight models.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path

TREE_DIR = "trees"


def list_trees() -> list[str]:
    """Names of the shipped trees: the hand-coded baselines (``baseline`` is the chosen one)
    and the experiment reports' evolved picks (``evolved_experimentN``)."""
    root = resources.files("baselines") / TREE_DIR
    return sorted(p.name[:-3] for p in root.iterdir() if p.name.endswith(".bt"))


def tree_path(name_or_path: str | Path) -> Path:
    """The file of a shipped tree (baseline or evolved pick) by name, or a tree file by
    path."""
    text = str(name_or_path)
    shipped = Path(str(resources.files("baselines") / TREE_DIR / f"{text}.bt"))
    if not text.endswith(".bt") and shipped.is_file():
        return shipped
    path = Path(name_or_path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: no such tree file, and not a shipped baseline "
                                f"({', '.join(list_trees())})")
    return path


def load_tree(name_or_path: str | Path) -> str:
    """The text of a shipped tree (by name) or of a tree file (by path)."""
    return tree_path(name_or_path).read_text(encoding="utf-8")
