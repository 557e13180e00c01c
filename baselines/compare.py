"""Compare behaviour trees on scenarios x seeds x flight models, with confidence intervals.

    python -m baselines.compare --trees baseline variant_a_no_reset runs/s1/ \\
        --scenarios scenario1 scenario3 --seeds 30 --flight-models kinematic --out results/cmp

Trees are shipped baseline names, tree files (bt text form) or ge run folders (their
``summary.json``: the trimmed, else pruned, best tree; ``FOLDER@evolved``: that tree as evolved,
so the two fly side by side); ``ppo:FOLDER`` (or a path to its
``model.zip``) is a policy trained by :mod:`baselines.ppo` (needs stable-baselines3), flown on the
same episodes, with "-" for nodes and depth. Scenarios are built-in names, TOML
paths, ``NAME~K`` variants or ``gen:PRESET~K`` generator draws; ``--generated PRESET:FIRST:COUNT``
adds COUNT generator draws from FIRST, draw k flown on episode seed k (as GE's generator
families pair them), in one pooled row, and several of them a further row pooling them all
(``gen: all N sets``); ``--suite [VERSION]`` adds the
out-of-family suite (:mod:`recon_env.handwritten`: a row per file and one pooling them; for
reports only, never for choosing a tree or a setting), ``--validation-set [VERSION]`` the
validation set alike (for picking and designating, on its own seeds, 1,000,000 up: set
``--first-seed``; other seeds are refused);
``--heldout N`` adds N held-out variants of each
(:mod:`recon_env.variants`), each played on ``--heldout-seeds M`` seeds (default: ``--seeds``).
Every tree plays the same seeds. Episodes run in a process pool with one warm env per worker
and (scenario, flight model). On the kinematic model a tree flies by the compiled episode
runner (:mod:`ge.fitnesses.runner`: the same records some ten times faster); ``--gym-loop``
flies everything by ``bt.play``, the reference path (JSBSim and PPO entries always do).
Writes ``compare.md`` and ``compare.csv`` (one row per tree, scenario label and flight model),
``pivot.md`` (success with its interval, a column per tree) and ``episodes.csv`` beside them,
with ``--generated`` also ``by_template.md`` (success by ground and air template over every
generated draw, :mod:`baselines.breakdown`), and prints the Markdown.

``episodes.csv`` has one row per episode (:class:`Episode`), so that paired statistics are
possible (every tree flies the same scenarios and seeds): ``tree``, ``scenario`` (the scenario's
own name, e.g. ``scenario3~1000`` for a held-out variant), ``pooled_as`` (the scenario label of
its ``compare.csv`` row), ``kind`` (the scenario's kind tag, "" when it has none),
``flight_model``, ``seed``, ``outcome``, ``score``, the tiers ``detected``, ``classified``,
``reported`` and ``returned`` (0/1), ``fuel_used_kg``, ``sim_time`` (s) and
``target_guarded_by`` ("" when the target lies in no ground site's engagement ring).

Statistics: success rate with a 95 % Wilson interval; mean mission score +/- the half-width of
a normal-approximation 95 % interval (1.96 s / sqrt(n)). The CSV also counts the episodes whose
target lay inside a ground site's engagement ring (``n_guarded``, the mission record's
``target_guarded_by``) and the successes among them (``n_guarded_success``).
"""

from __future__ import annotations

import argparse
import csv
import importlib.util
import json
import math
import os
import statistics
import sys
from collections import Counter, OrderedDict
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from contextlib import nullcontext
from dataclasses import asdict, dataclass, fields, replace
from pathlib import Path
from typing import Any

import gymnasium
from tqdm import tqdm

import bt
import recon_env
from baselines import breakdown, load_tree, tree_path
from ge.fitnesses.runner import EpisodeRunner, unavailable
from recon_env.handwritten import SUITE, VALIDATION, HandWrittenSet
from recon_env.mission import MissionRecord
from recon_env.scenario import Scenario, ScenarioError
from recon_env.seeds import VALIDATION_SET, VALIDATION_SET_DESIGNATION_FIRST
from recon_env.variants import heldout_variants

OUTCOME_COLUMNS = ("success", "shot_down", "crashed", "fuel_out", "timeout", "aborted")
Z95 = 1.959963984540054


PPO_PREFIX = "ppo:"


@dataclass(frozen=True)
class Entry:
    """What to compare, with its display name: a tree (its text) or a PPO run folder."""

    name: str
    text: str = ""
    ppo: str = ""  # a baselines.ppo run folder (then text is empty)


def ppo_entry(spec: str) -> Entry:
    """``ppo:FOLDER``, ``ppo:FOLDER/model.zip`` or ``FOLDER/model.zip``: a baselines.ppo run."""
    path = Path(spec.removeprefix(PPO_PREFIX))
    folder = path.parent if path.suffix == ".zip" else path
    if not (folder / "model.zip").is_file() or not (folder / "ppo.json").is_file():
        raise FileNotFoundError(f"{spec}: expected a baselines.ppo run folder (model.zip, "
                                f"ppo.json) or its model.zip")
    if importlib.util.find_spec("stable_baselines3") is None:
        raise ModuleNotFoundError(f"{spec}: PPO entries need stable-baselines3 (pip install "
                                  f"torch==2.13.0, then stable-baselines3)")
    return Entry(f"{folder.name} (PPO)", ppo=str(folder))


AS_EVOLVED = "@evolved"  # after a run folder: its best tree as evolved, neither pruned nor trimmed


def load_entry(spec: str) -> Entry:
    """A shipped tree name, a tree file, a ge run folder (its best tree, trimmed, else pruned;
    ``FOLDER@evolved``: as evolved) or a PPO run (:func:`ppo_entry`)."""
    if spec.startswith(PPO_PREFIX) or spec.endswith(".zip"):
        return ppo_entry(spec)
    as_evolved = spec.endswith(AS_EVOLVED)
    path = Path(spec.removesuffix(AS_EVOLVED))
    if path.is_dir():
        summary_file = path / "summary.json"
        if not summary_file.is_file():
            raise FileNotFoundError(f"{path}: a run folder needs summary.json")
        summary = json.loads(summary_file.read_text())
        if as_evolved:
            return Entry(f"{path.name} (as evolved)", summary["best_phenotype"])
        tree = summary.get("tree", {})
        text = tree.get("trimmed") or tree.get("pruned") or summary["best_phenotype"]
        return Entry(f"{path.name} (evolved)", text)
    if as_evolved:
        raise FileNotFoundError(f"{spec}: {AS_EVOLVED} follows a ge run folder, and {path} is "
                                f"not one")
    return Entry(tree_path(spec).stem, load_tree(spec))


class TreeListError(ValueError):
    """A list of trees to compare that cannot be told apart."""


def load_entries(specs: Sequence[str]) -> list[Entry]:
    """:func:`load_entry` for each spec, named apart: entries that would share a name (run
    folders ``a/seed1`` and ``b/seed1``, tree files ``a/pick.bt`` and ``b/pick.bt``) are named
    by as much of their path as tells them apart. One tree given twice (the same name or path)
    is a :class:`TreeListError`."""
    where = [Path(s).resolve() if Path(s).exists() else Path(s) for s in specs]
    twice = [specs[i] for i, w in enumerate(where) if w in where[:i]]
    if twice:
        raise TreeListError(f"{twice[0]}: given twice in --trees")
    entries = [load_entry(spec) for spec in specs]
    counts = Counter(e.name for e in entries)
    named = []
    for entry, path in zip(entries, where, strict=True):
        if counts[entry.name] > 1:
            rivals = [w.parts for w, e in zip(where, entries, strict=True)
                      if e.name == entry.name and w != path]
            k = next((k for k in range(1, len(path.parts) + 1)
                      if all(r[-k:] != path.parts[-k:] for r in rivals)), len(path.parts))
            kind = entry.name.partition(" (")[2]  # "evolved)", "PPO)" or empty for a tree file
            label = "/".join(path.parts[-k:]).removesuffix(AS_EVOLVED)
            entry = replace(entry, name=f"{label} ({kind}" if kind else label)
        named.append(entry)
    return named


def wilson(successes: int, n: int) -> tuple[float, float]:
    """95 % Wilson score interval of a success proportion."""
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    denom = 1 + Z95 ** 2 / n
    centre = (p + Z95 ** 2 / (2 * n)) / denom
    half = Z95 * math.sqrt(p * (1 - p) / n + Z95 ** 2 / (4 * n * n)) / denom
    return max(0.0, centre - half), min(1.0, centre + half)


ENV_POOL = 24  # warm envs kept per process, most recently used
_ENVS: OrderedDict[tuple[Scenario, str], gymnasium.Env] = OrderedDict()
_RUNNERS: dict[tuple[Scenario, str], tuple[gymnasium.Env, EpisodeRunner | None]] = {}
_DECIDERS: dict[str, bt.Tree | bt.Policy] = {}  # parsed trees and loaded PPO policies


def _decider(entry: Entry) -> bt.Tree | bt.Policy:
    key = entry.ppo or entry.text
    if key not in _DECIDERS:
        if entry.ppo:
            from baselines.ppo import PPOPolicy  # torch only where a PPO entry flies

            _DECIDERS[key] = PPOPolicy(entry.ppo)
        else:
            _DECIDERS[key] = bt.parse(entry.text, recon_env.vocabulary())
    return _DECIDERS[key]


def warm_env(scenario: Scenario, flight_model: str) -> gymnasium.Env:
    """The process's warm ``Recon-v0`` on ``scenario`` and ``flight_model`` (built on first
    use; the least recently used beyond :data:`ENV_POOL` are closed)."""
    key = (scenario, flight_model)
    if key in _ENVS:
        _ENVS.move_to_end(key)
    else:
        _ENVS[key] = gymnasium.make("Recon-v0", scenario=scenario, flight_model=flight_model)
        while len(_ENVS) > ENV_POOL:
            oldest, env = _ENVS.popitem(last=False)
            _RUNNERS.pop(oldest, None)
            env.close()
    return _ENVS[key]


def warm_runner(scenario: Scenario, flight_model: str) -> EpisodeRunner | None:
    """The compiled runner of the warm env, or None where it cannot fly it (JSBSim)."""
    env = warm_env(scenario, flight_model)
    kept = _RUNNERS.get((scenario, flight_model))
    if kept is None or kept[0] is not env:
        kept = _RUNNERS[scenario, flight_model] = (
            env, EpisodeRunner(env) if unavailable(env) is None else None)
    return kept[1]


def play(subject: str | Entry, scenario: Scenario, flight_model: str, seed: int,
         gym_loop: bool = False) -> MissionRecord:
    """One episode of a tree (its text) or entry: its mission record, by the compiled runner
    where it can fly (unless ``gym_loop``), else by ``bt.play``. Envs, trees and policies stay
    warm per process."""
    entry = subject if isinstance(subject, Entry) else Entry("", subject)
    decider = _decider(entry)
    fast = None if gym_loop or not isinstance(decider, bt.Node) else \
        warm_runner(scenario, flight_model)
    episode = (fast.play(decider, seed) if fast is not None
               else bt.play(warm_env(scenario, flight_model), decider, seed))
    return MissionRecord.from_info(episode.info, scenario_kind(scenario))


def _task(args: tuple[Entry, Scenario, str, int, bool]) -> MissionRecord:
    return play(*args)


def scenario_kind(scenario: Scenario) -> str:
    """The scenario's kind tag (what made it: a generator's template and difficulty), "" for a
    scenario that carries none."""
    return getattr(scenario, "kind", "") or ""


@dataclass(frozen=True)
class Episode:
    """One episode of a comparison: a row of ``episodes.csv``."""

    tree: str
    scenario: str  # the scenario's own name (a held-out variant's: NAME~K)
    pooled_as: str  # the scenario label of its compare.csv row
    kind: str
    flight_model: str
    seed: int
    outcome: str
    score: float
    detected: int
    classified: int
    reported: int
    returned: int
    fuel_used_kg: float
    sim_time: float
    target_guarded_by: str  # "" for none

    @classmethod
    def of(cls, entry: Entry, label: str, scenario: Scenario, flight_model: str, seed: int,
           mission: MissionRecord) -> Episode:
        """The row of one episode from its mission record."""
        return cls(
            tree=entry.name, scenario=scenario.name, pooled_as=label,
            kind=scenario_kind(scenario), flight_model=flight_model, seed=seed,
            outcome=mission.outcome, score=mission.score,
            detected=int(mission.detected), classified=int(mission.classified),
            reported=int(mission.reported), returned=int(mission.returned),
            fuel_used_kg=mission.fuel_used_kg, sim_time=mission.sim_time,
            target_guarded_by=mission.target_guarded_by or "")


EPISODE_COLUMNS = tuple(f.name for f in fields(Episode))


def summarise(entry: Entry, scenario: str, flight_model: str,
              missions: Sequence[MissionRecord]) -> dict[str, Any]:
    """One table row from the episodes of one entry on one scenario and flight model
    (complexity and depth None for a PPO policy)."""
    n = len(missions)
    outcomes = Counter(m.outcome for m in missions)
    scores = [m.score for m in missions]
    guarded = [m for m in missions if m.target_guarded_by]
    lo, hi = wilson(outcomes["success"], n)
    sd = statistics.stdev(scores) if n > 1 else 0.0
    row = {
        "tree": entry.name, "scenario": scenario, "flight_model": flight_model, "episodes": n,
        "success_rate": outcomes["success"] / n, "success_ci_low": lo, "success_ci_high": hi,
        "mean_score": statistics.fmean(scores), "score_ci": Z95 * sd / math.sqrt(n),
        **{f"n_{k}": outcomes[k] for k in OUTCOME_COLUMNS},
        "n_other": n - sum(outcomes[k] for k in OUTCOME_COLUMNS),
        "n_guarded": len(guarded),
        "n_guarded_success": sum(m.success for m in guarded),
    }
    for level in ("detected", "tracked", "engaged"):
        row[f"exposure_{level}_s"] = statistics.fmean(getattr(m, f"exposure_{level}_s")
                                                      for m in missions)
    row["complexity"] = row["depth"] = None
    if not entry.ppo:
        tree = bt.parse(entry.text, recon_env.vocabulary(), source=entry.name)
        row["complexity"], row["depth"] = bt.complexity(tree), bt.depth(tree)
    return row


Case = tuple[str, Scenario, Sequence[int] | None]  # label, scenario, own seeds (None: shared)


@dataclass(frozen=True)
class Comparison:
    """What a comparison gives: the table's rows (``compare.csv``) and its episodes
    (``episodes.csv``, in the order they were listed: entry, flight model, scenario, seed)."""

    rows: list[dict[str, Any]]
    episodes: list[Episode]


def run_comparison(entries: Sequence[Entry], scenarios: Sequence[Case], seeds: Sequence[int],
                   flight_models: Sequence[str], workers: int = 1,
                   pools: Mapping[str, str] | None = None, progress: bool = False,
                   gym_loop: bool = False) -> Comparison:
    """Play every entry on every (scenario, flight model, seed); one row per entry, scenario
    label and flight model (scenarios sharing a label, such as held-out variants, are pooled),
    and every episode. ``scenarios`` are (label, scenario, its own seeds or None for
    ``seeds``); ``pools`` maps labels to a further label whose row pools them all (the suite's
    files into one "all" row), after the rows of its labels."""
    pools = pools or {}
    cells = [(label, sc, seeds if own is None else own) for label, sc, own in scenarios]
    plan = [(i, fm, label, sc, seed) for i in range(len(entries)) for fm in flight_models
            for label, sc, cell_seeds in cells for seed in cell_seeds]
    tasks = [(entries[i], sc, fm, seed, gym_loop) for i, fm, _, sc, seed in plan]
    missions: list[MissionRecord] = []
    with tqdm(total=len(tasks), desc="episodes", unit="ep", disable=not progress) as bar, \
            ProcessPoolExecutor(workers) if workers > 1 else nullcontext() as pool:
        flown = (pool.map(_task, tasks, chunksize=max(1, len(tasks) // (8 * workers)))
                 if pool is not None else map(_task, tasks))
        for mission in flown:
            missions.append(mission)
            bar.update(1)
    # one row per entry (by position: an entry listed twice gets two rows), model and label
    labels = list(dict.fromkeys([label for label, _, _ in cells] + list(pools.values())))
    pooled: dict[tuple[int, str, str], list[MissionRecord]] = {
        (i, fm, label): [] for i in range(len(entries)) for fm in flight_models
        for label in labels}
    for (i, fm, label, _, _), mission in zip(plan, missions, strict=True):
        pooled[i, fm, label].append(mission)
        if label in pools:
            pooled[i, fm, pools[label]].append(mission)
    rows = [summarise(entries[i], label, fm, ms) for (i, fm, label), ms in pooled.items()]
    episodes = [Episode.of(entries[i], label, sc, fm, seed, mission)
                for (i, fm, label, sc, seed), mission in zip(plan, missions, strict=True)]
    return Comparison(rows, episodes)


def compare(entries: Sequence[Entry], scenarios: Sequence[Case], seeds: Sequence[int],
            flight_models: Sequence[str], workers: int = 1) -> list[dict[str, Any]]:
    """The table's rows of :func:`run_comparison`."""
    return run_comparison(entries, scenarios, seeds, flight_models, workers).rows


def _cell(value: Any) -> str:
    return "-" if value is None else str(value)


def to_markdown(rows: Sequence[dict[str, Any]]) -> str:
    """The comparison table in Markdown."""
    outcomes = " / ".join(k.replace("_", " ") for k in OUTCOME_COLUMNS)
    head = (f"| tree | scenario | model | n | success (95 % CI) | score +/- CI | {outcomes} "
            "| exposure s (det / trk / eng) | nodes | depth |")
    lines = [head, "|" + "---|" * 10]
    for r in rows:
        lines.append(
            f"| {r['tree']} | {r['scenario']} | {r['flight_model']} | {r['episodes']} "
            f"| {r['success_rate']:.2f} ({r['success_ci_low']:.2f}-{r['success_ci_high']:.2f}) "
            f"| {r['mean_score']:.2f} +/- {r['score_ci']:.2f} "
            f"| {' / '.join(str(r['n_' + k]) for k in OUTCOME_COLUMNS)} "
            f"| {r['exposure_detected_s']:.0f} / {r['exposure_tracked_s']:.0f} / "
            f"{r['exposure_engaged_s']:.0f} | {_cell(r['complexity'])} | {_cell(r['depth'])} |")
    return "\n".join(lines) + "\n"


def to_pivot(rows: Sequence[dict[str, Any]]) -> str:
    """Success rates with Wilson intervals, a row per scenario label and flight model and a
    column per tree: the form the README and docs quote."""
    trees = list(dict.fromkeys(r["tree"] for r in rows))
    cells = {(r["scenario"], r["flight_model"], r["tree"]): r for r in rows}
    keys = list(dict.fromkeys((r["scenario"], r["flight_model"]) for r in rows))
    lines = [f"| scenario | model | n | {' | '.join(trees)} |", "|" + "---|" * (3 + len(trees))]
    for scenario, model in keys:
        row = [cells.get((scenario, model, t)) for t in trees]
        n = next(r["episodes"] for r in row if r is not None)
        text = [f"{r['success_rate']:.2f} ({r['success_ci_low']:.2f}-{r['success_ci_high']:.2f})"
                if r else "" for r in row]
        lines.append(f"| {scenario} | {model} | {n} | {' | '.join(text)} |")
    return "\n".join(lines) + "\n"


def _write_csv(path: Path, columns: Sequence[str], rows: Sequence[dict[str, Any]]) -> Path:
    with path.open("w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(columns))
        writer.writeheader()
        writer.writerows(rows)
    return path


def write_tables(rows: Sequence[dict[str, Any]], out: Path) -> tuple[Path, Path]:
    """Write ``compare.md``, ``pivot.md`` (:func:`to_pivot`) and ``compare.csv`` into ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    md = out / "compare.md"
    md.write_text(to_markdown(rows))
    (out / "pivot.md").write_text(to_pivot(rows))
    return md, _write_csv(out / "compare.csv", list(rows[0]), rows)


def write_episodes(episodes: Sequence[Episode], out: Path) -> Path:
    """Write ``episodes.csv`` (one row per episode, :data:`EPISODE_COLUMNS`) into ``out``."""
    out.mkdir(parents=True, exist_ok=True)
    return _write_csv(out / "episodes.csv", EPISODE_COLUMNS, [asdict(e) for e in episodes])


def scenario_list(names: Sequence[str], heldout: int,
                  heldout_seeds: Sequence[int] | None = None) -> list[Case]:
    """(label, scenario, seeds) for each named scenario, then its ``heldout`` held-out variants,
    labelled ``NAME held-out (xN)`` so that the table pools them. The variants play
    ``heldout_seeds`` (None: the comparison's seeds), the scenarios themselves its seeds."""
    out: list[Case] = []
    for name in names:
        base = recon_env.load_scenario(name)
        out.append((base.name, base, None))
        out += [(f"{base.name} held-out (x{heldout})", v, heldout_seeds)
                for v in heldout_variants(base, heldout)]
    return out


def generated_draws(spec: str) -> list[Case]:
    """``PRESET:FIRST:COUNT``: draws FIRST.. of a generator preset, draw k flown on episode seed
    k (as GE's generator families pair them), under one label ``gen:PRESET FIRST-LAST`` (one
    row pools them)."""
    preset, first, count = _draw_spec(spec)
    label = f"gen:{preset} {first}-{first + count - 1}"
    return [(label, recon_env.load_scenario(f"gen:{preset}~{k}"), [k])
            for k in range(first, first + count)]


def _draw_spec(spec: str) -> tuple[str, int, int]:
    preset, _, rest = spec.partition(":")
    first, _, count = rest.partition(":")
    if not (preset and first.isdigit() and count.isdigit() and int(count) > 0):
        raise argparse.ArgumentTypeError(f"expected PRESET:FIRST:COUNT (e.g. default:2000000:100), "
                                         f"got {spec!r}")
    return preset, int(first), int(count)


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m baselines.compare",
                                 description="Compare behaviour trees on recon scenarios.")
    ap.add_argument("--trees", nargs="+", default=["baseline"],
                    help="shipped tree names, .bt files, ge run folders (FOLDER@evolved: its "
                         "tree as evolved, not trimmed) or ppo:FOLDER")
    ap.add_argument("--scenarios", nargs="+",
                    help="built-in names, TOML paths, NAME~K, gen:PRESET~K, validation:STEM "
                         "(default: the built-ins, or none with --suite, --validation-set or "
                         "--generated)")
    ap.add_argument("--suite", nargs="?", const=SUITE.current, metavar="VERSION",
                    help=f"fly the out-of-family suite (default version {SUITE.current}), a row "
                         "per file and one pooling them; for reports only, never for choosing")
    ap.add_argument("--validation-set", nargs="?", const=VALIDATION.current, metavar="VERSION",
                    help=f"fly the validation set (default version {VALIDATION.current}) alike; "
                         f"for picking and designating, on its own episode seeds "
                         f"{VALIDATION_SET.start}-{VALIDATION_SET.stop - 1} (a designation: "
                         f"--first-seed {VALIDATION_SET_DESIGNATION_FIRST})")
    ap.add_argument("--generated", nargs="+", default=[], metavar="PRESET:FIRST:COUNT",
                    type=lambda spec: (_draw_spec(spec), spec)[1],
                    help="generator draws FIRST.. of PRESET, draw k on seed k, pooled in one row "
                         "(in distribution; pick draws from recon_env.seeds's ranges)")
    ap.add_argument("--seeds", type=at_least(1), default=30,
                    help="episodes per cell: seeds 0..N-1")
    ap.add_argument("--first-seed", type=at_least(0), default=0)
    ap.add_argument("--flight-models", nargs="+", default=["kinematic"],
                    choices=recon_env.flight.FLIGHT_MODELS)
    ap.add_argument("--heldout", type=at_least(0), default=0,
                    help="held-out variants per scenario")
    ap.add_argument("--heldout-seeds", type=at_least(1),
                    help="episodes per held-out variant: seeds from --first-seed (default: "
                         "--seeds)")
    ap.add_argument("--workers", type=at_least(0), default=0,
                    help="worker processes (0, the default: one per CPU, like ge's workers = 0)")
    ap.add_argument("--out", type=Path, default=Path("results/compare"))
    ap.add_argument("--quiet", action="store_true", help="no progress bar")
    ap.add_argument("--gym-loop", action="store_true",
                    help="fly every tree by the gym loop (the reference path), not the compiled "
                         "episode runner")
    args = ap.parse_args(argv)
    last = args.first_seed + max(args.seeds, args.heldout_seeds or 0) - 1
    if args.validation_set and not (VALIDATION_SET.start <= args.first_seed
                                    and last < VALIDATION_SET.stop):
        print(f"error: --validation-set flies episode seeds {VALIDATION_SET.start}-"
              f"{VALIDATION_SET.stop - 1} (recon_env.seeds.VALIDATION_SET), not "
              f"{args.first_seed}-{last}: set --first-seed (a designation: "
              f"{VALIDATION_SET_DESIGNATION_FIRST}); fly the suite in another command",
              file=sys.stderr)
        return 2
    try:
        return _compare(args)
    except (ScenarioError, FileNotFoundError, ModuleNotFoundError, TreeListError,
            bt.TreeSyntaxError, bt.BindError, bt.TreeStructureError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


def at_least(low: int) -> Callable[[str], int]:
    """An argparse type: a whole number of at least ``low`` (argparse names the flag)."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
        if value < low:
            raise argparse.ArgumentTypeError(f"expected at least {low}, got {value}")
        return value
    return parse


def handwritten_cases(handwritten: HandWrittenSet, version: str,
                      pools: dict[str, str]) -> list[tuple[str, Any, None]]:
    """A case per file of a hand-written set's version, each pooled (in ``pools``) into a row
    ``"FOLDER VERSION (all N)"``."""
    scenarios = handwritten.load(version)
    pools.update((sc.name, f"{handwritten.folder} {version} (all {len(scenarios)})")
                 for sc in scenarios)
    return [(sc.name, sc, None) for sc in scenarios]


def _compare(args: argparse.Namespace) -> int:
    entries = load_entries(args.trees)
    for entry, spec in zip(entries, args.trees, strict=True):  # a bad tree fails here, not in
        if not entry.ppo:                                      # a worker
            bt.parse(entry.text, recon_env.vocabulary(), source=spec)
    seeds = list(range(args.first_seed, args.first_seed + args.seeds))
    heldout_seeds = (None if args.heldout_seeds is None else
                     list(range(args.first_seed, args.first_seed + args.heldout_seeds)))
    names = args.scenarios if args.scenarios is not None else (
        [] if args.suite or args.validation_set or args.generated
        else recon_env.list_scenarios())
    cases = scenario_list(names, args.heldout, heldout_seeds)
    pools: dict[str, str] = {}
    for spec in args.generated:
        draws = generated_draws(spec)
        cases += draws
        if len(args.generated) > 1:
            pools[draws[0][0]] = f"gen: all {len(args.generated)} sets"
    for chosen, handwritten in ((args.suite, SUITE), (args.validation_set, VALIDATION)):
        if chosen:
            cases += handwritten_cases(handwritten, chosen, pools)
    workers = args.workers or os.cpu_count() or 1
    result = run_comparison(entries, cases, seeds, args.flight_models, workers, pools,
                            progress=not args.quiet, gym_loop=args.gym_loop)
    md, csv_path = write_tables(result.rows, args.out)
    episodes_path = write_episodes(result.episodes, args.out)
    print(to_markdown(result.rows))
    written = f"{md}, {csv_path} and {episodes_path}"
    if args.generated:
        by_template = breakdown.to_markdown(breakdown.tally(
            (e.tree, e.flight_model, e.kind, e.outcome) for e in result.episodes))
        (args.out / "by_template.md").write_text(by_template)
        print("\nsuccess by generator template, every --generated set pooled:\n" + by_template)
        written = f"{md}, {csv_path}, {episodes_path} and {args.out / 'by_template.md'}"
    else:  # an earlier flight's table would speak for episodes it did not fly
        (args.out / "by_template.md").unlink(missing_ok=True)
    print(f"written: {written}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
