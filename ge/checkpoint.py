"""Checkpoints: the whole run state on disk, written atomically, checked on load.

A checkpoint is ``<out>/checkpoints/gen-NNNNNN.ckpt`` (``NNNNNN`` the generation), three parts:

1. the line ``GE-CHECKPOINT 1`` (format name and version);
2. one line of JSON: ``generation``, ``logged`` (the log position: how many generation records
   the run log held when it was written), ``run_id`` and ``config_hash`` (the run it belongs
   to, :mod:`ge.runfolder`), ``payload_bytes`` and ``sha256`` of part 3;
3. a pickle (protocol 5) of ``{"config": RunConfig, "state": RunState}``: population and genomes,
   fitness cache, the evolution's RNG (its bit-generator state), the history of log records,
   the best individual so far.

A file is written to a temporary name in the same folder, flushed and fsync'ed, then renamed over
its final name (and the folder fsync'ed), so a reader never sees half a file under a final name.
Only the newest ``keep`` checkpoints are kept. :func:`read_checkpoint` checks the magic line, the
header, the length, the digest and that the pickle loads, and raises :class:`CheckpointError`
naming the file and what is wrong; :func:`latest_checkpoint` falls back to the previous file when
the newest is damaged. Files are created with the umask's normal mode, like every other output. A
resume rewrites the JSONL/CSV log from the checkpoint's history up to ``logged``, so lines appended
after the checkpoint (a kill between log append and checkpoint) are dropped.

Pickle runs code on load: resume only checkpoints your own runs wrote.
"""

from __future__ import annotations

import functools
import hashlib
import json
import logging
import os
import pickle
import tempfile
from dataclasses import dataclass
from pathlib import Path

from ge.config import RunConfig
from ge.engine import RunState
from ge.errors import GEError

log = logging.getLogger("ge")

MAGIC = b"GE-CHECKPOINT 1\n"
FOLDER = "checkpoints"
PATTERN = "gen-*.ckpt"


class CheckpointError(GEError):
    """A checkpoint is missing, damaged or not a checkpoint."""


@dataclass
class Checkpoint:
    """A loaded checkpoint."""

    config: RunConfig
    state: RunState
    path: Path
    run_id: str | None = None  # None: written before checkpoints named their run
    config_hash: str | None = None


def checkpoint_folder(out: str | Path) -> Path:
    """Where a run with output folder ``out`` keeps its checkpoints."""
    return Path(out) / FOLDER


def encode(config: RunConfig, state: RunState, run_id: str = "", config_hash: str = "") -> bytes:
    """The bytes of a checkpoint of ``state`` (see the module docstring for the format)."""
    payload = pickle.dumps({"config": config, "state": state}, protocol=5)
    header = {"generation": state.generation, "logged": state.logged, "run_id": run_id,
              "config_hash": config_hash, "payload_bytes": len(payload),
              "sha256": hashlib.sha256(payload).hexdigest()}
    return MAGIC + json.dumps(header).encode() + b"\n" + payload


@functools.cache
def _file_mode() -> int:
    """The mode a plain ``open(path, "w")`` gives: 0o666 less the umask (read once)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return 0o666 & ~mask


def write_atomically(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` via a temporary file, fsync and rename (the file gets the
    umask's normal mode, not the temporary file's 0600)."""
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        os.fchmod(fd, _file_mode())
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    dir_fd = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(dir_fd)
    finally:
        os.close(dir_fd)


def save_checkpoint(folder: str | Path, data: bytes, generation: int, keep: int = 2) -> Path:
    """Write encoded checkpoint ``data`` of ``generation`` into ``folder``; prune to ``keep``."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"gen-{generation:06d}.ckpt"
    write_atomically(path, data)
    for old in [*sorted(folder.glob(PATTERN))[:-keep], *folder.glob(".gen-*.tmp")]:
        old.unlink(missing_ok=True)  # older checkpoints, and temporaries of killed writes
    return path


def read_checkpoint(path: str | Path) -> Checkpoint:
    """Load and verify one checkpoint file; raises CheckpointError saying what is wrong."""
    path = Path(path)
    try:
        data = path.read_bytes()
    except OSError as exc:
        raise CheckpointError(f"{path}: cannot read checkpoint ({exc.strerror})") from exc
    if not data.startswith(MAGIC):
        raise CheckpointError(f"{path}: not a checkpoint (expected first line {MAGIC!r})")
    end = data.find(b"\n", len(MAGIC))
    try:
        header = json.loads(data[len(MAGIC):end])
        size, digest = int(header["payload_bytes"]), str(header["sha256"])
    except (ValueError, KeyError, TypeError) as exc:
        raise CheckpointError(f"{path}: line 2: damaged header (expected JSON with "
                              f"payload_bytes and sha256): {exc}") from exc
    payload = data[end + 1:] if end >= 0 else b""
    if len(payload) != size:
        raise CheckpointError(f"{path}: truncated or damaged: payload is {len(payload)} bytes, "
                              f"header says {size}")
    if hashlib.sha256(payload).hexdigest() != digest:
        raise CheckpointError(f"{path}: damaged: payload sha256 does not match the header")
    try:
        content = pickle.loads(payload)
        config, state = content["config"], content["state"]
    except Exception as exc:  # noqa: BLE001 - any failure to unpickle means: unusable here
        raise CheckpointError(f"{path}: the payload does not load ({type(exc).__name__}: "
                              f"{exc}); written by another version of the code?") from exc
    return Checkpoint(config, state, path, header.get("run_id") or None,
                      header.get("config_hash") or None)


def latest_checkpoint(out: str | Path) -> Checkpoint:
    """The newest intact checkpoint of the run in ``out``; damaged newer ones are skipped."""
    folder = checkpoint_folder(out)
    files = sorted(folder.glob(PATTERN), reverse=True)
    problems = []
    for path in files:
        try:
            return read_checkpoint(path)
        except CheckpointError as exc:
            log.warning("%s; trying the previous checkpoint", exc)
            problems.append(str(exc))
    if not files:
        raise CheckpointError(f"{folder}: no checkpoint files ({PATTERN}) to resume from")
    raise CheckpointError(f"{folder}: no intact checkpoint: " + "; ".join(problems))


class Checkpointer:
    """Checkpoints a run every ``every`` generations and, on demand, at its last generation.

    :meth:`after_generation` encodes the state each generation (it is only consistent between
    generations), writes it when due, and keeps the bytes so that :meth:`flush` (on Ctrl-C, or
    at the end) can write the last complete generation without touching a half-bred one.
    """

    def __init__(self, out: str | Path, every: int = 1, keep: int = 2, run_id: str = "",
                 config_hash: str = "") -> None:
        self.folder = checkpoint_folder(out)
        self.every = every
        self.keep = keep
        self.run_id, self.config_hash = run_id, config_hash
        self._pending: tuple[bytes, int] | None = None
        self.last: Path | None = None

    def after_generation(self, config: RunConfig, state: RunState) -> None:
        """Call after each generation is logged."""
        if self.every <= 0:
            return
        self._pending = (encode(config, state, self.run_id, self.config_hash), state.generation)
        if state.generation % self.every == 0:
            self.flush()

    def flush(self) -> Path | None:
        """Write the last encoded generation if it is not on disk yet; returns its path."""
        if self._pending is not None:
            data, generation = self._pending
            self.last = save_checkpoint(self.folder, data, generation, self.keep)
            self._pending = None
        return self.last
