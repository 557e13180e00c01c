"""Build the optional compiled core of recon_env and bt's flat tree interpreter (Cython,
pure-Python mode).

The hot modules of the kinematic Recon-v0 step and ``bt/flat.py`` stay plain Python files,
typed with Cython's pure-Python annotations (``bt/flat.pxd`` declares the interpreter for
other compiled modules); here they are compiled to extension modules placed beside their
sources, which Python then imports first. Without Cython or a C compiler, or when a module
fails to compile, the build warns in one line and installs the pure-Python package, which
behaves bit for bit the same, only slower. ``RECON_PURE_PYTHON=1`` at run time ignores
recon_env's built modules (see ``recon_env._pure``); ``bt.flat.is_compiled()`` says whether the
interpreter runs compiled.
"""

from __future__ import annotations

import hashlib
import json
import sys
from pathlib import Path

from setuptools import setup
from setuptools.command.build_ext import build_ext

COMPILED = [
    "recon_env/geometry.py",
    "recon_env/flight/base.py",
    "recon_env/flight/kinematic.py",
    "recon_env/threats.py",
    "recon_env/world.py",
    "recon_env/observation.py",
    "recon_env/env.py",
    "bt/flat.py",
    "ge/fitnesses/runner_loop.py",
]
# No FMA contraction (GCC's default on FMA targets would change float results) nor fast-math:
# the compiled modules must round exactly as the interpreter does.
C_FLAGS = ["-O2", "-ffp-contract=off", "-fno-fast-math"]
# per package, read by recon_env._pure and bt.flat to spot stale extensions
MANIFEST = "{package}/_compiled.json"


def warn(reason: object) -> None:
    print(f"WARNING recon-bt: compiled core not built ({reason}); using pure Python",
          file=sys.stderr)


class OptionalBuildExt(build_ext):
    """build_ext that falls back to the pure-Python modules instead of failing the install."""

    def run(self) -> None:
        self.failed: list[str] = []
        self.reason: object = None
        try:
            super().run()
        except Exception as exc:  # noqa: BLE001 (any build failure means: no compiled core)
            self.failed, self.reason = ["all modules"], exc
        if self.failed:
            warn(f"{', '.join(self.failed)}: {self.reason}")
        if self.reason is None or self.failed != ["all modules"]:
            self.write_manifest()

    def write_manifest(self) -> None:
        """Record the hash of each compiled module's source beside its built package."""
        records: dict[str, dict[str, str]] = {path.partition("/")[0]: {} for path in COMPILED}
        for path in COMPILED:
            name = path[:-3].replace("/", ".")
            if name not in self.failed:
                records[path.partition("/")[0]][name] = hashlib.sha256(
                    Path(path).read_bytes()).hexdigest()
        for package, record in records.items():
            text = json.dumps(record, indent=1, sort_keys=True) + "\n"
            for root in [self.build_lib, "."] if self.inplace else [self.build_lib]:
                target = Path(root, MANIFEST.format(package=package))
                target.parent.mkdir(parents=True, exist_ok=True)
                target.write_text(text)

    def build_extension(self, ext) -> None:
        try:
            super().build_extension(ext)
        except Exception as exc:  # noqa: BLE001
            self.failed.append(ext.name)
            self.reason = self.reason or exc

    def copy_extensions_to_source(self) -> None:
        built = self.extensions
        self.extensions = [ext for ext in built if ext.name not in self.failed]
        try:
            super().copy_extensions_to_source()
        finally:
            self.extensions = built


def extensions() -> list:
    try:
        from Cython.Build import cythonize
    except ImportError as exc:
        warn(exc)
        return []
    from setuptools import Extension

    modules = [Extension(path[:-3].replace("/", "."), [path], extra_compile_args=C_FLAGS)
               for path in COMPILED]
    try:
        return cythonize(modules, compiler_directives={"language_level": 3},
                         quiet=True)
    except Exception as exc:  # noqa: BLE001
        warn(exc)
        return []


setup(ext_modules=extensions(), cmdclass={"build_ext": OptionalBuildExt})
