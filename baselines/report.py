"""The thesis's experiments as configs, and the report generator.

    python -m baselines.report --config experiment1 [--reuse] [--workers N]

An experiment config (``baselines/configs/NAME.toml`` or a path) names a ge config (a path
relative to the experiment file, or anything ``ge.config.load_config`` takes), the GE
seeds to train with, the baseline trees, and how to evaluate. The generator (1) runs GE once
per seed (or, with ``--reuse``, reads the runs already in the output folder), (2) evaluates the
best tree of every run (simplified, pruned and trimmed) and the baselines on the training
scenario and on held-out variants, on every flight model, with the same seeds, (3) writes a
Markdown report with the per-generation plots over all runs, the best evolved tree next to the
baseline (text and picture), the comparison table, and a plain statement of where evolution beat
the baseline.

The evolved tree the verdict speaks for is picked before any evaluation row is seen: the run
whose chosen tree scored best where it was chosen (its validation variants, seeds 900-929 in the
shipped configs), fewer nodes on ties. The held-out rows judge it and never choose it; the best
baseline, hand-written and few, is taken per row, which can only flatter the baseline.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import sys
import tomllib
from collections.abc import Sequence
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import bt
import recon_env
from baselines import load_tree
from baselines.compare import compare, load_entry, scenario_list, to_markdown
from ge.errors import GEError
from recon_env.variants import FAMILY


class ExperimentError(ValueError):
    """A malformed experiment config; the message names the file and key."""


@dataclass(frozen=True)
class Experiment:
    name: str
    title: str
    ge_config: str
    ge_seeds: tuple[int, ...]
    baselines: tuple[str, ...] = ("baseline",)
    eval_seeds: int = 30
    heldout: int = 5
    heldout_seeds: int = 0  # episodes per held-out variant (0: eval_seeds)
    flight_models: tuple[str, ...] = ("kinematic",)
    out: str = "results"
    report: str = ""
    notes: str = ""
    source: str = field(default="<memory>", compare=False)


def load_experiment(name_or_path: str | Path) -> Experiment:
    """Read and validate an experiment config (shipped name or TOML path)."""
    text = str(name_or_path)
    shipped = Path(str(resources.files("baselines") / "configs" / f"{text}.toml"))
    path = shipped if not text.endswith(".toml") and shipped.is_file() else Path(text)
    if not path.is_file():
        raise ExperimentError(f"{path}: no such experiment config")
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as exc:
        raise ExperimentError(f"{path}: not valid TOML: {exc}") from exc
    table = data.get("experiment")
    if not isinstance(table, dict) or set(data) != {"experiment"}:
        raise ExperimentError(f"{path}: expected exactly one [experiment] table")
    known = {f for f in Experiment.__dataclass_fields__ if f != "source"}
    unknown = sorted(set(table) - known)
    if unknown:
        raise ExperimentError(f"{path}: [experiment]: unknown key(s) {', '.join(unknown)}; "
                              f"known: {', '.join(sorted(known))}")
    for key in ("name", "title", "ge_config", "ge_seeds"):
        if key not in table:
            raise ExperimentError(f"{path}: [experiment].{key} is required")
    try:
        exp = Experiment(**{k: tuple(v) if isinstance(v, list) else v for k, v in table.items()},
                         source=str(path))
    except TypeError as exc:
        raise ExperimentError(f"{path}: [experiment]: {exc}") from exc
    beside = path.parent / exp.ge_config
    if not Path(exp.ge_config).is_absolute() and beside.is_file():
        exp = dataclasses.replace(exp, ge_config=str(beside))
    bad = [f for f in exp.flight_models if f not in recon_env.flight.FLIGHT_MODELS]
    if (bad or not exp.ge_seeds or exp.eval_seeds < 1 or exp.heldout < 0
            or exp.heldout_seeds < 0):
        raise ExperimentError(f"{path}: [experiment]: need ge_seeds, eval_seeds >= 1, heldout >= "
                              f"0, heldout_seeds >= 0 and flight_models among "
                              f"{recon_env.flight.FLIGHT_MODELS}")
    return exp


def run_dirs(exp: Experiment, reuse: bool, workers: int | None,
             overwrite: bool = False) -> list[Path]:
    """One GE run per seed; with ``reuse``, a finished run is read instead (its final pick made
    again if the ge config now picks differently, ``ge.run.reuse_run``); a folder holding a run
    that is not reused is refused unless ``overwrite``; every folder is checked before the
    first run (``ge.run.check_folder``)."""
    from ge.config import load_config
    from ge.run import check_folder, reuse_run, run_evolution

    cfg = load_config(exp.ge_config)
    runs = [cfg.with_overrides(seed=seed, out=str(Path(exp.out) / exp.name / f"ge-seed{seed}"),
                               workers=workers) for seed in exp.ge_seeds]
    for run_cfg in runs:
        check_folder(run_cfg, reuse, overwrite)
    for run_cfg in runs:
        if reuse and (Path(run_cfg.run.out) / "summary.json").is_file():
            reuse_run(run_cfg, progress=True)
        else:
            run_evolution(run_cfg, progress=True, overwrite=overwrite)
    return [Path(run_cfg.run.out) for run_cfg in runs]


def training_scenario(exp: Experiment) -> str:
    """The scenario GE trains on (the first listed; a variant family names its scenario)."""
    from ge.config import load_config
    from ge.fitnesses.recon import settings

    scenarios = settings(load_config(exp.ge_config)).scenarios
    return scenarios[0].removesuffix(FAMILY)


def read_history(run: Path) -> list[dict[str, Any]]:
    return [json.loads(line) for line in (run / "generations.jsonl").read_text().splitlines()
            if line.strip()]


def plot_runs(runs: Sequence[Path], path: Path, title: str) -> Path:
    """The runs' per-generation figures overlaid, and their mean (:func:`ge.plot.plot_runs`)."""
    from ge.plot import plot_runs as overlay

    return overlay([read_history(r) for r in runs], path, title)


def tree_picture(text: str, path: Path) -> str:
    """Markdown for a tree: its picture when Graphviz is installed, else the ascii drawing."""
    vocab = recon_env.vocabulary()
    tree = bt.parse(text, vocab)
    try:
        bt.write_picture(bt.to_dot(tree, vocab), path)
        return f"![{path.stem}]({path.name})\n"
    except bt.GraphvizError as error:
        print(f"note: {path.name} drawn as text in the report ({error}); install Graphviz "
              "(e.g. 'apt-get install graphviz') for the committed reports' pictures",
              file=sys.stderr)
        return "```\n" + bt.render_ascii(tree, vocab) + "```\n"


def pick_run(summaries: Sequence[dict[str, Any]]) -> int:
    """Index of the run whose tree the verdict speaks for: best fitness where the run chose its
    tree (validation variants when configured), then fewer nodes."""
    from ge.fitness import Fitness
    from ge.pick_study import best_run

    return best_run([None if s["best_fitness"] is None  # no finite fitness found
                     else Fitness(s["best_fitness"], s.get("best_extra", {})) for s in summaries])


def verdict(rows: Sequence[dict[str, Any]], evolved: str, baselines: Sequence[str]
            ) -> list[str]:
    """Plain sentences: on each scenario label and flight model, the evolved tree against the
    best baseline on that row (success rate, then size), judged by their 95 % intervals."""
    lines = []
    cells = sorted({(r["scenario"], r["flight_model"]) for r in rows})
    for scenario, model in cells:
        here = [r for r in rows if r["scenario"] == scenario and r["flight_model"] == model]
        e = next(r for r in here if r["tree"] == evolved)
        b = max((r for r in here if r["tree"] in baselines),
                key=lambda r: (r["success_rate"], -r["complexity"]))
        if e["success_ci_low"] > b["success_ci_high"]:
            word = "beats"
        elif e["success_ci_high"] < b["success_ci_low"]:
            word = "loses to"
        else:
            side = ("ahead" if e["success_rate"] > b["success_rate"] else "behind"
                    if e["success_rate"] < b["success_rate"] else "equal")
            word = f"is level ({side}, 95 % intervals overlap) with"
        lines.append(
            f"- {scenario}, {model}: the evolved tree ({e['tree']}, {e['complexity']} "
            f"nodes) {word} the best baseline ({b['tree']}, {b['complexity']} nodes): success "
            f"{e['success_rate']:.2f} vs {b['success_rate']:.2f}, score {e['mean_score']:.2f} "
            f"vs {b['mean_score']:.2f}.")
    return lines


def write_report(exp: Experiment, runs: Sequence[Path], rows: Sequence[dict[str, Any]],
                 path: Path, command: str) -> Path:
    """The Markdown report and its pictures (next to it)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    plot = plot_runs(runs, path.with_name(f"{exp.name}_progress.png"), exp.title)
    summaries = [json.loads((r / "summary.json").read_text()) for r in runs]
    best_i = pick_run(summaries)
    best_text = load_entry(str(runs[best_i])).text
    base_text = load_tree(exp.baselines[0])
    steps = ("simplified, pruned and trimmed" if "trimmed" in summaries[best_i].get("tree", {})
             else "simplified and pruned")
    firsts = [s.get("first_success_generation") for s in summaries]
    found = sum(f is not None and f > 0 for f in firsts)
    lines = [
        f"# {exp.title}", "", exp.notes.strip(), "",
        f"Regenerate: `{command}`", "",
        f"GE config `{os.path.relpath(exp.ge_config)}`, seeds {list(exp.ge_seeds)}; evaluation on "
        f"{exp.eval_seeds} seeds of the scenario and {exp.heldout} held-out variants x "
        f"{exp.heldout_seeds or exp.eval_seeds} seeds, flight models "
        f"{', '.join(exp.flight_models)}.", "",
        "## Evolution", "",
        f"![per-generation progress]({plot.name})", "",
        "| run | best fitness | success where picked | picked on | first generation with a "
        "tree succeeding on all its training episodes | gen 0 had one | nodes as evolved "
        "| depth | nodes flown (simplified, pruned, trimmed) |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for run, s in zip(runs, summaries, strict=True):
        extra = s.get("best_extra", {})
        first = s.get("first_success_generation")
        rate = extra.get("success_rate")
        lines.append(f"| {run.name} | {s['best_fitness']:.3f} | "
                     f"{'-' if rate is None else f'{rate:.2f}'} | "
                     f"{s.get('selected_on', 'training')} | {first} | "
                     f"{'yes' if first == 0 else 'no'} | {extra.get('complexity')} | "
                     f"{extra.get('depth')} | "
                     f"{bt.complexity(bt.parse(load_entry(str(run)).text))} |")
    lines += ["", f"{found} of {len(runs)} runs bred a tree that succeeded on every training "
              "episode of a generation after generation 0.", "",
              "## Best evolved tree and the baseline", "",
              f"Best evolved ({runs[best_i].name}, {steps}; picked on "
              f"{summaries[best_i].get('selected_on', 'training')}, fitness "
              f"{summaries[best_i]['best_fitness']:.3f}, before any row below was flown):", "",
              "```", bt.to_pretty(bt.parse(best_text)).rstrip(), "```", "",
              tree_picture(best_text, path.with_name(f"{exp.name}_evolved.png")),
              f"Baseline `{exp.baselines[0]}`:", "",
              tree_picture(base_text, path.with_name(f"{exp.name}_baseline.png")),
              "## Comparison", "", to_markdown(rows), "## Verdict", "",
              *verdict(rows, load_entry(str(runs[best_i])).name,
                       [load_entry(b).name for b in exp.baselines]), ""]
    path.write_text("\n".join(lines), encoding="utf-8")
    return path


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m baselines.report", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--config", required=True, help="experiment name or TOML path")
    ap.add_argument("--reuse", action="store_true", help="reuse finished GE runs")
    ap.add_argument("--overwrite", action="store_true",
                    help="evolve again into run folders that hold runs (replacing them)")
    ap.add_argument("--workers", type=int, default=None)
    args = ap.parse_args(argv)
    try:
        exp = load_experiment(args.config)
        runs = run_dirs(exp, args.reuse, args.workers, args.overwrite)
    except (ExperimentError, GEError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    entries = [load_entry(b) for b in exp.baselines] + [load_entry(str(r)) for r in runs]
    heldout_seeds = list(range(exp.heldout_seeds)) if exp.heldout_seeds else None
    rows = compare(entries, scenario_list([training_scenario(exp)], exp.heldout, heldout_seeds),
                   list(range(exp.eval_seeds)), exp.flight_models, args.workers or 2)
    report = Path(exp.report or Path(exp.out) / exp.name / "report.md")
    command = f"python -m baselines.report --config {args.config}"
    print(f"report: {write_report(exp, runs, rows, report, command)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
