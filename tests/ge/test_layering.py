"""The GE core must not import bt, the env or any plugin (design.md: fitness is a callable)."""

import subprocess
import sys

CORE = ["ge", "ge.grammar", "ge.mapper", "ge.initialisation", "ge.operators", "ge.selection",
        "ge.engine", "ge.evaluation", "ge.config", "ge.run", "ge.cli", "ge.plugins",
        "ge.checkpoint", "ge.executors", "ge.executors.pool"]


def test_core_modules_import_neither_bt_nor_recon_env_nor_a_plugin():
    code = ("import sys\n" + "".join(f"import {m}\n" for m in CORE)
            + "print(sorted(m for m in sys.modules if m.split('.')[0] in ('bt', 'recon_env')"
              " or m.startswith('ge.fitnesses')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "[]"


def test_the_recon_plugin_does_import_them():
    code = "import sys, ge.fitnesses.recon; print('bt' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "True"
