"""The optional compiled core (setup.py, recon_env._pure): used when built, and the pure-Python
fallback gives the same episodes bit for bit."""

from __future__ import annotations

import importlib
import importlib.machinery
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

import recon_env
from recon_env import _pure

ROOT = Path(recon_env.__file__).resolve().parent
REPO = ROOT.parent

# A child process flies a few episodes (behaviour and setpoint actions, the parallel env) and
# prints which recon_env modules run compiled and a digest of every step's output (pickled, so
# float and numpy types count as well as values).
EPISODES = """
import hashlib, pickle
import gymnasium as gym, numpy as np
import recon_env
from recon_env import _pure
records = []
for mode, scenario in (("behaviour", "scenario3"), ("setpoint", "scenario2"),
                       ("behaviour", "scenario4~5")):
    env = gym.make("Recon-v0", scenario=scenario, action_mode=mode).unwrapped
    rng = np.random.default_rng(7)
    records.append(env.reset(seed=3))
    for _ in range(3000):
        action = (rng.integers([10, 2, 2]) if mode == "behaviour"
                  else rng.uniform(-1, 1, 5).astype(np.float32))
        out = env.step(action)
        records.append(out)
        if out[2] or out[3]:
            break
par = recon_env.parallel_env(scenario="scenario4")
records.append(par.reset(seed=1))
while par.agents:
    records.append(par.step({a: np.array(rng.integers(par.action_space(a).nvec))
                             if hasattr(par.action_space(a), "nvec")
                             else np.int64(rng.integers(par.action_space(a).n))
                             for a in par.agents}))
print(",".join(_pure.compiled_modules()))
print(hashlib.sha256(pickle.dumps(records)).hexdigest())
"""


def built_modules() -> list[str]:
    """recon_env modules with an extension module built beside their source."""
    suffixes = sorted(importlib.machinery.EXTENSION_SUFFIXES, key=len, reverse=True)
    names = set()
    for path in ROOT.rglob("*"):
        suffix = next((x for x in suffixes if path.name.endswith(x)), None)
        if suffix and path.with_name(path.name[: -len(suffix)] + ".py").is_file():
            names.add(".".join(path.relative_to(REPO).parent.parts
                               + (path.name[: -len(suffix)],)))
    return sorted(names)


def run_child(pure: bool) -> tuple[list[str], str]:
    env = {k: v for k, v in os.environ.items() if k != _pure.ENV_VAR}
    if pure:
        env[_pure.ENV_VAR] = "1"
    env["PYTHONPATH"] = os.pathsep.join([str(REPO), env.get("PYTHONPATH", "")])
    done = subprocess.run([sys.executable, "-c", EPISODES], env=env, capture_output=True,
                          text=True, timeout=300, check=True)
    compiled, digest = done.stdout.split("\n")[:2]
    return [m for m in compiled.split(",") if m], digest


def test_built_modules_are_the_ones_imported():
    built = built_modules()
    if not built:
        pytest.skip("compiled core not built (python setup.py build_ext --inplace)")
    for name in built:
        module = importlib.import_module(name)
        assert _pure.is_compiled(module) == (not _pure.pure_python_requested()), name
    assert "recon_env.world" in built and "recon_env.flight.kinematic" in built


def test_pure_python_fallback_flies_the_same_episodes():
    pure_compiled, pure_digest = run_child(pure=True)
    compiled, digest = run_child(pure=False)
    assert pure_compiled == []
    assert compiled == built_modules()
    assert digest == pure_digest


def test_source_first_finder_loads_python_files_when_asked(monkeypatch):
    finder = _pure.SourceFirstFinder()
    monkeypatch.setenv(_pure.ENV_VAR, "1")
    spec = finder.find_spec("recon_env.world")
    assert spec is not None and spec.origin == str(ROOT / "world.py")
    assert finder.find_spec("recon_env.flight") is None  # a package: the normal finders decide
    assert finder.find_spec("numpy") is None
    monkeypatch.setenv(_pure.ENV_VAR, "0")
    monkeypatch.setattr(_pure, "built_from", lambda: {})
    assert finder.find_spec("recon_env.world") is None  # not built: the normal finders decide


def test_a_stale_extension_gives_way_to_its_source_with_a_warning(monkeypatch):
    finder = _pure.SourceFirstFinder()
    monkeypatch.delenv(_pure.ENV_VAR, raising=False)
    current = _pure.source_hash(ROOT / "world.py")
    monkeypatch.setattr(_pure, "built_from", lambda: {"recon_env.world": current})
    assert finder.find_spec("recon_env.world") is None  # up to date: the extension is used
    monkeypatch.setattr(_pure, "built_from", lambda: {"recon_env.world": "0" * 64})
    with pytest.warns(RuntimeWarning, match="recon_env.world: compiled from another version"):
        spec = finder.find_spec("recon_env.world")
    assert spec is not None and spec.origin == str(ROOT / "world.py")


@pytest.mark.slow
def test_a_failed_build_warns_and_installs_nothing(tmp_path):
    """With a C compiler that always fails, setup.py still succeeds and says it falls back."""
    shutil.copy(REPO / "setup.py", tmp_path)
    shutil.copytree(ROOT, tmp_path / "recon_env",
                    ignore=shutil.ignore_patterns("*.so", "*.c", "__pycache__"))
    env = dict(os.environ, CC="false", LDSHARED="false")
    done = subprocess.run([sys.executable, "setup.py", "build_ext", "--inplace"], cwd=tmp_path,
                          env=env, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert "compiled core not built" in done.stderr
    assert not list((tmp_path / "recon_env").rglob("*.so"))


def test_importing_recon_env_leaves_no_import_hook_and_every_compiled_module_loaded():
    code = ("import sys\nbefore = list(sys.meta_path)\nimport recon_env\n"
            "print(sys.meta_path == before)\n"
            "print(sorted(n for n in recon_env._pure.built_from() if n not in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout.split("\n")
    assert out[:2] == ["True", "[]"]
