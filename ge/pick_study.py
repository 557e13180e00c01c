"""How good would finished runs' picks be with another validation set?

    python -m ge.pick_study RUN [RUN ...] --validation 900-929 900-999 --judge 800-899
        [--rules best one_se] [--groups 5] [--workers N] [--out FILE]

Each run's validation candidates (``summary.json``: every generation's champion and the best of
the last population) are flown once, with the run's own fitness config (newest checkpoint), on
the validation and judge seeds together. For each validation range, each run picks a candidate
by its own rule (:func:`ge.engine.final_order`; ``--rules`` sets the rules to compare instead)
on that range's episodes, and the judge seeds, which no pick sees, score the pick. Across runs,
every group of ``--groups`` runs takes the run whose pick validated best (:func:`best_run`, the
rule ``baselines.report`` uses); the table sets that tree's judged success beside the group's
best. Candidates are judged as evolved, not trimmed, so each flies once. The judge seeds must
be used nowhere else (training, validation, held-out reports) for the table to mean anything.
"""

from __future__ import annotations

import argparse
import itertools
import json
import math
import statistics
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ge.checkpoint import latest_checkpoint
from ge.config import VALIDATION_RULES
from ge.engine import final_order
from ge.errors import GEError
from ge.executors import build_executor
from ge.fitness import Fitness
from ge.fitnesses.recon import is_recon
from ge.plugins import build_fitness

MAX_GROUPS = 20_000  # more k-run groups than this are sampled (seeded), not enumerated


@dataclass
class Candidates:
    """One run's validation candidates, each flown on every seed of the study."""

    run: Path
    rule: str
    tie_break: tuple[str, ...]
    flown: list[Fitness]


def seed_range(text: str) -> tuple[int, ...]:
    """``"900-929"`` -> seeds 900 to 929 (``"900"``: one seed)."""
    first, _, last = text.partition("-")
    try:
        lo, hi = int(first), int(last or first)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: a seed range is FIRST-LAST") from None
    if hi < lo:
        raise argparse.ArgumentTypeError(f"{text!r}: the last seed is below the first")
    return tuple(range(lo, hi + 1))


def fly_candidates(run: str | Path, seeds: tuple[int, ...], workers: int) -> Candidates:
    """Fly every validation candidate of the finished run in ``run`` on ``seeds``."""
    run = Path(run)
    summary_file = run / "summary.json"
    if not summary_file.is_file():
        raise GEError(f"{run}: a finished run folder needs summary.json")
    listed = json.loads(summary_file.read_text()).get("validation")
    if not listed:
        raise GEError(f"{summary_file}: no validation candidates (the run had no validation)")
    cfg = latest_checkpoint(run).config.with_overrides(workers=workers)
    if not is_recon(cfg):
        raise GEError(f"{run}: only rollout runs fly episodes to judge")
    fitness = build_fitness(cfg)
    executor = build_executor(cfg, fitness)
    try:
        flown = executor.map([(c["phenotype"], seeds) for c in listed])
    finally:
        executor.close()
        getattr(fitness, "close", lambda: None)()
    bad = next((f.extra["error"] for f in flown if f.failed), None)
    if bad is not None:
        raise GEError(f"{summary_file}: a candidate failed to fly: {bad}")
    return Candidates(run, cfg.evaluation.validation_rule, cfg.selection.tie_break, flown)


def on_seeds(fit: Fitness, seeds: Sequence[int]) -> Fitness:
    """``fit`` restricted to the episodes of ``seeds``, as the rollout fitness would give it."""
    wanted = set(seeds)
    episodes = [e for e in fit.extra["episodes"] if e["seed"] in wanted]
    return Fitness(statistics.fmean(e["score"] for e in episodes), {
        "success_rate": statistics.fmean(e["outcome"] == "success" for e in episodes),
        "complexity": fit.extra["complexity"], "depth": fit.extra["depth"],
        "episodes": episodes,
    })


def best_run(picks: Sequence[Fitness | None]) -> int:
    """Index of the run whose pick validated best (value, then fewer nodes; None: no pick)."""
    def rank(i: int) -> tuple[float, float]:
        pick = picks[i]
        if pick is None or not math.isfinite(pick.value):
            return (-math.inf, -math.inf)
        return (pick.value, -pick.get("complexity"))

    return max(range(len(picks)), key=rank)


def study(runs: Sequence[Candidates], validations: Sequence[tuple[int, ...]],
          judge: tuple[int, ...], group: int, seed: int = 0,
          rules: Sequence[str | None] = (None,)) -> list[dict]:
    """One row per pick rule and validation range: the picks' judged success within runs and
    across groups. A rule of None is each run's own."""
    groups = list(itertools.combinations(range(len(runs)), min(group, len(runs))))
    if len(groups) > MAX_GROUPS:
        rng = np.random.default_rng(seed)
        groups = [groups[i] for i in rng.choice(len(groups), MAX_GROUPS, replace=False)]
    rows = []
    for rule, seeds in itertools.product(rules, validations):
        picks, judged = [], []
        for c in runs:
            checked = [on_seeds(f, seeds) for f in c.flown]
            k = final_order(checked, rule or c.rule, c.tie_break)[0]
            picks.append(checked[k])
            judged.append(on_seeds(c.flown[k], judge).extra["success_rate"])
        chosen = [judged[g[best_run([picks[i] for i in g])]] for g in groups]
        best = [max(judged[i] for i in g) for g in groups]
        rows.append({
            "rule": rule or "own", "validation": f"{seeds[0]}-{seeds[-1]}",
            "episodes": len(seeds),
            "within": statistics.fmean(judged),
            "nodes": statistics.fmean(p.get("complexity") for p in picks),
            "across": statistics.fmean(chosen), "best": statistics.fmean(best),
        })
    return rows


def table(rows: Sequence[dict], runs: Sequence[Candidates], judge: tuple[int, ...],
          group: int) -> str:
    """The rows as Markdown, with the best reachable within runs (an oracle on the judge)."""
    oracle = statistics.fmean(max(on_seeds(f, judge).extra["success_rate"] for f in c.flown)
                              for c in runs)
    k = min(group, len(runs))
    lines = [
        f"{len(runs)} runs; judged on seeds {judge[0]}-{judge[-1]} ({len(judge)} episodes); "
        f"the best candidate of each run would score {oracle:.3f} there on average.",
        "",
        f"| rule | validation seeds | episodes | pick's judged success (mean over runs) | nodes | "
        f"groups of {k}: picked run | groups of {k}: best run | behind by |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(f"| {r['rule']} | {r['validation']} | {r['episodes']} | {r['within']:.3f} | "
                     f"{r['nodes']:.1f} | {r['across']:.3f} | {r['best']:.3f} | "
                     f"{r['best'] - r['across']:.3f} |")
    return "\n".join(lines) + "\n"


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m ge.pick_study", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("runs", nargs="+", help="finished run folders")
    parser.add_argument("--validation", type=seed_range, nargs="+", required=True,
                        metavar="FIRST-LAST", help="validation seed ranges to compare")
    parser.add_argument("--judge", type=seed_range, required=True, metavar="FIRST-LAST",
                        help="seeds no pick sees, which score the picks")
    parser.add_argument("--rules", nargs="+", choices=VALIDATION_RULES,
                        help="pick rules to compare (default: each run's own)")
    parser.add_argument("--groups", type=int, default=5, help="runs per group (default 5)")
    parser.add_argument("--workers", type=int, default=0, help="0: one per CPU")
    parser.add_argument("--out", help="also write the table (Markdown) here")
    args = parser.parse_args(argv)
    overlap = set(args.judge) & set().union(*args.validation)
    if overlap:
        parser.error(f"--judge shares seeds with --validation (e.g. {min(overlap)})")
    if args.groups < 1:
        parser.error("--groups must be at least 1")
    seeds = tuple(sorted(set(args.judge).union(*args.validation)))
    try:
        runs = []
        for i, run in enumerate(args.runs):
            print(f"[{i + 1}/{len(args.runs)}] {run}", file=sys.stderr, flush=True)
            runs.append(fly_candidates(run, seeds, args.workers))
    except (GEError, OSError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    rows = study(runs, args.validation, args.judge, args.groups, rules=args.rules or (None,))
    text = table(rows, runs, args.judge, args.groups)
    print(text, end="")
    if args.out:
        Path(args.out).write_text(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
