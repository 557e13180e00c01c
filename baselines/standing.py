"""How each tree stands against reference trees, from a comparison's episodes: its success
pooled over every scenario row, its lead over the better reference (the one with the higher
pooled success), whether it is level (at least the better reference's minus ``--margin``, issue
23's 0.02), and its worst row: the largest loss, on one row (a suite file, a generated set), to
the best reference on that row.

    python -m baselines.standing runs/suite/episodes.csv --against baseline classify_first

Several ``episodes.csv`` files are read as one (a tree flown alone beside the references' own
flight of the same episodes); an episode in two of them is refused, not counted twice. Rows are
the ``pooled_as`` labels of ``baselines.compare``; pooling rows (``suite v1 (all 15)``,
``gen: all N sets``) are not in ``episodes.csv``, so nothing is counted twice. Each flight model
is judged on its own. Files given with ``--references-in`` are read for the references'
episodes alone, so the references' own flight can be read from a file that also holds other
trees, whose names may clash with the trees judged (a seeded arm's ``seed5 (evolved)`` beside
an unseeded one's):

    python -m baselines.standing out/l33_jsb/episodes.csv \\
        --references-in out/l25_jsb/episodes.csv --against baseline classify_first
"""

from __future__ import annotations

import argparse
import statistics
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from baselines.episodes_csv import EpisodesFileError, read_columns

NEEDED = ("tree", "pooled_as", "flight_model", "outcome", "scenario", "seed")  # columns read
LEVEL_MARGIN = 0.02  # issue 23: level is at least the better baseline's success minus this
FAR_BEHIND = 0.15  # issue 23: never more than this behind the better baseline on one suite file


class StandingError(ValueError):
    """Episodes that cannot be judged as asked; the message names the tree."""


@dataclass(frozen=True)
class Standing:
    """One tree on one flight model against the references."""

    tree: str
    flight_model: str
    episodes: int
    success: float
    lead: float  # over the better reference, pooled
    level: bool
    worst_row: str
    worst_gap: float  # its success there minus the best reference's (negative: behind)
    far_behind: tuple[str, ...]  # rows more than FAR_BEHIND behind the best reference


def standings(episodes: Sequence[tuple[str, ...]], against: Sequence[str],
              margin: float = LEVEL_MARGIN) -> list[Standing]:
    """A :class:`Standing` for every tree that is not a reference, per flight model, in order
    of first appearance, from (tree, row, flight model, outcome, scenario, seed) of every
    episode. Every tree must have flown the rows the first reference flew, and no episode may
    be given twice (the same flight in two files)."""
    tally: dict[tuple[str, str], dict[str, list[int]]] = {}
    seen: set[tuple[str, ...]] = set()
    for tree, row, flight_model, outcome, scenario, seed in episodes:
        if (tree, flight_model, scenario, seed) in seen:
            raise StandingError(f"{tree}: {flight_model} episode {scenario} seed {seed} is "
                                f"given twice")
        seen.add((tree, flight_model, scenario, seed))
        cell = tally.setdefault((flight_model, tree), {}).setdefault(row, [0, 0])
        cell[0] += outcome == "success"
        cell[1] += 1
    models = list(dict.fromkeys(model for model, _ in tally))
    result = []
    for model in models:
        refs = [tally.get((model, name)) for name in against]
        missing = [name for name, rows in zip(against, refs, strict=True) if rows is None]
        if missing:
            raise StandingError(f"{missing[0]}: no {model} episodes of this reference tree")
        rows = list(refs[0])
        for name, ref in zip(against, refs, strict=True):
            if set(ref) != set(rows):
                raise StandingError(f"{name}: flew other rows than {against[0]} on {model}")
        best_row = {r: max(ref[r][0] / ref[r][1] for ref in refs) for r in rows}
        better = max(_pooled(ref) for ref in refs)
        for (m, tree), mine in tally.items():
            if m != model or tree in against:
                continue
            if set(mine) != set(rows):
                raise StandingError(f"{tree}: flew other rows than the references on {model}")
            gaps = {r: mine[r][0] / mine[r][1] - best_row[r] for r in rows}
            worst = min(gaps, key=gaps.get)
            success = _pooled(mine)
            result.append(Standing(
                tree, model, sum(n for _, n in mine.values()), success, success - better,
                success >= better - margin - 1e-12, worst, gaps[worst],
                tuple(r for r in rows if gaps[r] < -FAR_BEHIND - 1e-12)))
    return result


def _pooled(rows: dict[str, list[int]]) -> float:
    return sum(won for won, _ in rows.values()) / sum(n for _, n in rows.values())


def to_markdown(found: Sequence[Standing], against: Sequence[str]) -> str:
    """The table, and a line per flight model counting the trees level, with the median and
    range of their pooled success (issue 23 reports a configuration's seeds that way)."""
    lines = [f"| tree | model | episodes | success | lead over the better of {', '.join(against)} "
             f"| level | worst row (its gap) | rows more than {FAR_BEHIND} behind |",
             "|---|---|---|---|---|---|---|---|"]
    for s in found:
        lines.append(f"| {s.tree} | {s.flight_model} | {s.episodes} | {s.success:.3f} "
                     f"| {s.lead:+.3f} | {'yes' if s.level else 'no'} "
                     f"| {s.worst_row} ({s.worst_gap:+.2f}) | {', '.join(s.far_behind) or '-'} |")
    for model in dict.fromkeys(s.flight_model for s in found):
        mine = [s.success for s in found if s.flight_model == model]
        level = sum(s.level for s in found if s.flight_model == model)
        lines.append(f"\n{model}: {level} of {len(mine)} level; success median "
                     f"{statistics.median(mine):.3f} ({min(mine):.3f}-{max(mine):.3f})")
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``python -m baselines.standing``."""
    parser = argparse.ArgumentParser(prog="python -m baselines.standing", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("episodes", type=Path, nargs="+",
                        help="episodes.csv files written by baselines.compare")
    parser.add_argument("--against", nargs="+", default=["baseline", "classify_first"],
                        help="the reference trees, by their name in episodes.csv")
    parser.add_argument("--margin", type=float, default=LEVEL_MARGIN,
                        help="level: at least the better reference's success minus this")
    parser.add_argument("--references-in", type=Path, nargs="+", default=[], metavar="EPISODES",
                        help="episodes.csv files read for the references' episodes alone")
    args = parser.parse_args(argv)
    try:
        episodes = read_columns(args.episodes, NEEDED)
        if args.references_in:
            episodes = [*episodes, *(e for e in read_columns(args.references_in, NEEDED)
                                     if e[0] in args.against)]
        found = standings(episodes, args.against, args.margin)
    except (EpisodesFileError, StandingError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if not found:
        print(f"error: {args.episodes[0]}: no tree besides the references", file=sys.stderr)
        return 2
    print(to_markdown(found, args.against), end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
