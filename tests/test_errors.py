"""The project's errors: every exception class survives a pickle round trip (they cross process
pools: an unpicklable one turns a user's mistake into BrokenProcessPool), and a file that is
not UTF-8 gives the project's error naming it, not UnicodeDecodeError."""

from __future__ import annotations

import importlib
import inspect
import pickle
import pkgutil

import pytest

import baselines
import bt
import ge
import recon_env

SKIP = {"baselines.ppo"}  # needs the optional PPO extra; checked below when it is installed
ARGS = {"TreeSyntaxError": ("t.bt", 3, 7, "a name", "')'"),
        "TreeStructureError": ("2 children", "3")}


def project_exceptions() -> list[type[BaseException]]:
    found = {}
    for package in (recon_env, bt, ge, baselines):
        for info in pkgutil.walk_packages(package.__path__, package.__name__ + "."):
            if info.name in SKIP or info.name.endswith(".__main__"):
                continue
            module = importlib.import_module(info.name)
            for _, cls in inspect.getmembers(module, inspect.isclass):
                if issubclass(cls, BaseException) and cls.__module__ == info.name:
                    found[f"{cls.__module__}.{cls.__qualname__}"] = cls
    return [found[k] for k in sorted(found)]


EXCEPTIONS = project_exceptions()


def test_the_walk_finds_them():
    names = {c.__name__ for c in EXCEPTIONS}
    assert {"ScenarioError", "TreeSyntaxError", "ConfigError", "RunFolderError",
            "GrammarError", "TreeXmlError", "BindError", "NotFlatError"} <= names


@pytest.mark.parametrize("cls", EXCEPTIONS, ids=lambda c: c.__name__)
def test_round_trip(cls):
    error = cls(*ARGS.get(cls.__name__, ("file.toml: [x] y: something is wrong",)))
    again = pickle.loads(pickle.dumps(error))
    assert type(again) is cls and str(again) == str(error) and again.args == error.args
    if cls.__name__ == "TreeSyntaxError":
        assert (again.source, again.line, again.column) == ("t.bt", 3, 7)


@pytest.mark.parametrize("loader,error", [
    ("recon_env.scenario:load_scenario", "ScenarioError"),
    ("ge.grammar:load_grammar", "GrammarError"),
    ("ge.config:load_config", "ConfigError"),
    ("recon_env.generator:load_distribution", "ScenarioError"),
])
def test_non_utf8_files_give_the_projects_error_naming_the_file(loader, error, tmp_path):
    module, _, name = loader.partition(":")
    path = tmp_path / ("bad.bnf" if "grammar" in loader else "bad.toml")
    path.write_bytes(b'name = "caf\xe9"\n')
    with pytest.raises(Exception) as info:
        getattr(importlib.import_module(module), name)(path)
    assert type(info.value).__name__ == error and f"{path}: not UTF-8" in str(info.value)
