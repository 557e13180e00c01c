"""Command line: ``python -m ge evolve --config F [--seed N] [--out DIR] [--workers N]``.

``python -m ge plot RUN [--out PNG]`` redraws the per-generation plot of a run (its folder or
its ``generations.jsonl``), so plots of old runs can be made again. ``python -m ge describe RUN
[--no-trim]`` simplifies, prunes and trims a finished run's tree again (``ge.run.describe_run``).

``--executor serial|process|ray`` and ``--ray-address auto`` choose where evaluations run;
``python -m ge evolve --resume DIR`` continues the run whose output folder is DIR from its
newest intact checkpoint (with the checkpoint's config; only the executor may be changed, and
``--generations N`` goes on to N generations, past the run's planned end).
Ctrl-C writes a checkpoint (when a generation has finished) and exits with code 130. An output
folder that holds a run is refused unless ``--overwrite``; a folder another run is using is
refused while its lock is live (``ge.runfolder``).

Also installed as the console script ``recon-evolve`` (same arguments).
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from collections.abc import Sequence
from pathlib import Path

from ge.checkpoint import latest_checkpoint
from ge.config import load_config
from ge.errors import GEError
from ge.plot import plot_history, plot_runs
from ge.run import describe_run, run_evolution


def _parser() -> argparse.ArgumentParser:
    name = Path(sys.argv[0]).name
    parser = argparse.ArgumentParser(
        prog=name if name == "recon-evolve" else "python -m ge",
        description=__doc__.replace("``", ""),  # plain text, not reStructuredText
        formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True)
    evolve = sub.add_parser("evolve", help="run an evolution from a TOML config")
    source = evolve.add_mutually_exclusive_group(required=True)
    source.add_argument("--config", help="TOML file (or name in ge/configs/)")
    source.add_argument("--resume", metavar="DIR", help="continue the run in output folder DIR")
    evolve.add_argument("--seed", type=int, help="override [run] seed")
    evolve.add_argument("--out", help="override [run] out (output folder)")
    evolve.add_argument("--workers", type=int, help="override [run] workers (0: one per CPU)")
    evolve.add_argument("--generations", type=int, help="override [run] generations")
    evolve.add_argument("--executor", choices=("process", "serial", "ray"),
                        help="override [run] executor")
    evolve.add_argument("--ray-address", help="override [run] ray_address (e.g. auto)")
    evolve.add_argument("--checkpoint-every", type=int,
                        help="override [run] checkpoint_every (0: no checkpoints)")
    evolve.add_argument("--quiet", action="store_true", help="no progress bar")
    evolve.add_argument("--overwrite", action="store_true",
                        help="replace the run already in the output folder (its files are "
                             "removed first); without it such a folder is refused")
    plot = sub.add_parser("plot", help="redraw a run's per-generation plot from its JSONL log, "
                          "or overlay several runs")
    plot.add_argument("runs", nargs="+", help="run output folders or their generations.jsonl")
    plot.add_argument("--out", help="PNG to write (default for one run: progress.png beside its "
                      "log; required for several)")
    describe = sub.add_parser("describe", help="simplify, prune and trim a finished run's tree "
                              "again, rewriting its summary.json and best.txt")
    describe.add_argument("run", help="run output folder")
    describe.add_argument("--no-trim", action="store_true", help="simplify and prune only")
    return parser


def _describe(run: str, trim: bool) -> int:
    try:
        summary = describe_run(run, trim)
    except (GEError, FileNotFoundError, ValueError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    _print_tree(summary)
    return 0


def _print_tree(summary: dict) -> None:
    for key, value in summary.get("tree", {}).items():
        print(f"{key + ':':17} {value}")


def _history(run: str) -> tuple[Path, list[dict]]:
    log = Path(run) / "generations.jsonl" if Path(run).is_dir() else Path(run)
    if not log.is_file():
        raise GEError(f"{log}: no such run log")
    history = []
    for number, line in enumerate(log.read_text().splitlines(), start=1):
        if not line.strip():
            continue
        try:
            history.append(json.loads(line))
        except json.JSONDecodeError as exc:
            raise GEError(f"{log}: line {number}: not JSON ({exc.msg})") from None
    if not history:
        raise GEError(f"{log}: no generations logged")
    return log, history


def _plot(runs: Sequence[str], out: str | None) -> int:
    try:
        if len(runs) > 1 and out is None:
            raise GEError("plotting several runs needs --out FILE.png")
        logs = [_history(run) for run in runs]
    except GEError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    if len(logs) == 1:
        log, history = logs[0]
        path = plot_history(history, out or log.with_name("progress.png"), title=log.parent.name)
    else:
        path = plot_runs([h for _, h in logs], out, labels=[log.parent.name for log, _ in logs])
    print(f"plot: {path}")
    return 0


def _resumable(out: str) -> str:
    """What a Ctrl-C leaves: a checkpoint to resume from, or nothing yet."""
    try:
        found = latest_checkpoint(out)
    except GEError:
        return (f"no checkpoint was written yet (it is written after each generation); "
                f"start again with --overwrite --out {out}")
    return (f"checkpoint of generation {found.state.generation} in {found.path.parent}; "
            f"continue with python -m ge evolve --resume {out}")


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point; returns the process exit code."""
    parser = _parser()
    args = parser.parse_args(argv)
    if args.command == "plot":
        return _plot(args.runs, args.out)
    if args.command == "describe":
        return _describe(args.run, not args.no_trim)
    fixed = [f"--{k}" for k in ("seed", "out") if getattr(args, k) is not None]
    if args.resume and fixed:
        parser.error(f"--resume continues with the checkpoint's config; drop {', '.join(fixed)}")
    logging.basicConfig(level=logging.WARNING, format="%(levelname)s %(name)s: %(message)s")
    where = {"workers": args.workers, "executor": args.executor, "ray_address": args.ray_address}
    resume = None
    try:
        if args.resume:
            resume = latest_checkpoint(args.resume)
            done = resume.state.generation
            if args.generations is not None and args.generations < done:
                raise GEError(f"{args.resume}: --generations {args.generations} is below the "
                              f"{done} generations the checkpoint has run")
            cfg = resume.config.with_overrides(out=args.resume, generations=args.generations,
                                               **where)
        else:
            cfg = load_config(args.config).with_overrides(
                seed=args.seed, out=args.out, generations=args.generations,
                checkpoint_every=args.checkpoint_every, **where,
            )
        result = run_evolution(cfg, progress=not args.quiet, resume=resume,
                               overwrite=args.overwrite)
    except GEError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # a full or read-only disk under the output folder
        print(f"error: {exc.filename or cfg.run.out}: {exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"\ninterrupted: {_resumable(cfg.run.out)}", file=sys.stderr)
        return 130
    s = result.summary
    value = "none valid" if s["best_fitness"] is None else f"{s['best_fitness']:.4g}"
    print(f"{'best fitness:':17} {value}  (seed {s['seed']}, "
          f"{s['evaluations']} evaluations, {s['wall_time']:.1f} s)")
    print(f"{'best tree:':17} {s['best_phenotype']}")
    print(f"{'log:':17} {result.out / 'generations.jsonl'} (and .csv)")
    print(f"{'plot:':17} {result.plot}")
    print(f"{'summary:':17} {result.out / 'summary.json'}")
    _print_tree(s)  # last: a fitness may end its description with its verdict (gym: unseen)
    return 0
