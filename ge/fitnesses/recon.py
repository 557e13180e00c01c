"""The recon fitness plugin (``[fitness] kind = "rollout"`` or ``"recon"``): BT rollouts.

A plugin, outside ge's core: it may import ``bt``, ``gymnasium`` and ``recon_env``'s constants;
the core reaches it only through :mod:`ge.plugins`. :data:`PLUGIN` owns the ``[fitness]``
schema (:class:`ReconSettings`), its defaults and checks (scenario names, flight models, the
seed ranges of :mod:`recon_env.seeds`), and builds a warm env before generation 0.

:class:`RolloutFitness` parses a phenotype (bt text form) into a tree and plays one episode per
(scenario, seed): on a kinematic env by the compiled episode runner (:mod:`ge.fitnesses.runner`,
the same records some ten times faster), elsewhere, or with ``episode_loop = "gym"``, by
``bt.play`` with ``bt.BTPolicy`` bound to the env's vocabulary (``env.unwrapped.vocabulary``).
Its fitness is the mean mission score (``info["mission"]["score"]`` at episode end, which
equals the undiscounted return); the extra fields hold the success rate (outcome
``"success"``), the tree's complexity and depth (``bt.complexity``/``bt.depth``) and the
per-episode details. The env is reached only through ``gymnasium.make(env_id, **kwargs)``; one
env per scenario is built on first use and kept (warm) for every later evaluation in the same
process, and dropped when the object is pickled into a worker.

A scenario listed as ``"NAME~*"`` stands for a family of variants: evaluation seed ``k`` plays
variant ``k`` of NAME (``"NAME~k"``, see :mod:`recon_env.variants`) with episode seed ``k``, so
rotating seeds train on a new sample of the family every generation (``["scenario3",
"scenario3~*"]`` mixes the scenario itself and its variants). Variant envs are kept in a small
most-recently-used pool. With ``stratify = "ground"`` (or ``"air"``) a generator family's
training draws are taken template by template (:class:`recon_env.generator.Strata`):
evaluation seed ``k`` plays stratified draw ``k`` on episode seed ``k``, so every block of
consecutive seeds holds each threat template equally often; the pick, trim and unseen seeds
fly plain draws (:meth:`RolloutFitness.validating`).

:meth:`RolloutFitness.describe` (from :class:`ge.fitnesses.trees.EpisodeFitness`, shared with
the gym plugin) turns the run's pick into the tree users read: simplified (same
behaviour), pruned (drops what its episodes never ticked) and, with ``trim``, trimmed: greedily,
the smallest tree one edit smaller (``bt.reductions``) that does no worse than the pruned tree
on any of the same episodes (score at least as high, no success lost) replaces it, until none
does. Episode by episode, not on the mean: a mean lets a trim trade a loss on one map for a gain
on another, which fits the pick's episodes rather than the family. Trimming is the parsimony
step that needs the env, so it lives among the plugins, not in bt.
"""

from __future__ import annotations

import copy
import importlib
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any

import gymnasium

import bt
from ge.config import RunConfig, build_section, check
from ge.errors import ConfigError
from ge.fitnesses.runner import EpisodeRunner, unavailable
from ge.fitnesses.trees import OBJECTIVES, EpisodeFitness, check_test_seeds
from recon_env.generator import PREFIX as GENERATED
from recon_env.generator import (
    TEMPLATE_TABLES,
    Strata,
    load_distribution,
    parse_name,
    template_of,
)
from recon_env.handwritten import VALIDATION
from recon_env.scenario import VALIDATION_PREFIX, ScenarioError
from recon_env.seeds import (
    GENERATOR_REPORT,
    GENERATOR_TRAIN,
    GENERATOR_VALIDATION,
    VALIDATION_SET,
    VARIANT_HELDOUT,
)
from recon_env.variants import FAMILY, family_member

VARIANT_POOL = 16  # variant envs kept warm beyond the listed scenarios
EPISODE_LOOPS = ("auto", "gym")  # auto: the compiled runner wherever it can fly the env


class RolloutFitness(EpisodeFitness):
    """Mean mission score of a BT phenotype over scenarios x evaluation seeds."""

    validation_scenarios: tuple[str, ...] = ()  # the final pick's scenarios; empty: scenarios
    stratify: str = ""  # a template table: training draws of generator families by template

    def __init__(
        self,
        env_id: str = "Recon-v0",
        scenarios: Sequence[str] = ("scenario1",),
        flight_model: str = "kinematic",
        max_steps: int = 0,
        env_kwargs: dict[str, Any] | None = None,
        trim: bool = True,
        refine_flight_model: str = "jsbsim",
        validation_flight_model: str = "",
        episode_loop: str = "auto",
        objective: str = "mean",
    ) -> None:
        if not scenarios:
            raise ValueError("RolloutFitness needs at least one scenario")
        self.env_id = env_id
        self.scenarios = tuple(scenarios)
        self.flight_model = flight_model
        self.max_steps = max_steps
        self.env_kwargs = dict(env_kwargs or {})
        self.trim = trim
        self.refine_flight_model = refine_flight_model
        self.validation_flight_model = validation_flight_model
        self.episode_loop = episode_loop
        self.objective = objective
        self._envs: dict[str, gymnasium.Env] = {}
        self._runners: dict[str, tuple[gymnasium.Env, EpisodeRunner | None]] = {}
        self._strata: dict[str, Strata] = {}  # by family name, with stratify

    @classmethod
    def from_settings(cls, s: ReconSettings) -> RolloutFitness:
        """Build from a config's ``[fitness]`` settings (a team fitness when ``team_prefix``)."""
        if s.team_prefix:
            fitness: RolloutFitness = TeamRolloutFitness(
                s.env_id, s.scenarios, s.flight_model, s.env_kwargs, s.team_prefix,
                s.others_tree, s.trim, s.refine_flight_model, s.validation_flight_model)
        else:
            fitness = cls(s.env_id, s.scenarios, s.flight_model, s.max_steps, s.env_kwargs,
                          s.trim, s.refine_flight_model, s.validation_flight_model,
                          s.episode_loop, s.objective)
        fitness.test_seeds = tuple(range(s.test_seed, s.test_seed + s.test_episodes))
        fitness.objective = s.objective
        fitness.validation_scenarios = tuple(s.validation_scenarios)
        fitness.stratify = s.stratify
        return fitness

    def on_flight_model(self, flight_model: str) -> RolloutFitness:
        """The same fitness flown on another flight model (its envs built afresh)."""
        other = copy.copy(self)
        other.flight_model, other._envs, other._runners = flight_model, {}, {}
        return other

    def refined(self) -> RolloutFitness:
        """The multi-fidelity version (``[evaluation] refine_top``): on ``refine_flight_model``."""
        return self.on_flight_model(self.refine_flight_model)

    def validating(self) -> RolloutFitness | None:
        """The version the final pick is validated and trimmed with: on
        ``validation_flight_model`` and ``validation_scenarios``, plain draws where training
        is stratified (None: this one)."""
        if not (self.validation_flight_model or self.validation_scenarios or self.stratify):
            return None
        other = self.on_flight_model(self.validation_flight_model or self.flight_model)
        other.scenarios = self.validation_scenarios or self.scenarios
        other.stratify = ""
        return other

    @property
    def fidelities(self) -> tuple[str, str]:
        """The names of the screening and refined versions, for the log."""
        return self.flight_model, self.refine_flight_model

    @property
    def validation_note(self) -> str:
        """What the validation flies that training does not, for the summary."""
        parts = [", ".join(self.validation_scenarios)] if self.validation_scenarios else []
        parts += [self.validation_flight_model] if self.validation_flight_model else []
        return f" ({'; '.join(parts)})" if parts else ""

    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        state["_envs"], state["_runners"] = {}, {}  # rebuilt (once) in the receiving process
        return state

    def cases(self, seeds: tuple[int, ...]) -> list[tuple[str, int]]:
        """The (scenario, episode seed) pairs an evaluation on ``seeds`` plays."""
        return [(self.member(s, k), k) for s in self.scenarios for k in seeds or (0,)]

    def member(self, name: str, k: int) -> str:
        """The scenario evaluation seed ``k`` plays of ``name``: member ``k`` of a family, or
        with ``stratify`` the ``k``-th stratified draw of a generator family."""
        if not (self.stratify and generator_family(name)):
            return family_member(name, k)
        strata = self._strata.get(name)
        if strata is None:
            strata = self._strata[name] = family_strata(name, self.stratify)
        return family_member(name, strata.draw(k))

    def case_of(self, record: dict[str, Any]) -> tuple[str, int]:
        """The (scenario, seed) pair an episode record answers."""
        return record["scenario"], record["seed"]

    def _warm(self, scenario: str) -> Any:
        """The kept env of ``scenario`` or None; variant envs beyond the pool are closed."""
        env = self._envs.pop(scenario, None)
        if env is not None:
            self._envs[scenario] = env  # most recently used last
        while len(self._envs) > VARIANT_POOL + len(self.scenarios):
            oldest = next(iter(self._envs))
            self._runners.pop(oldest, None)
            self._envs.pop(oldest).close()
        return env

    def env(self, scenario: str) -> gymnasium.Env:
        """The warm env of ``scenario`` (built on first use)."""
        if self._warm(scenario) is None:
            if ":" not in self.env_id and self.env_id.startswith("Recon-"):
                import recon_env  # noqa: F401 - registers Recon-v0

            extra = {"max_episode_steps": self.max_steps} if self.max_steps else {}
            self._envs[scenario] = gymnasium.make(
                self.env_id, scenario=scenario, flight_model=self.flight_model,
                **self.env_kwargs, **extra,
            )
        return self._envs[scenario]

    @property
    def vocabulary(self) -> Any:
        """The env's vocabulary (the names a tree may use)."""
        return self.env(self.cases((0,))[0][0]).unwrapped.vocabulary

    def runner(self, scenario: str) -> EpisodeRunner | None:
        """The compiled runner of ``scenario``'s env, or None where the gym loop flies it
        (``episode_loop = "gym"``, or :func:`~ge.fitnesses.runner.unavailable` says why)."""
        env = self.env(scenario)
        kept = self._runners.get(scenario)
        if kept is None or kept[0] is not env:
            fast = EpisodeRunner(env) if self.episode_loop == "auto" and \
                unavailable(env) is None else None
            kept = self._runners[scenario] = (env, fast)
        return kept[1]

    def play(self, tree: bt.Tree | bt.Policy, scenario: Any, seed: int,
             trace: bt.Trace | None = None) -> bt.Episode:
        """Fly one episode of ``tree`` (or of any :class:`bt.Policy`, e.g. a trained network):
        by the compiled runner where it can (the same record), else by ``bt.play``."""
        env = self.env(scenario)
        if isinstance(tree, bt.Node) and (trace is None or not trace.record):
            fast = self.runner(scenario)
            if fast is not None:
                return fast.play(tree, seed, trace)
        return bt.play(env, tree, seed, env.unwrapped.vocabulary, trace)

    def episode(self, tree: bt.Tree, scenario: str, seed: int,
                trace: bt.Trace | None = None) -> dict[str, Any]:
        """Play one episode of ``tree`` and return its mission summary (a JSON-friendly case
        record: the fitness logs it)."""
        played = self.play(tree, scenario, seed, trace)
        mission = played.info.get("mission", {})
        kind = self.env(scenario).unwrapped.scenario.kind
        return {
            "scenario": scenario,
            "kind": kind,
            "ground": template_of(kind),
            "seed": seed,
            "score": float(mission.get("score", played.total_return)),
            "outcome": mission.get("outcome",
                                   "truncated" if played.truncated else "terminated"),
            "steps": played.steps,
            "return": played.total_return,
            "tiers": dict(mission.get("tiers", {})),
            "target_guarded_by": mission.get("target_guarded_by"),
        }

    def close(self) -> None:
        """Close the warm envs."""
        for env in self._envs.values():
            env.close()
        self._envs.clear()
        self._runners.clear()


class TeamRolloutFitness(RolloutFitness):
    """One tree shared by every team agent of a PettingZoo parallel env.

    ``env_id`` is ``"module:function"`` building the parallel env (``recon_env:parallel_env``)
    with ``scenario`` and ``flight_model``; agents whose names start with ``team_prefix`` fly the
    phenotype (each with its own node memory), the others ``others_tree``. The env must offer
    ``vocabulary(agent)``. The fitness is the mean team mission score (``infos[...]["mission"]``
    at the end), success when its outcome is ``"success"``.
    """

    def __init__(self, env_id: str = "recon_env:parallel_env",
                 scenarios: Sequence[str] = ("scenario4",), flight_model: str = "kinematic",
                 env_kwargs: dict[str, Any] | None = None, team_prefix: str = "blue",
                 others_tree: str = "patrol", trim: bool = True,
                 refine_flight_model: str = "jsbsim", validation_flight_model: str = "") -> None:
        super().__init__(env_id, scenarios, flight_model, 0, env_kwargs, trim,
                         refine_flight_model, validation_flight_model)
        self.team_prefix, self.others_tree = team_prefix, others_tree

    def env(self, scenario: str) -> Any:
        """The warm parallel env of ``scenario`` (built on first use)."""
        if self._warm(scenario) is None:
            module, _, name = self.env_id.partition(":")
            factory = getattr(importlib.import_module(module), name)
            self._envs[scenario] = factory(scenario=scenario, flight_model=self.flight_model,
                                           **self.env_kwargs)
        return self._envs[scenario]

    def _team(self, env: Any) -> list[str]:
        team = [a for a in env.possible_agents if a.startswith(self.team_prefix)]
        if not team:
            raise ValueError(f"no agent of {env.possible_agents} starts with {self.team_prefix!r}")
        return team

    @property
    def vocabulary(self) -> Any:
        env = self.env(self.cases((0,))[0][0])
        return env.vocabulary(self._team(env)[0])

    def episode(self, tree: bt.Tree, scenario: str, seed: int,
                trace: bt.Trace | None = None) -> dict[str, Any]:
        """Play one team episode; the team's shared trace counts every team agent's ticks."""
        env = self.env(scenario)
        team = set(self._team(env))
        policies = bt.TeamPolicy({a: tree if a in team else self.others_tree
                                  for a in env.possible_agents}, env.possible_agents,
                                 env.vocabulary, lambda a: trace if a in team else None)
        observations, _ = env.reset(seed=seed)
        steps, ret, infos = 0, 0.0, {}
        while env.agents:
            observations, rewards, _, _, infos = env.step(policies(observations, env.agents))
            shared = [float(rewards[a]) for a in rewards if a in team]
            ret += shared[0] if shared else 0.0  # every team agent gets the team reward
            steps += 1
        mission = next(iter(infos.values()))["mission"]
        return {"scenario": scenario, "seed": seed, "score": float(mission["score"]),
                "outcome": mission["outcome"], "steps": steps, "return": ret,
                "tiers": dict(mission["tiers"]),
                "target_guarded_by": mission["target_guarded_by"]}


@dataclass(frozen=True)
class ReconSettings:
    """The ``[fitness]`` keys of the recon plugin (``kind = "rollout"`` or ``"recon"``)."""

    env_id: str = "Recon-v0"
    scenarios: tuple[str, ...] = ("scenario1",)  # "NAME~*": seed k plays variant k of NAME
    flight_model: str = "kinematic"
    max_steps: int = 0  # 0: the env's own limit
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    refine_flight_model: str = "jsbsim"  # flight model of [evaluation] refine_top
    validation_flight_model: str = ""  # the final pick's validation; empty: flight_model
    validation_scenarios: tuple[str, ...] = ()  # the final pick's; "validation:v1/*": all of v1
    team_prefix: str = ""  # non-empty: env_id is "module:function" of a parallel env, and
    others_tree: str = "patrol"  # agents with this name prefix share the tree; others fly this
    trim: bool = True  # the final tree: drop nodes while it scores no worse (describe)
    episode_loop: str = "auto"  # "gym": never the compiled runner (the reference path)
    objective: str = "mean"  # ge.fitnesses.trees.OBJECTIVES: mean, kind_mean, cvar25, ...
    stratify: str = ""  # "ground" / "air": generator-family training draws by that template
    test_seed: int = 5000  # the final tree is played on these unseen seeds, reported last
    test_episodes: int = 0  # 0: none


def is_recon(cfg: RunConfig) -> bool:
    """Whether the config's fitness is this plugin."""
    return cfg.fitness.kind in ("rollout", "recon", "ge.fitnesses.recon:PLUGIN")


def settings(cfg: RunConfig) -> ReconSettings:
    """The recon settings of a config's ``[fitness]`` table (ConfigError naming the key), each
    ``validation:VERSION/*`` in ``validation_scenarios`` replaced by that version's files."""
    s = build_section(ReconSettings, cfg.fitness.settings, cfg.path, "fitness")
    try:
        names = tuple(n for name in s.validation_scenarios for n in VALIDATION.expand(name))
    except ScenarioError as exc:
        raise ConfigError(f"{cfg.path}: [fitness] validation_scenarios: {exc}") from exc
    return replace(s, validation_scenarios=names)


def _check_within(cfg: RunConfig, key: str, seeds: Sequence[int], allowed: range,
                  use: str) -> None:
    """The seeds of one use lie in that use's range (recon_env.seeds); ``use`` names it, e.g.
    ``"generator's training"`` (with a generator family the seeds are its draws)."""
    if seeds:
        what = "draws" if use.startswith("generator") else "seeds"
        check(allowed.start <= min(seeds) and max(seeds) < allowed.stop, cfg.path, key,
              f"such that its {what} {min(seeds)}-{max(seeds)} lie in the {use} range "
              f"{allowed.start}-{allowed.stop - 1} (recon_env.seeds)", min(seeds))


def generator_family(name: str) -> bool:
    """Whether ``name`` is a generator family (``gen:PRESET~*``)."""
    return name.startswith(GENERATED) and name.endswith(FAMILY)


def family_strata(name: str, table: str) -> Strata:
    """The draws of generator family ``name`` stratified by its ``table`` templates."""
    preset, _ = parse_name(family_member(name, 0))
    return Strata(load_distribution(preset), table)


def _check_stratified(cfg: RunConfig, s: ReconSettings, seeds: range) -> None:
    """Stratified training draws lie in the training range too (a rare template's draws lie
    far out); where the weights say they cannot, without drawing them."""
    for name in filter(generator_family, s.scenarios):
        strata = family_strata(name, s.stratify)
        last = range(max(seeds.start, seeds.stop - len(strata.names)), seeds.stop)
        top = max(strata.expected(k) for k in last)
        if top < GENERATOR_TRAIN.stop:
            top = max(strata.draw(k) for k in last)
        check(top < GENERATOR_TRAIN.stop, cfg.path, "[fitness] stratify", f"such that the "
              f"stratified draws of {name} lie in the generator's training range "
              f"{GENERATOR_TRAIN.start}-{GENERATOR_TRAIN.stop - 1}; its highest draw is", top)


class ReconPlugin:
    """Checks the ``[fitness]`` settings and builds the rollout fitness."""

    pick_keys = ("validation_flight_model", "validation_scenarios")  # change only the pick

    def pick_settings(self, cfg: RunConfig) -> dict[str, Any]:
        """The pick keys' values, defaults filled in and wildcards expanded."""
        s = settings(cfg)
        return {key: getattr(s, key) for key in self.pick_keys}

    def check(self, cfg: RunConfig) -> None:
        from recon_env.flight import FLIGHT_MODELS
        from recon_env.scenario import ScenarioError, load_scenario

        s, p, e = settings(cfg), cfg.path, cfg.evaluation
        check(bool(s.scenarios), p, "[fitness] scenarios", "a non-empty list", list(s.scenarios))
        check(e.episodes >= 1, p, "[evaluation] episodes", ">= 1 for a rollout fitness",
              e.episodes)
        check(not s.team_prefix or ":" in s.env_id, p, "[fitness] env_id",
              '"module:function" of a parallel env when team_prefix is set', s.env_id)
        check_test_seeds(cfg, s.test_seed, s.test_episodes)
        check(s.episode_loop in EPISODE_LOOPS, p, "[fitness] episode_loop",
              f"one of {list(EPISODE_LOOPS)}", s.episode_loop)
        check(s.objective in OBJECTIVES, p, "[fitness] objective", f"one of {list(OBJECTIVES)}",
              s.objective)
        for key in ("flight_model", "refine_flight_model", "validation_flight_model"):
            value = getattr(s, key)
            check(value in FLIGHT_MODELS or (key == "validation_flight_model" and not value),
                  p, f"[fitness] {key}", f"one of {list(FLIGHT_MODELS)}", value)
        for key in ("scenarios", "validation_scenarios"):
            for name in getattr(s, key):  # a family is checked by its member 0
                try:
                    load_scenario(family_member(name, 0))
                except ScenarioError as exc:
                    raise ConfigError(f"{p}: [fitness] {key}: {exc}") from exc
        check(not s.validation_scenarios or e.validation_episodes > 0, p,
              "[fitness] validation_scenarios", "empty without [evaluation] validation_episodes",
              list(s.validation_scenarios))
        held = [name for name in s.scenarios if name.startswith(VALIDATION_PREFIX)]
        check(not held, p, "[fitness] scenarios", "free of the validation set (it picks, it is "
              "never trained on)", held)
        if any(name.startswith(VALIDATION_PREFIX) for name in s.validation_scenarios):
            _check_within(cfg, "[evaluation] validation_seed", e.validation_seeds(),
                          VALIDATION_SET, "validation set's episode")
        listed = (*s.scenarios, *s.validation_scenarios)
        families = [name for name in listed if name.endswith(FAMILY)]
        generated = [name for name in families if generator_family(name)]
        if s.stratify:
            check(s.stratify in TEMPLATE_TABLES, p, "[fitness] stratify",
                  f'"" or one of {list(TEMPLATE_TABLES)}', s.stratify)
            check(any(map(generator_family, s.scenarios)), p, "[fitness] stratify",
                  "empty unless [fitness] scenarios holds a generator family (gen:PRESET~*)",
                  s.stratify)
            check(e.validation_episodes > 0, p, "[fitness] stratify", "empty without "
                  "[evaluation] validation_episodes (the pick flies plain draws)", s.stratify)
        check(not generated or len(generated) == len(families), p, "[fitness] scenarios",
              "variant families (NAME~*) or generator families (gen:PRESET~*), not both (with "
              "validation_scenarios)", families)
        last = e.last_seed(cfg.run.generations)
        if generated:  # the draw number is the seed: each use keeps to its range of draws
            _check_within(cfg, "[evaluation] seed", range(e.seed, last + 1), GENERATOR_TRAIN,
                          "generator's training")
            if s.stratify:
                _check_stratified(cfg, s, range(e.seed, last + 1))
            _check_within(cfg, "[evaluation] validation_seed", e.validation_seeds(),
                          GENERATOR_VALIDATION, "generator's validation")
            _check_within(cfg, "[fitness] test_seed",
                          range(s.test_seed, s.test_seed + s.test_episodes), GENERATOR_REPORT,
                          "generator's report")
        elif families:
            top = e.validation_seed + e.validation_episodes - 1 if e.validation_episodes else last
            heldout = VARIANT_HELDOUT.start
            check(top < heldout, p, "[evaluation] seeds",
                  f"below {heldout} with a variant family in [fitness] scenarios (held-out "
                  f"variants start there); the highest seed used is", top)

    def build(self, cfg: RunConfig) -> RolloutFitness:
        """The fitness, with the env of its first scenario built (a bad env id fails here)."""
        fitness = RolloutFitness.from_settings(settings(cfg))
        try:
            fitness.vocabulary  # noqa: B018 - builds the first env
        except gymnasium.error.Error as exc:
            raise ConfigError(f"{cfg.path}: [fitness] env_id: {exc}") from exc
        return fitness


PLUGIN = ReconPlugin()
