"""Success by generator template: a comparison's episodes on generator draws split by the
ground and the air template each draw was made from (its ``Scenario.kind``,
``recon_env.generator``), so a capability a tree lacks shows as a template it fails.

    python -m baselines.breakdown runs/compare/episodes.csv

``python -m baselines.compare`` writes the same table to ``by_template.md`` whenever it flies
generator draws (``--generated``). Episodes of other scenarios are left out.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from baselines.episodes_csv import EpisodesFileError, read_columns
from recon_env.generator import AIR_TEMPLATES, GROUND_TEMPLATES, template_of

NEEDED = ("tree", "flight_model", "kind", "outcome")  # the episodes.csv columns read here


@dataclass
class Tally:
    """One tree on one flight model: episodes and successes, pooled and by template."""

    tree: str
    flight_model: str
    episodes: int = 0
    success: int = 0
    shot_down: int = 0
    by_template: dict[str, list[int]] = field(default_factory=dict)  # "ground none": [won, n]

    def add(self, kind: str, outcome: str) -> None:
        won = outcome == "success"
        self.episodes += 1
        self.success += won
        self.shot_down += outcome == "shot_down"
        for table in ("ground", "air"):
            cell = self.by_template.setdefault(f"{table} {template_of(kind, table)}", [0, 0])
            cell[0] += won
            cell[1] += 1


def is_generated(kind: str) -> bool:
    """Whether a kind tag is a generator draw's (``"PRESET:GROUND+AIR"``)."""
    return (template_of(kind, "ground") in GROUND_TEMPLATES
            and template_of(kind, "air") in AIR_TEMPLATES)


def tally(episodes: Iterable[tuple[str, str, str, str]]) -> list[Tally]:
    """One :class:`Tally` per (tree, flight model), in order of first appearance, from
    (tree, flight model, kind, outcome) of every episode; non-generator episodes are skipped."""
    tallies: dict[tuple[str, str], Tally] = {}
    for tree, flight_model, kind, outcome in episodes:
        if is_generated(kind):
            tallies.setdefault((tree, flight_model), Tally(tree, flight_model)).add(kind, outcome)
    return list(tallies.values())


def to_markdown(tallies: Sequence[Tally]) -> str:
    """The table: a row per tree and flight model, success pooled and per template (its
    episodes in brackets), templates in the generator's order; "" when there is nothing."""
    if not tallies:
        return ""
    seen = {t for tally_ in tallies for t in tally_.by_template}
    columns = [f"{table} {name}" for table, names in (("ground", GROUND_TEMPLATES),
                                                      ("air", AIR_TEMPLATES))
               for name in names if f"{table} {name}" in seen]
    lines = ["| tree | model | episodes | success | shot down | " + " | ".join(columns) + " |",
             "|---" * (5 + len(columns)) + "|"]
    for t in tallies:
        cells = []
        for column in columns:
            won, n = t.by_template.get(column, (0, 0))
            cells.append(f"{won / n:.2f} ({n})" if n else "-")
        lines.append(f"| {t.tree} | {t.flight_model} | {t.episodes} | {t.success / t.episodes:.3f}"
                     f" | {t.shot_down} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``python -m baselines.breakdown``."""
    parser = argparse.ArgumentParser(prog="python -m baselines.breakdown", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("episodes", type=Path, help="an episodes.csv written by baselines.compare")
    args = parser.parse_args(argv)
    try:
        table = to_markdown(tally(read_columns([args.episodes], NEEDED)))
    except EpisodesFileError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if not table:
        print(f"error: {args.episodes}: no episode on a generator draw", file=sys.stderr)
        return 2
    print(table, end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
