"""The out-of-family suite: hand-written missions, one capability each, frozen by content hash.

The files live in ``recon_env/suite/<version>/``; docs/suite.md says what each one tests and
how the suite is kept honest. The suite is for reporting only: never train, validate, pick or
trim on it (a test checks that no GE, validation or report config references its files, by
content hash). A changed suite is a new version beside the old one, whose results stay with it.
``baselines.compare --suite [VERSION]`` flies it.
"""

from __future__ import annotations

import hashlib
from importlib import resources
from pathlib import Path

from recon_env.scenario import Scenario, ScenarioError, load_scenario

SUITE_DIR = "suite"
CURRENT = "v1"


def suite_versions() -> list[str]:
    """The suite versions shipped, oldest first."""
    root = resources.files("recon_env") / SUITE_DIR
    return sorted(p.name for p in root.iterdir() if p.is_dir() and p.name.startswith("v"))


def suite_files(version: str = CURRENT) -> list[Path]:
    """The scenario files of one suite version, by name."""
    folder = Path(str(resources.files("recon_env") / SUITE_DIR / version))
    if not folder.is_dir():
        raise ScenarioError(f"suite {version!r}: no such version (versions: "
                            f"{', '.join(suite_versions())})")
    return sorted(folder.glob("*.toml"))


def load_suite(version: str = CURRENT) -> list[Scenario]:
    """Every scenario of one suite version."""
    return [load_scenario(p) for p in suite_files(version)]


def content_hash(path: Path) -> str:
    """The SHA-256 of a file's bytes, the suite's identity."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()
