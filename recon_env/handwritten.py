"""The hand-written mission sets: the out-of-family suite and the validation set.

Both are folders of scenario files, ``recon_env/<set>/<version>/*.toml``, frozen by content hash
(a changed set is a new version beside the old one, whose results stay with it):

- :data:`SUITE` (docs/suite.md): one capability per file, for reports only. Never train,
  validate, pick or trim on it (a test checks that no config references its files).
  ``baselines.compare --suite [VERSION]`` flies it.
- :data:`VALIDATION` (docs/validation.md): missions of other kinds than the generator draws,
  written from docs/scenarios.md alone, for picking among a finished run's candidates and
  designating a configuration's tree; never trained on (the recon plugin refuses it in
  ``[fitness] scenarios``). A file loads as ``validation:STEM`` (the current version) or
  ``validation:VERSION/STEM``, a whole version as ``validation:VERSION/*`` in a config's
  ``[fitness] validation_scenarios``; ``baselines.compare --validation-set [VERSION]`` flies it.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from recon_env.scenario import Scenario, ScenarioError, load_scenario


@dataclass(frozen=True)
class HandWrittenSet:
    """One set's folder under ``recon_env`` and its current version."""

    folder: str
    current: str

    def versions(self) -> list[str]:
        """The versions shipped, oldest first."""
        root = resources.files("recon_env") / self.folder
        return sorted(p.name for p in root.iterdir() if p.is_dir() and p.name.startswith("v"))

    def files(self, version: str | None = None) -> list[Path]:
        """The scenario files of one version (default: the current one), by name."""
        version = version or self.current
        folder = Path(str(resources.files("recon_env") / self.folder / version))
        if not folder.is_dir():
            raise ScenarioError(f"{self.folder} {version!r}: no such version (versions: "
                                f"{', '.join(self.versions())})")
        return sorted(folder.glob("*.toml"))

    def load(self, version: str | None = None) -> list[Scenario]:
        """Every scenario of one version."""
        return [load_scenario(p) for p in self.files(version)]

    def names(self, version: str | None = None) -> list[str]:
        """The names that load each file of one version (``FOLDER:VERSION/STEM``)."""
        version = version or self.current
        return [f"{self.folder}:{version}/{p.stem}" for p in self.files(version)]

    def expand(self, name: str) -> list[str]:
        """``[name]``, or the names of every file of a version when ``name`` is
        ``FOLDER:VERSION/*`` (ScenarioError for a version not shipped)."""
        prefix = f"{self.folder}:"
        if not (name.startswith(prefix) and name.endswith("/*")):
            return [name]
        return self.names(name.removeprefix(prefix).removesuffix("/*"))

    def path_of(self, name: str) -> Path:
        """The file that ``FOLDER:STEM`` or ``FOLDER:VERSION/STEM`` names."""
        version, slash, stem = name.removeprefix(f"{self.folder}:").rpartition("/")
        path = next((p for p in self.files(version if slash else None) if p.stem == stem), None)
        if path is None:
            raise ScenarioError(f"{name}: no such {self.folder} file (files: "
                                f"{', '.join(p.stem for p in self.files(version or None))})")
        return path


SUITE = HandWrittenSet("suite", "v1")
VALIDATION = HandWrittenSet("validation", "v1")


def content_hash(path: Path) -> str:
    """The SHA-256 of a file's bytes, a hand-written file's identity."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()
