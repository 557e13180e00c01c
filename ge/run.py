"""Running an evolution from a config: fitness, executor, log files, progress, summary, plot.

The output folder (``[run] out`` or ``--out``) receives ``generations.jsonl``,
``generations.csv``, ``summary.json``, ``best.txt``, ``progress.png`` and ``checkpoints/``
(see :mod:`ge.checkpoint`; ``resume=`` continues from one). With ``[evaluation]
validation_episodes`` the result is the best candidate on the validation seeds, and the tree is
pruned and trimmed by its episodes there. :func:`describe_run` does that last step again for a
finished run (e.g. one made before trimming existed).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tqdm import tqdm

from ge import runfolder
from ge.checkpoint import (
    Checkpoint,
    Checkpointer,
    CheckpointError,
    checkpoint_folder,
    encode,
    latest_checkpoint,
    save_checkpoint,
    write_atomically,
)
from ge.config import EvaluationSection, RunConfig, RunSection, load_config
from ge.engine import Evolution, Individual, RunState
from ge.errors import ConfigError
from ge.evaluation import Executor
from ge.executors import build_executor
from ge.fitness import FitnessFunction
from ge.grammar import Grammar, load_grammar
from ge.plot import plot_history
from ge.plugins import build_fitness, pick_keys, pick_settings
from ge.stats import RunLog


@dataclass
class RunResult:
    """What a finished run leaves behind."""

    state: RunState
    best: Individual
    summary: dict[str, Any]
    out: Path
    plot: Path


def build_refine_fitness(cfg: RunConfig, fitness: FitnessFunction) -> FitnessFunction | None:
    """Multi-fidelity: the fitness's refined version for ``refine_top`` (None if not asked)."""
    if cfg.evaluation.refine_top == 0:
        return None
    refined = getattr(fitness, "refined", None)
    if refined is None:
        raise ConfigError(f"{cfg.path}: [evaluation] refine_top must be 0: the "
                          f"{cfg.fitness.kind!r} fitness has no refined version")
    return refined()


def build_validation_fitness(cfg: RunConfig, fitness: FitnessFunction) -> FitnessFunction | None:
    """The version of the fitness the final pick is validated with (None: the fitness
    itself)."""
    validating = getattr(fitness, "validating", None)
    if not cfg.evaluation.validation_episodes or validating is None:
        return None
    return validating()


def run_evolution(
    cfg: RunConfig,
    fitness: FitnessFunction | None = None,
    executor: Executor | None = None,
    progress: bool | None = None,
    resume: Checkpoint | None = None,
    overwrite: bool = False,
) -> RunResult:
    """Run ``cfg`` to the end, writing the log, summary and plot into ``cfg.run.out``.

    The folder is claimed first (:mod:`ge.runfolder`): one that holds another run is refused
    unless ``overwrite`` (which removes that run's files), and it is locked while the run goes.
    With ``resume`` the run goes on from that checkpoint's state (its config should be ``cfg``,
    up to the output folder, executor and generations; a checkpoint of another run or config is
    refused); the log is rewritten to the checkpoint's position. Ctrl-C writes a checkpoint of
    the last complete generation, then raises KeyboardInterrupt.
    """
    grammar = load_grammar(cfg.grammar.file)  # a bad grammar or fitness fails before anything
    fitness = fitness or build_fitness(cfg)   # is written or shown
    out = Path(cfg.run.out)
    digest = config_hash(cfg)
    if resume is None:
        claimed = runfolder.claim(out, digest, overwrite)
    else:
        claimed = runfolder.resume(out, resume.run_id, resume.config_hash or digest, digest,
                                   also=(config_hash(cfg, canonical=False),))
    with claimed:
        return _run(cfg, claimed, grammar, fitness, executor, progress, resume)


def config_hash(cfg: RunConfig, canonical: bool = True) -> str:
    """The hash of the config fields that change a run's course (not where it runs or writes,
    how its final pick is made, or how many generations it goes on for). Fields added since
    runs were first hashed count only away from their defaults (:func:`_canonical`), so a run
    keeps its hash across versions; ``canonical=False`` gives the hash of the versions that
    counted every field."""
    part = _evolution_part(cfg)
    part = dataclasses.replace(part, run=dataclasses.replace(part.run, generations=0))
    text = _canonical(part) if canonical else repr(part)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _canonical(obj: Any) -> str:
    """``repr(obj)`` without the dataclass fields marked :data:`ge.config.ADDED` that hold
    their defaults."""
    if not dataclasses.is_dataclass(obj) or isinstance(obj, type):
        return repr(obj)
    shown = (f"{f.name}={_canonical(getattr(obj, f.name))}" for f in dataclasses.fields(obj)
             if f.repr and not (f.metadata.get("added") and getattr(obj, f.name) == f.default))
    return f"{type(obj).__qualname__}({', '.join(shown)})"


def _run(cfg: RunConfig, claimed: runfolder.Claim, grammar: Grammar, fitness: FitnessFunction,
         executor: Executor | None, progress: bool | None, resume: Checkpoint | None
         ) -> RunResult:
    own_executor = executor is None
    executor = executor or build_executor(cfg, fitness)
    refine_fitness = build_refine_fitness(cfg, fitness)
    refiner = build_executor(cfg, refine_fitness) if refine_fitness is not None else None
    out = Path(cfg.run.out)
    log = RunLog(out)
    log.start()
    checkpoints = Checkpointer(out, cfg.run.checkpoint_every, run_id=claimed.run_id,
                               config_hash=claimed.config_hash)
    show = cfg.run.progress if progress is None else progress
    bar = tqdm(total=cfg.run.generations + 1, desc="generations", unit="gen", disable=not show)
    try:
        evolution = Evolution(cfg, fitness, executor, measure=getattr(fitness, "measure", None),
                              grammar=grammar, refiner=refiner,
                              fidelities=getattr(fitness, "fidelities", ("screen", "refine")))
        if resume is not None:
            evolution.state = resume.state
            log.append(resume.state.history[:resume.state.logged])
            bar.update(resume.state.generation + 1)

        def on_generation(record: dict[str, Any]) -> None:
            state = evolution.state
            log.append(state.history[state.logged:])
            state.logged = len(state.history)
            checkpoints.after_generation(cfg, state)
            bar.update(1)
            bar.set_postfix(best=record["best"], mean=_short(record["mean"]),
                            unique=record["unique"], hits=f"{record['hit_rate']:.0%}")

        state = evolution.run(on_generation)
        checkpoints.flush()
        validation_fitness = build_validation_fitness(cfg, fitness)
        validator = executor if validation_fitness is None else \
            build_executor(cfg, validation_fitness)
        try:
            validated = evolution.validate(validator)
            summary = _summary(cfg, state, validation_fitness or fitness, validated, validator)
        finally:
            if validator is not executor:
                validator.close()
    except KeyboardInterrupt:
        checkpoints.flush()
        raise
    finally:
        bar.close()
        if own_executor:
            executor.close()
        if refiner is not None:
            refiner.close()
    best = state.best
    _write_summary(out, summary)
    plot = plot_history(state.history, out / "progress.png",
                        title=f"{Path(cfg.path).stem}, seed {cfg.run.seed}")
    return RunResult(state, best, summary, out, plot)


def _short(x: float | None) -> str:
    return "-" if x is None else f"{x:.4g}"


def _summary(cfg: RunConfig, state: RunState, fitness: FitnessFunction,
             validated: list[Individual], executor: Executor) -> dict[str, Any]:
    """The run's summary; ``fitness`` (with ``executor``, holding it) is the one the pick was
    validated with, which describes and trims the tree on the pick's episodes."""
    best = state.best
    seeds = cfg.evaluation.validation_seeds() or cfg.evaluation.seeds(state.generation)
    history = state.history
    first_success = next((h["generation"] for h in history if h["successful"] > 0), None)
    summary: dict[str, Any] = {
        "config": cfg.path,
        "seed": cfg.run.seed,
        "generations": state.generation,
        "best_phenotype": best.phenotype,
        "best_fitness": best.fitness.value if math.isfinite(best.fitness.value) else None,
        "best_extra": {k: v for k, v in best.fitness.extra.items() if k != "episodes"},
        "first_success_generation": first_success,
        "evaluations": sum(h["evaluations"] for h in history),
        "cache_hits": sum(h["cache_hits"] + h["duplicates"] for h in history),
        "requests": sum(h["requests"] for h in history),
        "wall_time": sum(h["wall_time"] for h in history),
        "selected_on": (f"validation seeds {seeds[0]}-{seeds[-1]}"
                        f"{getattr(fitness, 'validation_note', '')}"
                        if validated else "training"),
    }
    if validated:
        summary["validation"] = [
            {"phenotype": i.phenotype, "fitness": i.fitness.value,
             "success_rate": i.fitness.extra.get("success_rate"),
             "complexity": i.fitness.extra.get("complexity")} for i in validated]
    describe = getattr(fitness, "describe", None)
    if describe is not None and best.phenotype is not None:
        summary["tree"] = describe(best.phenotype, seeds, executor)
    return summary


def _write_summary(out: Path, summary: dict[str, Any]) -> None:
    write_atomically(out / "summary.json", (json.dumps(summary, indent=2) + "\n").encode())
    write_atomically(out / "best.txt", _best_text(summary).encode())


def describe_run(out: str | Path, trim: bool = True) -> dict[str, Any]:
    """Describe a finished run's pick again (simplify, prune and, with ``trim``, trim on the
    seeds it was picked on) with the config of its newest checkpoint (else the config file its
    summary names); rewrites ``summary.json`` and ``best.txt`` and returns the summary."""
    out = Path(out)
    summary_file = out / "summary.json"
    if not summary_file.is_file():
        raise FileNotFoundError(f"{out}: a finished run folder needs summary.json")
    summary = json.loads(summary_file.read_text())
    try:
        cfg = latest_checkpoint(out).config
    except CheckpointError:
        cfg = load_config(summary["config"])
    fitness = build_fitness(cfg)
    if not hasattr(fitness, "with_trim") or summary["best_phenotype"] is None:
        raise ValueError(f"{summary_file}: only a run with a best tree whose fitness describes "
                         "trees (the recon rollout fitness) can be described")
    fitness = (build_validation_fitness(cfg, fitness) or fitness).with_trim(trim)
    seeds = cfg.evaluation.validation_seeds() or cfg.evaluation.seeds(summary["generations"])
    executor = build_executor(cfg, fitness)
    try:
        summary["tree"] = fitness.describe(summary["best_phenotype"], seeds, executor)
    finally:
        executor.close()
        fitness.close()
    _write_summary(out, summary)
    return summary


_PICK_KEYS = ("validation_episodes", "validation_seed", "validation_top",
              "validation_rule")  # [evaluation] keys that only change the final pick
_PLUMBING = ("out", "workers", "progress", "executor", "ray_address", "checkpoint_every")


def _evolution_part(cfg: RunConfig) -> RunConfig:
    """``cfg`` without what leaves the evolution unchanged: where it runs and writes, how its
    final pick is made, and where its grammar file lies (its text counts)."""
    grammar = Path(cfg.grammar.file)
    text = grammar.read_text() if grammar.is_file() else cfg.grammar.file
    run = dataclasses.replace(cfg.run, **{k: getattr(RunSection, k) for k in _PLUMBING})
    evaluation = dataclasses.replace(
        cfg.evaluation, **{k: getattr(EvaluationSection, k) for k in _PICK_KEYS})
    picking = pick_keys(cfg)
    fitness = dataclasses.replace(cfg.fitness, settings={
        k: v for k, v in cfg.fitness.settings.items() if k not in picking})
    return dataclasses.replace(cfg, path="", run=run, evaluation=evaluation, fitness=fitness,
                               grammar=dataclasses.replace(cfg.grammar, file=text))


def _pick_part(cfg: RunConfig) -> tuple[Any, ...]:
    return tuple(getattr(cfg.evaluation, k) for k in _PICK_KEYS), pick_settings(cfg)


def first_difference(run: Any, here: Any, where: str = "") -> str:
    """The first field in which two configs (dataclasses, dicts, values) differ, as
    ``"section.key: X in the run, Y here"``; empty when they are equal."""
    if dataclasses.is_dataclass(run) and type(run) is type(here):
        pairs = [(f.name, getattr(run, f.name), getattr(here, f.name))
                 for f in dataclasses.fields(run)]
    elif isinstance(run, dict) and isinstance(here, dict):
        pairs = [(k, run.get(k), here.get(k)) for k in sorted({*run, *here}, key=str)]
    else:
        return "" if run == here else (f"{where or 'config'}: {_shown(run)} in the run, "
                                       f"{_shown(here)} here")
    for name, a, b in pairs:
        found = first_difference(a, b, f"{where}.{name}" if where else str(name))
        if found:
            return found
    return ""


def _shown(value: Any, width: int = 60) -> str:
    """``repr(value)``, cut to ``width`` characters (a grammar's whole text is a value)."""
    text = repr(value)
    return text if len(text) <= width else text[:width - 3] + "..."


def reusable_checkpoint(cfg: RunConfig) -> Checkpoint:
    """The newest checkpoint of the finished run in ``cfg.run.out``. Raises RunFolderError
    when ``cfg`` would evolve a different run (naming the first field that differs), or the run
    is unfinished."""
    out = Path(cfg.run.out)
    checkpoint = latest_checkpoint(out)
    own = checkpoint.config
    differs = first_difference(_evolution_part(own), _evolution_part(cfg))
    if differs:
        raise runfolder.RunFolderError(
            f"{out}: the run was evolved from another config ({own.path}; {differs}); evolve "
            "it again instead of reusing it")
    if checkpoint.state.generation < own.run.generations:
        raise runfolder.RunFolderError(
            f"{out}: the run stopped at generation {checkpoint.state.generation} of "
            f"{own.run.generations}; resume it first")
    return checkpoint


def check_folder(cfg: RunConfig, reuse: bool, overwrite: bool) -> None:
    """Raise RunFolderError when the run folder ``cfg.run.out`` cannot be used as asked: it
    holds a run (or, with ``reuse``, an unfinished one) and ``overwrite`` is not given, or
    ``reuse`` would read a run of another config."""
    folder = Path(cfg.run.out)
    if reuse and (folder / "summary.json").is_file():
        reusable_checkpoint(cfg)
    elif not overwrite and runfolder.held_files(folder):
        what = (f"holds an unfinished run; resume it with python -m ge evolve --resume {folder},"
                " or pass --overwrite to evolve it again" if reuse else
                "holds a run already; pass --reuse to read it or --overwrite to evolve it again")
        raise runfolder.RunFolderError(f"{folder}: {what}")


def reuse_run(cfg: RunConfig, progress: bool = False) -> dict[str, Any]:
    """The summary of the finished run in ``cfg.run.out`` (:func:`reusable_checkpoint`). When
    ``cfg`` picks differently (its ``[evaluation]`` validation keys differ from the run's newest
    checkpoint's), the pick, trim and summary are made again from that checkpoint (rewritten
    with ``cfg``); the evolution is reused."""
    out = Path(cfg.run.out)
    checkpoint = reusable_checkpoint(cfg)
    own = checkpoint.config
    if _pick_part(own) == _pick_part(cfg):
        return json.loads((out / "summary.json").read_text())
    result = run_evolution(cfg, progress=progress, resume=checkpoint)
    # the newest checkpoint now carries the new pick, so reusing again reads the summary
    save_checkpoint(checkpoint_folder(out), encode(cfg, result.state, checkpoint.run_id or "",
                                                   config_hash(cfg)),
                    result.state.generation)
    return result.summary


def _best_text(summary: dict[str, Any]) -> str:
    lines = [f"fitness: {summary['best_fitness']}", f"phenotype: {summary['best_phenotype']}"]
    for key, value in summary.get("tree", {}).items():
        lines.append(f"{key}: {value}")
    return "\n".join(lines) + "\n"
