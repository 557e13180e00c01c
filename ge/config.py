"""Run configuration: a TOML file validated into dataclasses (``tomllib``, no global params).

Tables and their keys are the dataclasses below; every key is optional except ``[grammar] file``
and ``[fitness] kind``. ``[fitness]`` names a fitness plugin (see :mod:`ge.plugins`) and holds that
plugin's own settings, which the plugin validates. The control parameters of the thesis map as:
population size ``run.population``, generations ``run.generations``, crossover probability
``variation.crossover_prob``, mutation probability ``variation.mutation_prob`` (per codon for
``int_flip``, per individual for ``subtree``), tournament size ``selection.tournament_size``,
elitism ``selection.elitism``, genome length ``init.genome_length`` (random init), PTC2 sizes
``init.min_size``/``init.max_size``, wraps ``grammar.wraps``, max depth ``grammar.max_depth``, and
the seed ``run.seed``. Unknown tables or keys, wrong types and out-of-range values raise
:class:`~ge.errors.ConfigError` naming the file and the key.
"""

from __future__ import annotations

import dataclasses
import tomllib
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from ge.errors import ConfigError
from ge.initialisation import METHODS, InitSpec
from ge.operators import CROSSOVERS, MUTATIONS
from ge.selection import SELECTIONS, TIE_BREAKS

PACKAGE_DIR = Path(__file__).parent
MAX_COUNT = 1_000_000  # population and generations beyond this are a typo, not a run
MAX_CODON = 2**31 - 1  # codons are drawn as 32-bit ints
VALIDATION_RULES = ("best", "one_se")  # [evaluation] validation_rule
# Field metadata: added after runs were hashed; ge.run.config_hash leaves it out at its default.
ADDED = {"added": True}


@dataclass(frozen=True)
class RunSection:
    """``[run]``: the evolution's size, seed and where results go."""

    seed: int = 0
    population: int = 100
    generations: int = 20
    out: str = "runs/ge"
    workers: int = 0  # 0 (default): a local process pool, one worker per CPU; 1: serial
    progress: bool = True
    executor: str = "process"  # "process" (local pool), "serial" or "ray" (see ge.executors)
    ray_address: str = ""  # executor "ray": "auto", "ray://host:10001"; empty: a local Ray
    checkpoint_every: int = 1  # generations between checkpoints (ge.checkpoint); 0: none


@dataclass(frozen=True)
class GrammarSection:
    """``[grammar]``: the BNF file and the mapping options."""

    file: str = ""
    wraps: int = 0
    max_depth: int = 30
    codon_size: int = 100_000
    consume_single: bool = False


@dataclass(frozen=True)
class VariationSection:
    """``[variation]``: crossover and mutation."""

    crossover: str = "fixed_onepoint"
    crossover_prob: float = 0.75
    crossover_points: int = 2
    mutation: str = "int_flip"
    mutation_prob: float = 0.01
    mutate_whole_genome: bool = False
    max_retries: int = 10


@dataclass(frozen=True)
class SelectionSection:
    """``[selection]``: parent selection, elitism, replacement and tie-breaks.

    ``islands > 1`` splits the population into that many equal islands (generational
    replacement only): parents, elites (``elitism`` per island) and offspring stay on their
    island, and every ``migration_interval`` generations the ``migrants`` best of each island
    replace offspring on the next one (a ring)."""

    method: str = "tournament"
    tournament_size: int = 3
    tournament_prob: float = 1.0
    elitism: int = 1
    replacement: str = "generational"
    tie_break: tuple[str, ...] = TIE_BREAKS
    islands: int = field(default=1, metadata=ADDED)
    migration_interval: int = field(default=10, metadata=ADDED)
    migrants: int = field(default=1, metadata=ADDED)


@dataclass(frozen=True)
class EvaluationSection:
    """``[evaluation]``: evaluation seeds and caching.

    Generation ``g`` is evaluated on seeds ``seed + k`` for ``k < episodes`` (fixed) or
    ``seed + g * episodes + k`` (``rotate_seeds``); every individual of a generation gets the
    same seeds. With rotation, the elites are re-evaluated on the new seeds.

    Racing (``top_episodes > 0``): after a generation is evaluated on its ``episodes`` seeds,
    the best ``top_fraction`` of it (distinct phenotypes) is flown on ``top_episodes`` seeds (the
    same first seeds, then more), and that fitness replaces theirs: many episodes where
    selection decides, few for the rest. With rotation a generation's block of seeds is
    ``max(episodes, top_episodes)`` long.

    Validation (``validation_episodes > 0``): at the end of the run the best phenotype of every
    generation and the ``validation_top`` best of the last population (of each island) are
    evaluated on seeds ``validation_seed + k``; the best of them on those seeds is the run's
    result (a rotating, noisy training fitness is a poor judge of the final pick).
    ``validation_rule = "one_se"`` takes the simplest candidate within one standard error of
    that best instead. A fitness may validate with a version of its own (recon: another flight
    model, see its plugin).
    """

    episodes: int = 0
    seed: int = 0
    rotate_seeds: bool = False
    cache: bool = True
    retries: int = 2  # re-runs of a task whose worker died, before it is scored worst
    episode_time_limit: float = 0.0  # s of wall time per episode, then scored worst; 0: none
    top_fraction: float = 0.25  # racing: the share of a generation flown on top_episodes
    top_episodes: int = 0  # 0: no racing round
    refine_top: int = 0  # multi-fidelity: re-evaluate the best k per generation (with the
    # fitness's refined version; a plugin that has none refuses refine_top > 0)
    validation_episodes: int = 0
    validation_seed: int = 900
    validation_top: int = 10
    validation_rule: str = "best"  # or "one_se": the simplest within one standard error

    def last_seed(self, generations: int) -> int:
        """The highest seed a run of ``generations`` generations trains on."""
        return max(self.top_seeds(generations if self.rotate_seeds else 0), default=self.seed)

    def validation_seeds(self) -> tuple[int, ...]:
        """The seeds of the final validation (empty: none)."""
        return tuple(range(self.validation_seed, self.validation_seed + self.validation_episodes))

    def seeds(self, generation: int) -> tuple[int, ...]:
        """The evaluation seeds of ``generation``."""
        return self._block(generation)[: self.episodes]

    def top_seeds(self, generation: int) -> tuple[int, ...]:
        """The seeds the racing round of ``generation`` flies (all of its block)."""
        return self._block(generation)

    def _block(self, generation: int) -> tuple[int, ...]:
        size = max(self.episodes, self.top_episodes)
        base = self.seed + (generation * size if self.rotate_seeds else 0)
        return tuple(range(base, base + size))


@dataclass(frozen=True)
class FitnessSection:
    """``[fitness]``: ``kind`` names the fitness plugin (:mod:`ge.plugins`); every other key is
    that plugin's, validated by it. ``base`` is the config file's folder, against which the
    plugin resolves relative paths."""

    kind: str
    settings: dict[str, Any] = field(default_factory=dict)
    base: str = ""


@dataclass(frozen=True)
class RunConfig:
    """A whole run configuration; ``path`` is the file it came from (for messages)."""

    grammar: GrammarSection
    fitness: FitnessSection
    run: RunSection = field(default_factory=RunSection)
    init: InitSpec = field(default_factory=InitSpec)
    variation: VariationSection = field(default_factory=VariationSection)
    selection: SelectionSection = field(default_factory=SelectionSection)
    evaluation: EvaluationSection = field(default_factory=EvaluationSection)
    path: str = "<config>"

    def with_overrides(self, **run_fields: Any) -> RunConfig:
        """A copy with ``[run]`` fields replaced (CLI ``--seed``, ``--out``, ``--workers``)."""
        given = {k: v for k, v in run_fields.items() if v is not None}
        return dataclasses.replace(self, run=dataclasses.replace(self.run, **given))


SECTIONS: dict[str, type] = {
    "run": RunSection,
    "grammar": GrammarSection,
    "init": InitSpec,
    "variation": VariationSection,
    "selection": SelectionSection,
    "evaluation": EvaluationSection,
}


def _coerce(value: Any, kind: Any, where: str) -> Any:
    origin = typing.get_origin(kind)
    if kind is bool:
        ok = isinstance(value, bool)
    elif kind is int:
        ok = isinstance(value, int) and not isinstance(value, bool)
    elif kind is float:
        ok = isinstance(value, int | float) and not isinstance(value, bool)
        value = float(value) if ok else value
    elif kind is str:
        ok = isinstance(value, str)
    elif origin is tuple:
        ok = isinstance(value, list) and all(isinstance(v, str) for v in value)
        value = tuple(value) if ok else value
    elif origin is dict:
        ok = isinstance(value, dict)
    else:  # pragma: no cover - a field type this loader does not know is a programming error
        raise TypeError(f"unsupported config field type {kind!r}")
    if not ok:
        name = getattr(kind, "__name__", str(kind)).replace("tuple", "list of str")
        raise ConfigError(f"{where}: expected {name}, got {value!r}")
    return value


def build_section(cls: type, table: Any, path: str, section: str) -> Any:
    """The dataclass ``cls`` from a TOML table: unknown keys and wrong types are a
    ConfigError naming ``path``, ``[section]`` and the key (plugins build their settings so)."""
    if not isinstance(table, dict):
        raise ConfigError(f"{path}: [{section}] must be a table")
    hints = typing.get_type_hints(cls)
    known = {f.name for f in dataclasses.fields(cls)}
    for key in table:
        if key not in known:
            raise ConfigError(
                f"{path}: [{section}] unknown key {key!r}; expected one of {sorted(known)}"
            )
    kwargs = {k: _coerce(v, hints[k], f"{path}: [{section}] {k}") for k, v in table.items()}
    return cls(**kwargs)


def check(ok: bool, path: str, key: str, expected: str, value: Any) -> None:
    """Raise ``ConfigError("PATH: KEY must be EXPECTED, got VALUE")`` unless ``ok``."""
    if not ok:
        raise ConfigError(f"{path}: {key} must be {expected}, got {value!r}")


def one_of(path: str, key: str, value: str, options: tuple[str, ...]) -> None:
    """Raise a ConfigError unless ``value`` is one of ``options``."""
    check(value in options, path, key, f"one of {list(options)}", value)


def validate(cfg: RunConfig) -> RunConfig:
    """Range and choice checks across sections; returns ``cfg`` or raises ConfigError."""
    p = cfg.path
    r, g, i, v, s, e = cfg.run, cfg.grammar, cfg.init, cfg.variation, cfg.selection, cfg.evaluation
    check(r.seed >= 0, p, "[run] seed", ">= 0", r.seed)
    check(2 <= r.population <= MAX_COUNT, p, "[run] population", f"in [2, {MAX_COUNT}]",
          r.population)
    check(0 <= r.generations <= MAX_COUNT, p, "[run] generations", f"in [0, {MAX_COUNT}]",
          r.generations)
    check(bool(r.out.strip()), p, "[run] out", "a folder path", r.out)
    check(r.workers >= 0, p, "[run] workers", ">= 0", r.workers)
    one_of(p, "[run] executor", r.executor, ("process", "serial", "ray"))
    check(r.checkpoint_every >= 0, p, "[run] checkpoint_every", ">= 0", r.checkpoint_every)
    check(bool(g.file), p, "[grammar] file", "a .bnf path or grammar name", g.file)
    check(g.wraps >= 0, p, "[grammar] wraps", ">= 0", g.wraps)
    check(g.max_depth >= 1, p, "[grammar] max_depth", ">= 1", g.max_depth)
    check(2 <= g.codon_size <= MAX_CODON, p, "[grammar] codon_size", f"in [2, {MAX_CODON}]",
          g.codon_size)
    one_of(p, "[init] method", i.method, METHODS)
    check(0 <= i.tail_ratio <= 100, p, "[init] tail_ratio", "a number in [0, 100]",
          i.tail_ratio)
    check(i.max_depth <= g.max_depth, p, "[init] max_depth", f"<= [grammar] max_depth "
           f"({g.max_depth})", i.max_depth)
    one_of(p, "[variation] crossover", v.crossover, tuple(CROSSOVERS))
    one_of(p, "[variation] mutation", v.mutation, MUTATIONS)
    for key in ("crossover_prob", "mutation_prob"):
        value = getattr(v, key)
        check(0.0 <= value <= 1.0, p, f"[variation] {key}", "in [0, 1]", value)
    check(v.crossover_points >= 1, p, "[variation] crossover_points", ">= 1", v.crossover_points)
    check(v.max_retries >= 0, p, "[variation] max_retries", ">= 0", v.max_retries)
    one_of(p, "[selection] method", s.method, tuple(SELECTIONS))
    one_of(p, "[selection] replacement", s.replacement, ("generational", "steady_state"))
    check(s.tournament_size >= 1, p, "[selection] tournament_size", ">= 1", s.tournament_size)
    check(0.0 < s.tournament_prob <= 1.0, p, "[selection] tournament_prob", "in (0, 1]",
           s.tournament_prob)
    check(0 <= s.elitism < r.population, p, "[selection] elitism",
           f"in [0, population={r.population})", s.elitism)
    check(s.islands >= 1 and r.population % s.islands == 0, p, "[selection] islands",
          f"a divisor of population ({r.population})", s.islands)
    if s.islands > 1:
        island = r.population // s.islands
        check(s.replacement == "generational", p, "[selection] islands",
              "1 with steady-state replacement", s.islands)
        check(s.elitism < island, p, "[selection] elitism",
              f"below the island size ({island})", s.elitism)
        check(s.migration_interval >= 1, p, "[selection] migration_interval", ">= 1",
              s.migration_interval)
        check(0 <= s.migrants <= island - s.elitism, p, "[selection] migrants",
              f"in [0, island size - elitism = {island - s.elitism}]", s.migrants)
    for name in s.tie_break:
        one_of(p, "[selection] tie_break entry", name, TIE_BREAKS)
    check(e.episodes >= 0, p, "[evaluation] episodes", ">= 0", e.episodes)
    check(e.retries >= 0, p, "[evaluation] retries", ">= 0", e.retries)
    check(e.episode_time_limit >= 0, p, "[evaluation] episode_time_limit", ">= 0 s",
           e.episode_time_limit)
    check(e.top_episodes == 0 or e.top_episodes > e.episodes, p, "[evaluation] top_episodes",
          f"0 or more than episodes ({e.episodes})", e.top_episodes)
    check(0.0 < e.top_fraction <= 1.0, p, "[evaluation] top_fraction", "in (0, 1]",
          e.top_fraction)
    check(e.top_episodes == 0 or s.replacement == "generational", p,
          "[evaluation] top_episodes", "0 with steady-state replacement", e.top_episodes)
    check(0 <= e.refine_top <= r.population, p, "[evaluation] refine_top",
           f"in [0, population={r.population}]", e.refine_top)
    check(e.refine_top == 0 or s.replacement == "generational", p, "[evaluation] refine_top",
           "0 with steady-state replacement", e.refine_top)
    last = e.last_seed(cfg.run.generations)
    if e.validation_episodes:
        check(last < e.validation_seed, p, "[evaluation] validation_seed",
              f"above the last training seed ({last})", e.validation_seed)
    check(e.validation_episodes >= 0, p, "[evaluation] validation_episodes", ">= 0",
           e.validation_episodes)
    check(e.validation_top >= 1, p, "[evaluation] validation_top", ">= 1", e.validation_top)
    one_of(p, "[evaluation] validation_rule", e.validation_rule, VALIDATION_RULES)
    return cfg


def resolve_path(path: str, base: Path, package_folder: str, suffix: str) -> str:
    """Config paths are relative to the config file; a bare name means package data (in
    ``ge/<package_folder>``)."""
    if not path:
        return path
    candidate = Path(path)
    if not candidate.is_absolute() and (base / candidate).exists():
        return str(base / candidate)
    packaged = PACKAGE_DIR / package_folder / (candidate.name if candidate.suffix
                                               else candidate.name + suffix)
    if not candidate.exists() and packaged.exists():
        return str(packaged)
    return path


def parse_config(
    data: dict[str, Any], path: str = "<config>", base: Path | None = None
) -> RunConfig:
    """Validate an already-decoded TOML document into a :class:`RunConfig`."""
    base = base or Path.cwd()
    for name in data:
        if name not in SECTIONS and name != "fitness":
            raise ConfigError(
                f"{path}: unknown table [{name}]; expected {sorted([*SECTIONS, 'fitness'])}"
            )
    parts = {name: build_section(cls, data.get(name, {}), path, name)
             for name, cls in SECTIONS.items()}
    fitness = _fitness_section(data, path, base)
    grammar = parts["grammar"]
    parts["grammar"] = dataclasses.replace(
        grammar, file=resolve_path(grammar.file, base, "grammars", ".bnf")
    )
    init = parts["init"]
    if init.seed_files:
        parts["init"] = dataclasses.replace(init, seeds=init.seeds + tuple(
            _seed_text(file, base, path) for file in init.seed_files))
    cfg = validate(RunConfig(fitness=fitness, path=path, **parts))
    from ge.plugins import check_fitness  # the registry; it imports no plugin until asked

    check_fitness(cfg)
    return cfg


def _seed_text(file: str, base: Path, path: str) -> str:
    """A seed phenotype from a file (relative to the config): its text, ``#`` comments cut."""
    target = Path(file) if Path(file).is_absolute() else base / file
    try:
        text = target.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ConfigError(f"{path}: [init] seed_files: cannot read {target} "
                          f"({getattr(exc, 'strerror', None) or exc})") from None
    return "\n".join(line.partition("#")[0] for line in text.splitlines())


def _fitness_section(data: dict[str, Any], path: str, base: Path) -> FitnessSection:
    if "fitness" not in data:
        raise ConfigError(f"{path}: missing table [fitness]: it names the fitness plugin "
                          f"(kind = \"rollout\", \"santafe\", \"gym\" or \"module:function\") "
                          f"and holds its settings")
    table = data["fitness"]
    if not isinstance(table, dict):
        raise ConfigError(f"{path}: [fitness] must be a table")
    kind = table.get("kind")
    if not isinstance(kind, str) or not kind:
        raise ConfigError(f"{path}: [fitness] kind must be a plugin name or \"module:function\", "
                          f"got {kind!r}")
    settings = {k: v for k, v in table.items() if k != "kind"}
    return FitnessSection(kind, settings, str(base))


def set_option(data: dict[str, Any], assignment: str, source: str = "--set") -> None:
    """Apply ``"section.key=value"`` (value in TOML syntax, e.g. ``run.seed=3``) to raw data."""
    name, eq, raw = assignment.partition("=")
    section, dot, key = name.strip().partition(".")
    if not (eq and dot and section and key):
        raise ConfigError(f"{source}: expected section.key=value, got {assignment!r}")
    try:
        value = tomllib.loads(f"v = {raw.strip()}")["v"]
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{source}: {name}: value {raw!r} is not TOML ({exc})") from exc
    table = data.setdefault(section, {})
    if not isinstance(table, dict):
        raise ConfigError(f"{source}: [{section}] is not a table")
    table[key] = value


def load_config(path: str | Path, assignments: tuple[str, ...] = ()) -> RunConfig:
    """Read and validate a TOML run configuration (a bare name means ``ge/configs/``).

    ``assignments`` (``"section.key=value"``) override the file before validation.
    """
    p = Path(path)
    if not p.exists() and not p.suffix:
        p = PACKAGE_DIR / "configs" / f"{p.name}.toml"
    try:
        data = tomllib.loads(p.read_text(encoding="utf-8"))
    except OSError as exc:
        raise ConfigError(f"{p}: cannot read config ({exc.strerror})") from exc
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{p}: not UTF-8 text (byte {exc.start}: {exc.reason})") from exc
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(f"{p}: invalid TOML: {exc}") from exc
    for assignment in assignments:
        set_option(data, assignment)
    return parse_config(data, str(p), p.parent)
