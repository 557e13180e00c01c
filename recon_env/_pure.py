"""The switch between the compiled core and its pure-Python sources.

``setup.py`` may compile some recon_env modules (Cython, pure-Python mode) into extension
modules beside their ``.py`` files; Python imports those first. While recon_env's
``__init__`` imports its modules (every compiled one among them), :func:`source_first` puts a
finder in front that loads a module from its ``.py`` source instead when

- ``RECON_PURE_PYTHON=1`` is in the environment: every module, the interpreted path (the same
  results bit for bit, slower), e.g. to test both paths on one build; or
- the source differs from the one its extension was built from (``_compiled.json``, written
  by the build, holds their hashes): a stale build after an edit, with a warning, so an edit
  never silently runs the old code.

:func:`compiled_modules` says which modules run compiled. The finder is removed again once
``recon_env`` is imported: importing it leaves no import hook behind.
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import importlib.abc
import importlib.machinery
import importlib.util
import json
import os
import sys
import warnings
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType

ENV_VAR = "RECON_PURE_PYTHON"
PACKAGE = __name__.rpartition(".")[0]
ROOT = Path(__file__).resolve().parent
MANIFEST = "_compiled.json"  # {module name: sha256 of the source it was compiled from}


def pure_python_requested() -> bool:
    """Whether ``RECON_PURE_PYTHON`` asks for the interpreted path (set and not 0/empty)."""
    return os.environ.get(ENV_VAR, "") not in ("", "0")


def source_hash(path: Path) -> str:
    """The hash under which the build records the source of a compiled module."""
    return hashlib.sha256(path.read_bytes()).hexdigest()


@functools.cache
def built_from() -> dict[str, str]:
    """The build's record of the sources its extensions were compiled from (may be empty)."""
    try:
        return json.loads((ROOT / MANIFEST).read_text())
    except (OSError, ValueError):
        return {}


class SourceFirstFinder(importlib.abc.MetaPathFinder):
    """Finds ``recon_env.*`` modules as their ``.py`` files when asked to or when their
    extension is stale; otherwise leaves them to the normal finders."""

    def find_spec(self, fullname: str, path=None, target=None):
        if not fullname.startswith(PACKAGE + "."):
            return None
        source = ROOT.joinpath(*fullname.split(".")[1:]).with_suffix(".py")
        if not source.is_file():
            return None  # a subpackage or a missing module: the normal finders decide
        if not pure_python_requested():
            built = built_from().get(fullname)
            if built is None or built == source_hash(source):
                return None
            warnings.warn(f"{fullname}: compiled from another version of {source.name}; running "
                          f"the source (rebuild: python setup.py build_ext --inplace)",
                          RuntimeWarning, stacklevel=2)
        return importlib.util.spec_from_file_location(
            fullname, source, loader=importlib.machinery.SourceFileLoader(fullname, str(source)))


@contextlib.contextmanager
def source_first() -> Iterator[None]:
    """Within the block, recon_env modules load from source when asked to or when stale."""
    finder = SourceFirstFinder()
    sys.meta_path.insert(0, finder)
    try:
        yield
    finally:
        sys.meta_path.remove(finder)


def is_compiled(module: ModuleType) -> bool:
    """Whether ``module`` was loaded from an extension module rather than Python source."""
    return isinstance(getattr(module, "__loader__", None), importlib.machinery.ExtensionFileLoader)


def compiled_modules() -> list[str]:
    """Names of the imported recon_env modules that run compiled."""
    return sorted(name for name, m in list(sys.modules.items())
                  if name.startswith(PACKAGE + ".") and m is not None and is_compiled(m))
