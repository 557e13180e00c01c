"""design.md's dependency rules, checked on every import statement (those inside functions too).

recon_env imports no bt, ge or baselines; bt no recon_env, ge or baselines; ge's core (listed
module by module) no bt, no recon_env, no baselines and no fitness plugin (``ge.fitnesses``),
which it reaches only through the ``ge.plugins`` registry.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
GE_CORE = ["__init__", "__main__", "checkpoint", "cli", "config", "derivation", "engine", "errors",
           "evaluation", "fitness", "grammar", "initialisation", "mapper", "operators", "plot",
           "plugins", "run", "runfolder", "selection", "stats", "executors/__init__",
           "executors/pool",
           "executors/ray_executor"]
RULES = {
    "recon_env": (sorted((ROOT / "recon_env").rglob("*.py")), {"bt", "ge", "baselines"}),
    "bt": (sorted((ROOT / "bt").rglob("*.py")), {"recon_env", "ge", "baselines"}),
    "ge core": ([ROOT / "ge" / f"{m}.py" for m in GE_CORE],
                {"bt", "recon_env", "baselines", "ge.fitnesses"}),
}


def imported(path: Path, root: Path = ROOT) -> list[tuple[int, str]]:
    """(line, module) of every import in a file (``root`` the folder its packages live in),
    relative imports resolved."""
    package = ".".join(path.relative_to(root).with_suffix("").parts[:-1])
    out = []
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"), str(path))):
        if isinstance(node, ast.Import):
            out += [(node.lineno, a.name) for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")[:len(package.split(".")) - node.level + 1]
                base = ".".join(parts + ([base] if base else []))
            out += [(node.lineno, base)] + [(node.lineno, f"{base}.{a.name}") for a in node.names]
    return out


def breaks(module: str, forbidden: set[str]) -> bool:
    return any(module == f or module.startswith(f + ".") for f in forbidden)


@pytest.mark.parametrize("layer", list(RULES))
def test_layer_imports_nothing_above_it(layer):
    files, forbidden = RULES[layer]
    assert len(files) >= 10 and all(p.is_file() for p in files)
    bad = [f"{p.relative_to(ROOT)}:{line} imports {m}" for p in files
           for line, m in imported(p) if breaks(m, forbidden)]
    assert not bad, "\n".join(bad)


def test_every_ge_module_is_core_or_a_plugin_or_a_named_tool():
    tools = {"experiments", "pick_study"}  # recon experiment tools; they may use the plugin
    modules = {str(p.relative_to(ROOT / "ge").with_suffix(""))
               for p in (ROOT / "ge").rglob("*.py")}
    plugins = {m for m in modules if m.startswith("fitnesses/")}
    assert modules - plugins - tools == set(GE_CORE)


def test_the_checker_sees_imports_inside_functions(tmp_path):
    src = tmp_path / "bt" / "probe.py"  # a stand-in package, not the source tree
    src.parent.mkdir()
    src.write_text("def f():\n    from ge import config\n    from . import nodes\n")
    found = imported(src, tmp_path)
    assert (2, "ge.config") in found and (3, "bt.nodes") in found
    assert breaks("ge.config", RULES["bt"][1]) and not breaks("bt.nodes", RULES["bt"][1])


def test_importing_the_packages_changes_no_plotting_state():
    import subprocess
    import sys

    code = ("import sys\n"
            "import ge, ge.run, ge.plot, ge.cli, bt, baselines.report, baselines.compare\n"
            "print('matplotlib.pyplot' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.split() == ["False"]
    uses = [f"{p.relative_to(ROOT)}" for folder in ("ge", "bt", "recon_env", "baselines")
            for p in (ROOT / folder).rglob("*.py") if "matplotlib.use(" in p.read_text()]
    assert not uses, f"backend switched in {uses}"
