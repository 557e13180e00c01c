"""Fitness plugins: how ge's core finds a fitness by the name a config gives it.

``[fitness] kind`` is either the name of an entry point in the ``ge.fitness`` group (this
project registers ``rollout``/``recon``, ``santafe`` and ``gym`` in pyproject.toml; a package
of yours can register more) or an import path ``"module:attribute"``. The attribute is a
plugin: an object with ``build(cfg) -> FitnessFunction`` and, optionally, ``check(cfg)``, which
validates ``cfg.fitness.settings`` without building anything and raises
:class:`~ge.errors.ConfigError` naming the file and key, and ``pick_keys`` (the settings that
change only the final pick, so ``--reuse`` can pick again without evolving) with, optionally,
``pick_settings(cfg)`` (their values as the plugin reads them, so two spellings of one pick
compare equal); or a plain function
``make(cfg) -> FitnessFunction``. ``build`` builds what the fitness needs (an env, a scenario),
so that a wrong name fails before generation 0.

The fitness a plugin builds may offer, besides ``fitness(phenotype, seeds)``: ``refined()`` (the
version ``[evaluation] refine_top`` re-evaluates with), ``validating()`` (the version the final
pick is validated with, or None for itself), ``fidelities`` (names of the screening and refined
versions, for the log), ``describe(phenotype, seeds, executor)`` and ``with_trim(trim)`` (the
finished run's tree for people), ``close()``.

The core never imports a plugin module by name: only through this registry.
"""

from __future__ import annotations

import importlib
from importlib.metadata import entry_points
from typing import TYPE_CHECKING, Any, Protocol

from ge.errors import ConfigError
from ge.fitness import FitnessFunction

if TYPE_CHECKING:
    from ge.config import RunConfig

GROUP = "ge.fitness"


class FitnessPlugin(Protocol):
    """What ``[fitness] kind`` names."""

    def build(self, cfg: RunConfig) -> FitnessFunction: ...


def registered_kinds() -> list[str]:
    """The plugin names registered as ``ge.fitness`` entry points."""
    return sorted(ep.name for ep in entry_points(group=GROUP))


def load_plugin(kind: str, where: str = "[fitness] kind") -> Any:
    """The plugin ``kind`` names (an entry point name or ``module:attribute``)."""
    if ":" in kind:
        module, _, attribute = kind.partition(":")
        try:
            return getattr(importlib.import_module(module), attribute)
        except (ImportError, AttributeError) as exc:
            raise ConfigError(f"{where}: cannot load {kind!r} ({exc})") from exc
    found = entry_points(group=GROUP, name=kind)
    if not found:
        raise ConfigError(f"{where}: unknown fitness kind {kind!r}; registered: "
                          f"{', '.join(registered_kinds())}, or give \"module:function\"")
    return next(iter(found)).load()


def check_fitness(cfg: RunConfig) -> None:
    """Let the config's plugin validate its settings (no env is built)."""
    plugin = load_plugin(cfg.fitness.kind, f"{cfg.path}: [fitness] kind")
    check = getattr(plugin, "check", None)
    if check is not None:
        check(cfg)


def pick_keys(cfg: RunConfig) -> tuple[str, ...]:
    """The ``[fitness]`` settings of the config's plugin that change only the final pick."""
    return tuple(getattr(load_plugin(cfg.fitness.kind, f"{cfg.path}: [fitness] kind"),
                         "pick_keys", ()))


def pick_settings(cfg: RunConfig) -> dict[str, Any]:
    """The values of the config's ``pick_keys`` settings, as its plugin reads them when it says
    how (``pick_settings``), else as written."""
    plugin = load_plugin(cfg.fitness.kind, f"{cfg.path}: [fitness] kind")
    own = getattr(plugin, "pick_settings", None)
    if own is not None:
        return own(cfg)
    keys = tuple(getattr(plugin, "pick_keys", ()))
    return {k: v for k, v in cfg.fitness.settings.items() if k in keys}


def build_fitness(cfg: RunConfig) -> FitnessFunction:
    """The fitness function the config's ``[fitness]`` table describes."""
    plugin = load_plugin(cfg.fitness.kind, f"{cfg.path}: [fitness] kind")
    build = getattr(plugin, "build", None)
    return build(cfg) if build is not None else plugin(cfg)
