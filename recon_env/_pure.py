"""The switch between the compiled core and its pure-Python sources.

``setup.py`` may compile some recon_env modules (Cython, pure-Python mode) into extension
modules beside their ``.py`` files; Python imports those first. With ``RECON_PURE_PYTHON=1`` in
the environment, importing this module (recon_env's ``__init__`` does it first) puts a finder
in front that loads every recon_env module from its ``.py`` source instead: the interpreted
path, bit for bit the same results, slower; e.g. to test both paths on one build.
:func:`compiled_modules` says which modules run compiled.
"""

from __future__ import annotations

import importlib.abc
import importlib.machinery
import importlib.util
import os
import sys
from pathlib import Path
from types import ModuleType

ENV_VAR = "RECON_PURE_PYTHON"
PACKAGE = __name__.rpartition(".")[0]
ROOT = Path(__file__).resolve().parent


def pure_python_requested() -> bool:
    """Whether ``RECON_PURE_PYTHON`` asks for the interpreted path (set and not 0/empty)."""
    return os.environ.get(ENV_VAR, "") not in ("", "0")


class SourceFirstFinder(importlib.abc.MetaPathFinder):
    """Finds ``recon_env.*`` modules as their ``.py`` files, ignoring compiled twins."""

    def find_spec(self, fullname: str, path=None, target=None):
        if not fullname.startswith(PACKAGE + "."):
            return None
        source = ROOT.joinpath(*fullname.split(".")[1:]).with_suffix(".py")
        if not source.is_file():
            return None  # a subpackage or a missing module: the normal finders decide
        return importlib.util.spec_from_file_location(
            fullname, source, loader=importlib.machinery.SourceFileLoader(fullname, str(source)))


if pure_python_requested() and not any(isinstance(f, SourceFirstFinder) for f in sys.meta_path):
    sys.meta_path.insert(0, SourceFirstFinder())


def is_compiled(module: ModuleType) -> bool:
    """Whether ``module`` was loaded from an extension module rather than Python source."""
    return isinstance(getattr(module, "__loader__", None), importlib.machinery.ExtensionFileLoader)


def compiled_modules() -> list[str]:
    """Names of the imported recon_env modules that run compiled."""
    return sorted(name for name, m in list(sys.modules.items())
                  if name.startswith(PACKAGE + ".") and m is not None and is_compiled(m))
