"""The generic Gymnasium fitness plugin (``[fitness] kind = "gym"``): trees on any registered env.

A plugin, outside ge's core (which reaches it only through :mod:`ge.plugins`); it imports ``bt``
and ``gymnasium`` and nothing of recon. ``[fitness]`` keys (:class:`GymSettings`):

- ``env_id``, ``env_kwargs``: the env, built by ``gymnasium.make(env_id, **env_kwargs)``
  (``"module:Env-v0"`` imports ``module`` first, as gymnasium does);
- ``vocabulary``: where the leaves come from: an import path ``"module"`` or
  ``"module:attribute"``, or a ``.py`` file relative to the config (``"vocabulary.py"``,
  ``"vocabulary.py:attribute"``). The object named (the module itself when no attribute is
  given) is either a full bt vocabulary (``conditions``, ``actions``, ``channels``, ``compose``:
  :mod:`bt.vocabulary`) or plain ``conditions`` (name -> ``test(obs) -> bool``) and ``actions``
  (name -> the env action), with an optional ``default`` action and ``instant`` flag, made into
  a :class:`bt.FunctionVocabulary`. It may define ``success(episode: bt.Episode) -> bool``;
- ``success_return``: an episode whose return reaches it is a success (instead of
  ``success``); with neither, no episode is;
- ``max_steps``: the env's time limit (``max_episode_steps``; 0: its own);
- ``test_seed``, ``test_episodes``: the finished run's tree is played on these unseen seeds
  (disjoint from the training and validation seeds: checked), and the run prints
  ``mean return on unseen seeds: X`` with its tree;
- ``trim``: trim the final tree (:class:`~ge.fitnesses.trees.EpisodeFitness`).

Episode seeds come from ``[evaluation]`` as for every fitness. Fitness is the mean undiscounted
return over them; the extra fields hold the success rate, complexity, depth and one record per
episode (seed, score = return, outcome ``"success"``, else ``"terminated"`` or
``"truncated"``, steps). The env and the vocabulary are loaded once per process and dropped when
the fitness is pickled into a worker (which loads them again from the same settings).
"""

from __future__ import annotations

import hashlib
import importlib
import importlib.util
import math
import re
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any

import gymnasium
import numpy as np

import bt
from ge.config import RunConfig, build_section, check
from ge.errors import ConfigError
from ge.fitness import Fitness
from ge.fitnesses.trees import EpisodeFitness, check_test_seeds
from ge.grammar import load_grammar

UNSEEN = "mean return on unseen seeds"  # the key describe() ends with (the run's last word)
_FILE = re.compile(r"^(?P<file>.+\.py)(?::(?P<attr>[A-Za-z_]\w*))?$")
STRUCTURE = set(bt.KINDS) | {p.name for spec in bt.KINDS.values() for p in spec.params}

Success = Callable[[bt.Episode], bool]


class GymFitness(EpisodeFitness):
    """Mean return of a BT phenotype on ``env_id`` over the evaluation seeds."""

    def __init__(self, env_id: str, vocabulary: str, base: str = ".",
                 env_kwargs: dict[str, Any] | None = None, max_steps: int = 0,
                 success_return: float | None = None, trim: bool = True,
                 test_seeds: tuple[int, ...] = ()) -> None:
        self.env_id = env_id
        self.vocabulary_spec = vocabulary
        self.base = base
        self.env_kwargs = dict(env_kwargs or {})
        self.max_steps = max_steps
        self.success_return = success_return
        self.trim = trim
        self.test_seeds = tuple(test_seeds)
        self._env: gymnasium.Env | None = None
        self._loaded: tuple[Any, Success | None] | None = None

    def __getstate__(self) -> dict[str, Any]:
        state = self.__dict__.copy()
        state["_env"] = state["_loaded"] = None  # loaded again (once) in the receiving process
        return state

    @property
    def env(self) -> gymnasium.Env:
        """The warm env (built on first use)."""
        if self._env is None:
            extra = {"max_episode_steps": self.max_steps} if self.max_steps else {}
            self._env = gymnasium.make(self.env_id, **self.env_kwargs, **extra)
        return self._env

    def _load(self) -> tuple[Any, Success | None]:
        if self._loaded is None:
            self._loaded = load_vocabulary(self.vocabulary_spec, Path(self.base))
        return self._loaded

    @property
    def vocabulary(self) -> Any:
        """The vocabulary the trees are bound to."""
        return self._load()[0]

    def success(self, episode: bt.Episode) -> bool:
        """Whether an episode is a success (``success_return`` or the module's ``success``)."""
        if self.success_return is not None:
            return episode.total_return >= self.success_return
        predicate = self._load()[1]
        return bool(predicate(episode)) if predicate is not None else False

    def cases(self, seeds: tuple[int, ...]) -> list[tuple[str, int]]:
        """One episode per seed (the case is the env id)."""
        return [(self.env_id, k) for k in seeds]

    def case_of(self, record: dict[str, Any]) -> tuple[str, int]:
        return self.env_id, record["seed"]

    def play(self, tree: bt.Tree | bt.Policy, seed: int,
             trace: bt.Trace | None = None) -> bt.Episode:
        """One episode of ``tree`` (or of any :class:`bt.Policy`) from ``reset(seed=seed)``."""
        return bt.play(self.env, tree, seed, self.vocabulary, trace)

    def episode(self, tree: bt.Tree, case: str, seed: int,
                trace: bt.Trace | None = None) -> dict[str, Any]:
        """Play one episode and return its record (the fitness logs it)."""
        played = self.play(tree, seed, trace)
        outcome = ("success" if self.success(played)
                   else "truncated" if played.truncated else "terminated")
        return {"seed": seed, "score": played.total_return, "outcome": outcome,
                "steps": played.steps}

    verdict_name = UNSEEN

    def verdict(self, fit: Fitness) -> str:
        """The last word on the unseen seeds: the mean return."""
        return f"{fit.value:.2f}"

    def close(self) -> None:
        """Close the warm env."""
        if self._env is not None:
            self._env.close()
            self._env = None


def load_vocabulary(spec: str, base: Path = Path(".")) -> tuple[Any, Success | None]:
    """The vocabulary ``spec`` names and the ``success`` predicate beside it (or None).

    ``spec``: ``"module"``, ``"module:attribute"``, ``"file.py"`` or ``"file.py:attribute"``
    (a relative file against ``base``). Raises ImportError, AttributeError, OSError or
    whatever the module raises while it loads; TypeError/ValueError for a malformed one."""
    found = _FILE.match(spec)
    if found:
        path = Path(found["file"])
        module = _import_file(path if path.is_absolute() else base / path)
        attribute = found["attr"]
    else:
        name, _, attribute = spec.partition(":")
        module = importlib.import_module(name)
    target = getattr(module, attribute) if attribute else module
    success = getattr(target, "success", None) or getattr(module, "success", None)
    if success is not None and not callable(success):
        raise TypeError(f"success must be a function of the episode, got {success!r}")
    if hasattr(target, "compose"):
        return target, success
    missing = [k for k in ("conditions", "actions") if not hasattr(target, k)]
    if missing:
        raise AttributeError(f"{spec} defines no {' and no '.join(missing)} (a mapping of "
                             "names to obs -> bool functions and one of names to env actions)")
    return bt.FunctionVocabulary(target.conditions, target.actions,
                                 getattr(target, "default", None),
                                 getattr(target, "instant", True)), success


def _import_file(path: Path) -> ModuleType:
    path = path.resolve()
    if not path.is_file():
        raise FileNotFoundError(f"no such file {path}")
    name = f"_ge_vocabulary_{path.stem}_{hashlib.sha1(str(path).encode()).hexdigest()[:8]}"
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module  # dataclasses and pickling look modules up there
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[name]
        raise
    return module


@dataclass(frozen=True)
class GymSettings:
    """The ``[fitness]`` keys of ``kind = "gym"``."""

    env_id: str = ""
    env_kwargs: dict[str, Any] = field(default_factory=dict)
    vocabulary: str = ""  # "module", "module:attr", "file.py" or "file.py:attr" (config-relative)
    success_return: float = math.nan  # NaN (unset): the vocabulary's success(), else none
    max_steps: int = 0  # 0: the env's own time limit
    test_seed: int = 10_000
    test_episodes: int = 20  # unseen seeds the final tree is played on; 0: none
    trim: bool = True


def settings(cfg: RunConfig) -> GymSettings:
    """The gym settings of a config's ``[fitness]`` table (ConfigError naming the key)."""
    return build_section(GymSettings, cfg.fitness.settings, cfg.path, "fitness")


class GymPlugin:
    """Checks the ``[fitness]`` settings and builds the fitness (env and vocabulary loaded)."""

    def check(self, cfg: RunConfig) -> None:
        s, p, e = settings(cfg), cfg.path, cfg.evaluation
        check(bool(s.env_id), p, "[fitness] env_id", "a registered Gymnasium env id", s.env_id)
        check(bool(s.vocabulary), p, "[fitness] vocabulary",
              '"module:attribute" or a .py file relative to the config', s.vocabulary)
        found = _FILE.match(s.vocabulary)
        if found:
            path = Path(found["file"])
            path = path if path.is_absolute() else Path(cfg.fitness.base or ".") / path
            check(path.is_file(), p, "[fitness] vocabulary", "an existing .py file",
                  str(path))
        check(e.episodes >= 1, p, "[evaluation] episodes", ">= 1 for a gym fitness",
              e.episodes)
        check(s.max_steps >= 0, p, "[fitness] max_steps", ">= 0 (0: the env's limit)",
              s.max_steps)
        check(math.isnan(s.success_return) or math.isfinite(s.success_return), p,
              "[fitness] success_return", "a finite number", s.success_return)
        check_test_seeds(cfg, s.test_seed, s.test_episodes)

    def build(self, cfg: RunConfig) -> GymFitness:
        """The fitness, its env made and its vocabulary loaded and checked against the env and
        the grammar (a wrong env id, vocabulary or leaf fails here, naming the key)."""
        s, p = settings(cfg), cfg.path
        fitness = GymFitness(
            s.env_id, s.vocabulary, cfg.fitness.base or ".", s.env_kwargs, s.max_steps,
            None if math.isnan(s.success_return) else s.success_return, s.trim,
            tuple(range(s.test_seed, s.test_seed + s.test_episodes)))
        try:
            vocabulary, success = fitness._load()
        except Exception as exc:  # noqa: BLE001 - user code: any failure is the key's fault
            raise ConfigError(f"{p}: [fitness] vocabulary: cannot load {s.vocabulary!r} "
                              f"({type(exc).__name__}: {exc})") from exc
        if success is not None and fitness.success_return is not None:
            raise ConfigError(f"{p}: [fitness] success_return: the vocabulary defines "
                              "success() too; give one of them")
        try:
            env = fitness.env
        except gymnasium.error.Error as exc:
            raise ConfigError(f"{p}: [fitness] env_id: {exc}") from exc
        except TypeError as exc:
            raise ConfigError(f"{p}: [fitness] env_kwargs: {exc}") from exc
        _check_actions(vocabulary, env.action_space, p)
        _check_conditions(vocabulary, env, p)
        _check_grammar(vocabulary, cfg)
        return fitness


def _check_actions(vocabulary: Any, space: gymnasium.Space, path: str) -> None:
    if not isinstance(vocabulary, bt.FunctionVocabulary):
        return  # a full vocabulary composes its own actions
    for spec in vocabulary.actions.values():
        value = spec.value
        try:
            ok = space.contains(value) or space.contains(np.asarray(value, dtype=space.dtype))
        except (TypeError, ValueError):
            ok = False
        if not ok:
            raise ConfigError(f"{path}: [fitness] vocabulary: action {spec.name!r} = {value!r} "
                              f"is not in the env's action space {space}")


def _check_conditions(vocabulary: Any, env: gymnasium.Env, path: str) -> None:
    obs, _ = env.reset(seed=0)
    for name, spec in vocabulary.conditions.items():
        try:
            spec.test(obs)
        except Exception as exc:  # noqa: BLE001 - user code
            raise ConfigError(f"{path}: [fitness] vocabulary: condition {name!r} fails on the "
                              f"env's first observation ({type(exc).__name__}: {exc})") from exc


def _check_grammar(vocabulary: Any, cfg: RunConfig) -> None:
    unknown = load_grammar(cfg.grammar.file).terminal_words() - STRUCTURE \
        - set(vocabulary.conditions) - set(vocabulary.actions)
    if unknown:
        raise ConfigError(f"{cfg.path}: [grammar] file: leaves the vocabulary does not know: "
                          f"{', '.join(sorted(unknown))}")


PLUGIN = GymPlugin()
