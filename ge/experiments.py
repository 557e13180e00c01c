"""Repeated independent runs and their result tables (run by hand; slow).

    python -m ge.experiments recon --config ge/configs/recon_experiment.toml --seeds 10 \\
        --scenarios scenario1 scenario2 scenario3 --jobs 2 --out runs/experiments
    python -m ge.experiments santafe --config ge/configs/santafe.toml --seeds 30 --jobs 2

Each run is an ordinary evolution (serial evaluation) with its own run seed and output folder
(``--seeds 10``: run seeds 1-10; ``--seeds 11-20``: those ten only); ``--jobs`` runs that many
evolutions side by side. Columns: *best tree succeeds* (success rate 1 on the evaluation seeds),
*new successful tree* (it succeeds and its fitness beats the best of generation 0, so it was not in
generation 0), *success found after gen 0* (generation 0 had no successful tree at all), the
generation of the first success, and, for recon, the success rate on unseen seeds of the tree users
get (trimmed, else pruned, else as evolved) and its nodes. ``--set section.key=value`` overrides
the config; ``--reuse`` reads the runs already finished in ``OUT``, picking a run's tree again when
the config's validation changed (``ge.run.reuse_run``). ``--scenarios`` runs one experiment per
scenario, each trained on that scenario alone, in the folder ``OUT/SCENARIO`` (a variant family
``scenario1~*``: ``scenario1~all``); without it the config's own scenarios are trained on, in
``OUT/recon``. The table goes to stdout and to ``OUT/table.md``, the per-run records to
``OUT/runs.json``; runs of other seeds that an earlier command recorded there stay in both files
(``--seeds 11-20`` after ``--seeds 10``: a table of all twenty). Killing the experiment (Ctrl-C or
SIGTERM) ends its workers' evolutions too; each can be resumed from its last checkpoint.
"""

from __future__ import annotations

import argparse
import json
import multiprocessing
import os
import statistics
import sys
import threading
import time
from collections.abc import Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path
from typing import Any

from ge.config import RunConfig, load_config
from ge.errors import GEError
from ge.fitnesses.recon import RolloutFitness, is_recon, settings
from ge.pick_study import seed_range
from ge.run import check_folder, reuse_run, run_evolution


def exit_with(parent: int) -> None:
    """Pool initializer: end this worker once the experiment process ``parent`` is gone, so a
    SIGTERM to it (which the workers do not get) does not leave whole evolutions running and
    holding their folders (their checkpoints are atomic: such runs can be resumed)."""
    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(0.5)
        os._exit(1)

    threading.Thread(target=watch, name="exit-with-parent", daemon=True).start()


def job_config(cfg: RunConfig, seed: int, scenario: str | None, out: str) -> RunConfig:
    """The config of one run: ``cfg`` with the run's seed and folder, trained on ``scenario``
    alone when it is given."""
    cfg = cfg.with_overrides(seed=seed, out=out, workers=1, progress=False)
    if scenario is None:
        return cfg
    if not is_recon(cfg):
        raise GEError(f"{cfg.path}: --scenarios needs a rollout fitness")
    return replace(cfg, fitness=replace(cfg.fitness, settings={**cfg.fitness.settings,
                                                               "scenarios": [scenario]}))


def one_run(config: str, assignments: tuple[str, ...], seed: int, scenario: str | None,
            out: str, test_seeds: tuple[int, ...] = (), reuse: bool = False,
            overwrite: bool = False) -> dict[str, Any]:
    """Run one evolution (or, with ``reuse``, read the finished run in ``out``) and return its
    record; ``test_seeds`` re-fly the tree users get (trimmed, else pruned, else as evolved)."""
    cfg = job_config(load_config(config, assignments), seed, scenario, out)
    folder = Path(out)
    if reuse and (folder / "summary.json").is_file():
        summary = reuse_run(cfg)
        history = [json.loads(line) for line in
                   (folder / "generations.jsonl").read_text().splitlines() if line]
    else:
        result = run_evolution(cfg, progress=False, overwrite=overwrite)
        summary, history = result.summary, result.state.history
    extra, tree = summary["best_extra"], summary.get("tree", {})
    flown = tree.get("trimmed") or tree.get("pruned") or summary["best_phenotype"]
    unseen = flown_complexity = None
    if is_recon(cfg) and test_seeds and flown is not None:
        check = RolloutFitness.from_settings(settings(cfg))(flown, tuple(test_seeds))
        unseen, flown_complexity = check.extra["success_rate"], check.extra["complexity"]
    return {
        "scenario": scenario or (" ".join(settings(cfg).scenarios) if is_recon(cfg) else "-"),
        "seed": seed,
        "best_fitness": summary["best_fitness"],
        "best_success": extra.get("success_rate", 0.0) >= 1.0,
        "first_success": summary["first_success_generation"],
        "gen0_success": history[0]["successful"] > 0,
        "gen0_best": history[0]["best"],
        "complexity": extra.get("complexity"),
        "depth": extra.get("depth"),
        "unseen_success": unseen,
        "flown_complexity": flown_complexity,
        "evaluations": summary["evaluations"],
        "wall_time": summary["wall_time"],
        "best_phenotype": summary["best_phenotype"],
        "pruned": tree.get("pruned"),
        "trimmed": tree.get("trimmed"),
    }


def _mean_sd(values: Sequence[float]) -> str:
    if not values:
        return "-"
    sd = statistics.stdev(values) if len(values) > 1 else 0.0
    return f"{statistics.fmean(values):.2f} ± {sd:.2f}"


def table(records: Sequence[dict[str, Any]]) -> str:
    """Markdown table, one row per scenario."""
    lines = [
        "| scenario | runs | best tree succeeds | new successful tree | "
        "success found after gen 0 | "
        "first success gen (median, range) | gen 0 had success | best fitness | complexity | "
        "depth | success on unseen seeds | per run | nodes flown |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for scenario in dict.fromkeys(r["scenario"] for r in records):
        rows = [r for r in records if r["scenario"] == scenario]
        gens = [r["first_success"] for r in rows if r["first_success"] is not None]
        unseen = [r["unseen_success"] for r in rows if r["unseen_success"] is not None]
        later = sum(r["best_success"] and not r["gen0_success"] for r in rows)
        new = sum(r["best_success"] and (not r["gen0_success"] or r["gen0_best"] is None
                                         or r["best_fitness"] > r["gen0_best"]) for r in rows)
        span = (f"{statistics.median(gens):g} ({min(gens)}-{max(gens)})" if gens else "-")
        lines.append(
            f"| {scenario} | {len(rows)} | {sum(r['best_success'] for r in rows)}/{len(rows)} | "
            f"{new}/{len(rows)} | {later}/{len(rows)} | {span} | "
            f"{sum(r['gen0_success'] for r in rows)}/{len(rows)} "
            f"| {_mean_sd([r['best_fitness'] for r in rows])} "
            f"| {_mean_sd([r['complexity'] for r in rows])} "
            f"| {_mean_sd([r['depth'] for r in rows])} "
            f"| {_mean_sd(unseen)} | {' '.join(f'{u:.2f}' for u in unseen) or '-'} "
            f"| {_mean_sd([r['flown_complexity'] for r in rows if r.get('flown_complexity')])} |"
        )
    return "\n".join(lines)


def run_seeds(text: str) -> tuple[int, ...]:
    """``--seeds``: ``"10"`` -> run seeds 1 to 10, ``"11-20"`` -> 11 to 20."""
    if "-" in text:
        return seed_range(text)
    try:
        count = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: expected N or FIRST-LAST") from None
    if count < 1:
        raise argparse.ArgumentTypeError(f"{text!r}: at least one run")
    return tuple(range(1, count + 1))


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point of ``python -m ge.experiments``."""
    parser = argparse.ArgumentParser(prog="python -m ge.experiments", description=__doc__)
    parser.add_argument("kind", choices=["recon", "santafe"])
    parser.add_argument("--config", required=True)
    parser.add_argument("--seeds", type=run_seeds, default=run_seeds("10"),
                        help="runs per scenario: N for run seeds 1..N, or FIRST-LAST "
                             "(e.g. 11-20 for ten fresh seeds)")
    parser.add_argument("--scenarios", nargs="*", default=None,
                        help="recon: one experiment per scenario, each trained on it alone "
                             "(default: one experiment on the config's own scenarios)")
    parser.add_argument("--jobs", type=int, default=1)
    parser.add_argument("--out", default="runs/experiments")
    parser.add_argument("--test-seeds", type=int, nargs="*", default=list(range(1000, 1005)),
                        help="recon: seeds the run's tree is re-flown on (not used in evolution)")
    parser.add_argument("--set", dest="assignments", action="append", default=[],
                        metavar="SECTION.KEY=VALUE")
    parser.add_argument("--reuse", action="store_true",
                        help="read runs already finished in OUT instead of evolving them again")
    parser.add_argument("--overwrite", action="store_true",
                        help="evolve again into run folders that hold runs (replacing them)")
    args = parser.parse_args(argv)
    scenarios = args.scenarios or [None]  # None: the config's own scenarios
    assignments = tuple(args.assignments)
    out = Path(args.out)
    test_seeds = tuple(args.test_seeds) if args.kind == "recon" else ()
    jobs = [(args.config, assignments, seed, scenario,
             str(out / (scenario or args.kind).replace("*", "all") / f"seed{seed}"), test_seeds,
             args.reuse, args.overwrite)
            for scenario in scenarios for seed in args.seeds]
    try:  # fail fast on a bad config or a folder that cannot be used as asked
        cfg = load_config(args.config, assignments)
        for _, _, seed, scenario, folder, *_ in jobs:
            check_folder(job_config(cfg, seed, scenario, folder), args.reuse, args.overwrite)
        earlier = read_records(out / "runs.json")  # runs of other seeds stay recorded
    except GEError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    records = []
    with ProcessPoolExecutor(args.jobs, mp_context=multiprocessing.get_context("spawn"),
                             initializer=exit_with, initargs=(os.getpid(),)) as pool:
        for record in pool.map(one_run, *zip(*jobs, strict=True)):
            records.append(record)
            print(f"{record['scenario']} seed {record['seed']}: best {record['best_fitness']:.3f}"
                  f" success={record['best_success']} first={record['first_success']} "
                  f"({record['wall_time']:.0f} s)", flush=True)
    out.mkdir(parents=True, exist_ok=True)
    recorded = merged(earlier, records)
    (out / "runs.json").write_text(json.dumps(recorded, indent=2) + "\n")
    (out / "table.md").write_text(table(recorded) + "\n")
    print(table(records))
    if len(recorded) > len(records):
        print(f"{out / 'table.md'}: all {len(recorded)} runs recorded in {out}, these and "
              f"{len(recorded) - len(records)} from earlier commands")
    return 0


def read_records(path: Path) -> list[dict[str, Any]]:
    """The run records of an earlier experiment's ``runs.json`` ([] when there is none)."""
    if not path.is_file():
        return []
    try:
        records = json.loads(path.read_text())
        if isinstance(records, list) and all(
                isinstance(r, dict) and {"scenario", "seed"} <= r.keys() for r in records):
            return records
    except (json.JSONDecodeError, UnicodeDecodeError):
        pass
    raise GEError(f"{path}: not the runs.json of an experiment; move it away or pass another --out")


def merged(earlier: list[dict[str, Any]], records: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """The earlier records with this command's runs in place of theirs (by scenario and seed),
    scenarios in the order they first came, seeds ascending."""
    ran = {(r["scenario"], r["seed"]) for r in records}
    kept = [r for r in earlier if (r["scenario"], r["seed"]) not in ran]
    order = {scenario: i for i, scenario in enumerate(dict.fromkeys(r["scenario"]
                                                                      for r in kept + records))}
    return sorted(kept + records, key=lambda r: (order[r["scenario"]], r["seed"]))


if __name__ == "__main__":
    sys.exit(main())
